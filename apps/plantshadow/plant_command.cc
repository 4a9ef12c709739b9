// `plantshadow plant check FILE [--show]`: validates a plant file (syntax,
// schema, ids, tags, scene sanity; plant/plant_file.h) and prints "ok" or the
// first error; exit 1 on error. Tags hidden from the camera's approximate
// position at the planned layout are listed as warnings (plant/line_of_sight.h).
#include <iostream>

#include "command.h"
#include "plantshadow/plant/line_of_sight.h"
#include "plantshadow/plant/plant_file.h"

namespace plantshadow::cli {

void PrintPlantSummary(const Plant& p, std::ostream& out);  // scenario_command.cc

namespace {

RunFn SetupPlant(CLI::App& sub) {
  sub.require_subcommand(1);
  CLI::App* check = sub.add_subcommand("check", "Validate a plant file; prints \"ok\" or the error (exit 1)");
  auto file = std::make_shared<std::string>();
  auto show = std::make_shared<bool>(false);
  check->add_option("file", *file, "The plant file (plant.yaml)")->required();
  check->add_flag("--show", *show, "Also print a summary of the plant");
  return [check, file, show] {
    if (!check->parsed()) return 2;
    auto plant = LoadPlantFile(*file);
    if (!plant.ok()) {
      std::cout << plant.error().message << "\n";
      return 1;
    }
    if (*show) PrintPlantSummary(*plant, std::cout);
    // Valid, but a tag the camera cannot see from where it hangs cannot be measured.
    for (const HiddenTag& hidden : HiddenTags(*plant)) std::cout << "warning: " << hidden.message << "\n";
    std::cout << "ok\n";
    return 0;
  };
}

}  // namespace

PLANTSHADOW_COMMAND(plant, "plant", "Plant files: check FILE", SetupPlant);

}  // namespace plantshadow::cli
