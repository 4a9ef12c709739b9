// The RTLS samples that ship with the built-in scenarios (scenarios/rtls/), and
// the flow analysis of one on a capture folder, as `plantshadow demo` runs it.
//
// scenarios/rtls/<scenario>.csv (the trace) and <scenario>-truth.csv (its truth,
// flow_truth.h) are embedded into the library at build time
// (src/plantshadow/flow/CMakeLists.txt), so the binary needs no source tree.
// They are made by scenarios/rtls/make-sample.sh (`plantshadow flow simulate`).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/flow/flow_pipeline.h"
#include "plantshadow/flow/flow_truth.h"

namespace plantshadow {

struct RtlsSampleFiles {
  std::string trace_csv;
  std::string truth_csv;
};

// Scenarios with a shipped sample, sorted.
std::vector<std::string> RtlsSampleScenarios();
// Errors: kNotFound naming the scenarios that have one.
Result<RtlsSampleFiles> RtlsSampleFor(const std::string& scenario);

struct SampleFlowRun {
  FlowRun run;
  FlowTruth truth;
  TruthComparison comparison;
  std::string summary;  // the flow table and the comparison with the truth
};

// Writes the sample's trace and truth into out_dir (rtls-trace.csv,
// rtls-truth.csv), runs RunFlow on them with the layout of shadow_dir
// (layout.json + plant.yaml, e.g. a capture folder) and default options, writing
// the flow outputs into out_dir, and compares the result with the truth.
// Errors: no sample for the scenario; anything RunFlow refuses; a bad truth file.
Result<SampleFlowRun> RunSampleFlow(const std::string& scenario, const std::filesystem::path& shadow_dir,
                                    const std::filesystem::path& out_dir, const TruthTolerances& tolerances = {});

}  // namespace plantshadow
