#include "plantshadow/flow/rtls_sample.h"

#include <utility>

#include "plantshadow/core/atomic_file.h"

namespace plantshadow {
namespace internal {
// scenarios/rtls/*.csv, embedded by flow/CMakeLists.txt (plantshadow_embed_files).
const std::vector<std::pair<std::string, std::string>>& EmbeddedRtlsSamples();
}  // namespace internal
namespace {

const std::string* Embedded(const std::string& name) {
  for (const auto& [n, text] : internal::EmbeddedRtlsSamples()) {
    if (n == name) return &text;
  }
  return nullptr;
}

constexpr std::string_view kTruthSuffix = "-truth.csv";

}  // namespace

std::vector<std::string> RtlsSampleScenarios() {
  std::vector<std::string> names;
  for (const auto& [n, text] : internal::EmbeddedRtlsSamples()) {
    if (n.ends_with(kTruthSuffix) || !n.ends_with(".csv")) continue;
    const std::string scenario = n.substr(0, n.size() - 4);
    if (Embedded(scenario + std::string(kTruthSuffix)) != nullptr) names.push_back(scenario);
  }
  return names;
}

Result<RtlsSampleFiles> RtlsSampleFor(const std::string& scenario) {
  const std::string* trace = Embedded(scenario + ".csv");
  const std::string* truth = Embedded(scenario + std::string(kTruthSuffix));
  if (trace == nullptr || truth == nullptr) {
    std::string known;
    for (const std::string& n : RtlsSampleScenarios()) known += (known.empty() ? "" : ", ") + n;
    return MakeError(ErrorCode::kNotFound, "no RTLS sample ships with scenario '" + scenario + "' (samples: " +
                                               (known.empty() ? std::string("none") : known) + ")");
  }
  return RtlsSampleFiles{*trace, *truth};
}

Result<SampleFlowRun> RunSampleFlow(const std::string& scenario, const std::filesystem::path& shadow_dir,
                                    const std::filesystem::path& out_dir, const TruthTolerances& tolerances) {
  Result<RtlsSampleFiles> files = RtlsSampleFor(scenario);
  if (!files.ok()) return files.error();
  const std::string truth_name = "scenarios/rtls/" + scenario + std::string(kTruthSuffix);
  Result<FlowTruth> truth = ParseFlowTruthCsv(files->truth_csv, truth_name);
  if (!truth.ok()) return truth.error();
  PS_RETURN_IF_ERROR(WriteFileAtomically(out_dir / "rtls-trace.csv", files->trace_csv));
  PS_RETURN_IF_ERROR(WriteFileAtomically(out_dir / "rtls-truth.csv", files->truth_csv));
  FlowRunOptions options;
  options.shadow_dir = shadow_dir;
  options.trace_path = out_dir / "rtls-trace.csv";
  options.out_dir = out_dir;
  Result<FlowRun> run = RunFlow(options);
  if (!run.ok()) return run.error();
  SampleFlowRun out;
  out.run = std::move(*run);
  out.truth = std::move(*truth);
  out.comparison = CompareWithTruth(out.run.result, out.truth, tolerances);
  out.summary = out.run.summary + TruthComparisonTable(out.run.result, out.truth, out.comparison, tolerances);
  return out;
}

}  // namespace plantshadow
