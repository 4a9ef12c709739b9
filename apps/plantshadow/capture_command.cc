// `plantshadow capture --plant plant.yaml --out DIR [--camera URI] [--strategy fast|paper]
//  [--method adjusted|paper] [--seed N] [--profile FILE]`: a capture on any camera.
#include "capture_options.h"
#include "command.h"
#include "plantshadow/core/atomic_file.h"
#include "plantshadow/plant/plant_file.h"

namespace plantshadow::cli {
namespace {

RunFn SetupCapture(CLI::App& sub) {
  struct Args {
    std::string plant;
    std::string out;
    CaptureFlags flags;
  };
  auto args = std::make_shared<Args>();
  sub.add_option("--plant", args->plant, "The plant file (docs/plant-file.md)")->required();
  sub.add_option("--out", args->out, "Output folder")->required();
  args->flags.AddTo(sub);
  return [args] {
    auto yaml = ReadFile(args->plant);
    if (!yaml.ok()) return Fail(yaml.error().message);
    auto plant = LoadPlantFile(args->plant);
    if (!plant.ok()) return Fail(plant.error().message);
    return RunCaptureCommand(*plant, *yaml, args->out, args->flags);
  };
}

}  // namespace

PLANTSHADOW_COMMAND(capture, "capture", "Capture the layout of a plant with its camera", SetupCapture);

}  // namespace plantshadow::cli
