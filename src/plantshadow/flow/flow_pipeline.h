// The whole flow analysis of one trace on one captured layout, as the CLI
// (`plantshadow flow`) and the demo run it:
//   shadow folder (layout.json + plant.yaml) + RTLS trace
//     -> import (rtls_trace.h) -> plant_from_rtls (rtls_transform.h: given, fitted or identity)
//     -> zones (flow_layout.h) -> AnalyzeFlow (flow_analysis.h)
//     -> out_dir/{visits,transports,facilities_flow}.csv, heatmap.png, spaghetti.svg (flow_report.h).
// Errors name the file at fault (a missing layout.json, a malformed trace row ...).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "plantshadow/core/error.h"
#include "plantshadow/flow/flow_analysis.h"
#include "plantshadow/flow/flow_render.h"
#include "plantshadow/flow/rtls_transform.h"

namespace plantshadow {

struct FlowRunOptions {
  std::filesystem::path shadow_dir;  // layout.json + plant.yaml
  std::filesystem::path trace_path;
  std::filesystem::path out_dir;
  RtlsImportOptions import;
  std::optional<Similarity2d> plant_from_rtls;  // given transform
  std::filesystem::path fit_points_path;        // or fitted from known points (if non-empty)
  bool fit_scale = false;
  FlowOptions flow;
  FlowRenderOptions render;
};

struct FlowRun {
  FlowResult result;
  FlowLayout layout;
  ImportReport import;
  Similarity2d plant_from_rtls;
  std::optional<TransformFit> fit;
  std::string summary;  // FlowSummaryTable plus the import and transform lines
};

Result<FlowRun> RunFlow(const FlowRunOptions& options);

}  // namespace plantshadow
