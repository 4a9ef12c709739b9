// `plantshadow capture --plant plant.yaml --out DIR [--camera URI] [--strategy fast|paper]
//  [--method adjusted|paper] [--seed N] [--profile FILE] [--credentials FILE]`: a capture on any camera.
// `plantshadow capture --resume DIR [--camera URI]`: continues the capture that was
// interrupted in DIR (DIR/observations.partial.json, capture/resume.h) with its
// plant file and settings; --camera may give the camera's new address.
#include "capture_options.h"
#include "command.h"
#include "plantshadow/capture/resume.h"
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
  sub.add_option("--plant", args->plant, "The plant file (docs/plant-file.md)");
  sub.add_option("--out", args->out, "Output folder");
  sub.add_option("--resume", args->flags.resume,
                 "Continue the interrupted capture in this output folder (its plant file and settings)");
  args->flags.AddTo(sub);
  return [args] {
    if (!args->flags.resume.empty()) {
      if (!args->out.empty() && std::filesystem::path(args->out) != std::filesystem::path(args->flags.resume))
        return Fail("capture --resume " + args->flags.resume + " writes into that folder; --out " + args->out +
                    " names another");
      if (!args->plant.empty()) return Fail("capture --resume uses the plant file saved with the interrupted capture; "
                                            "do not give --plant");
      auto partial = LoadPartialCapture(args->flags.resume);
      if (!partial.ok()) return Fail(partial.error().message);
      auto plant = ParsePlantYaml(partial->plant_yaml, partial->plant_source);
      if (!plant.ok()) return Fail(plant.error().message);
      plant->source_path = partial->plant_source;
      if (const Status scene = ValidateScene(*plant); !scene.ok()) return Fail(scene.error().message);
      return RunCaptureCommand(*plant, partial->plant_yaml, std::filesystem::path(partial->plant_source).parent_path(),
                               args->flags.resume, args->flags);
    }
    if (args->plant.empty() || args->out.empty()) return Fail("capture: --plant and --out are required (or --resume DIR)");
    auto yaml = ReadFile(args->plant);
    if (!yaml.ok()) return Fail(yaml.error().message);
    auto plant = LoadPlantFile(args->plant);
    if (!plant.ok()) return Fail(plant.error().message);
    return RunCaptureCommand(*plant, *yaml, std::filesystem::path(args->plant).parent_path(), args->out, args->flags);
  };
}

}  // namespace

PLANTSHADOW_COMMAND(capture, "capture", "Capture the layout of a plant with its camera", SetupCapture);

}  // namespace plantshadow::cli
