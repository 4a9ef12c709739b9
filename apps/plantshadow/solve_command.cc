// `plantshadow solve --plant plant.yaml --observations observations.json --out DIR
//  [--method adjusted|paper]`: re-solves a recorded scan offline.
#include <iostream>

#include "command.h"
#include "plantshadow/capture/capture.h"
#include "plantshadow/capture/summary.h"
#include "plantshadow/core/atomic_file.h"
#include "plantshadow/plant/plant_file.h"

namespace plantshadow::cli {
namespace {

RunFn SetupSolve(CLI::App& sub) {
  struct Args {
    std::string plant;
    std::string observations;
    std::string out;
    std::string method = "adjusted";
  };
  auto args = std::make_shared<Args>();
  sub.add_option("--plant", args->plant, "The plant file the scan was made with")->required();
  sub.add_option("--observations", args->observations, "observations.json of a capture")->required();
  sub.add_option("--out", args->out, "Output folder")->required();
  sub.add_option("--method", args->method, "Solver: adjusted (default) or paper")->check(CLI::IsMember({"adjusted", "paper"}));
  return [args] {
    auto yaml = ReadFile(args->plant);
    if (!yaml.ok()) return Fail(yaml.error().message);
    auto plant = LoadPlantFile(args->plant);
    if (!plant.ok()) return Fail(plant.error().message);
    auto text = ReadFile(args->observations);
    if (!text.ok()) return Fail(text.error().message);
    auto obs = ObservationsFromJson(*text, args->observations);
    if (!obs.ok()) return Fail(obs.error().message);
    auto result = SolveRecorded(*plant, *obs, *ParseSolveMethod(args->method));
    if (!result.ok()) return Fail(result.error().message + " (nothing in " + args->out + " was changed)");
    const Status written = WriteCaptureOutputs(args->out, *yaml, *plant, *result, std::filesystem::path(args->plant).parent_path());
    if (!written.ok()) return Fail(written.error().message);
    std::cout << CaptureSummary(*plant, *result) << "\nwritten to " << args->out << "/\n";
    return 0;
  };
}

}  // namespace

PLANTSHADOW_COMMAND(solve, "solve", "Re-solve recorded observations", SetupSolve);

}  // namespace plantshadow::cli
