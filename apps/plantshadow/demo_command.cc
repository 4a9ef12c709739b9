// `plantshadow demo [--scenario paper-line] [--out DIR]`: the embedded default —
// a full capture of a built-in scenario on the virtual camera, compared with
// the truth and with the paper's published figures.
#include "capture_options.h"
#include "command.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scenarios.h"

namespace plantshadow::cli {
namespace {

RunFn SetupDemo(CLI::App& sub) {
  struct Args {
    std::string scenario = "paper-line";
    std::string out = "plantshadow-demo";
    CaptureFlags flags;
  };
  auto args = std::make_shared<Args>();
  sub.add_option("--scenario", args->scenario, "Built-in scenario (plantshadow scenario list)");
  sub.add_option("--out", args->out, "Output folder (default ./plantshadow-demo)");
  args->flags.AddTo(sub);
  return [args] {
    auto yaml = ScenarioYaml(args->scenario);
    if (!yaml.ok()) return Fail(yaml.error().message);
    auto plant = LoadScenario(args->scenario);
    if (!plant.ok()) return Fail(plant.error().message);
    return RunCaptureCommand(*plant, *yaml, {}, args->out, args->flags);
  };
}

}  // namespace

PLANTSHADOW_COMMAND(demo, "demo", "Capture a built-in scenario on the virtual camera and compare with the truth",
                    SetupDemo);

}  // namespace plantshadow::cli
