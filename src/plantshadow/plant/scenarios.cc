#include "plantshadow/plant/scenarios.h"

#include <utility>

#include "plantshadow/plant/plant_file.h"

namespace plantshadow {
namespace internal {
// Defined in the generated embedded_scenarios.cc (see CMakeLists.txt).
const std::vector<std::pair<std::string, std::string>>& EmbeddedScenarios();
}  // namespace internal

std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names;
  for (const auto& [name, text] : internal::EmbeddedScenarios()) names.push_back(name);
  return names;
}

Result<std::string> ScenarioYaml(const std::string& name) {
  for (const auto& [n, text] : internal::EmbeddedScenarios())
    if (n == name) return text;
  std::string known;
  for (const auto& n : ScenarioNames()) known += (known.empty() ? "" : ", ") + n;
  return MakeError(ErrorCode::kNotFound, "no built-in scenario \"" + name + "\" (known: " + known + ")");
}

Result<Plant> LoadScenario(const std::string& name) {
  auto text = ScenarioYaml(name);
  if (!text.ok()) return text.error();
  auto plant = ParsePlantYaml(*text, "scenario:" + name);
  if (!plant.ok()) return plant;
  PS_RETURN_IF_ERROR(ValidateScene(*plant));
  return plant;
}

}  // namespace plantshadow
