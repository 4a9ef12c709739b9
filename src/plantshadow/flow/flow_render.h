// Pictures of the material flow over the top-view plan (Cairo):
//   heatmap.png   dwell density: each sample counts for the time until the next
//                 sample of its tag (capped at max_sample_weight_s), accumulated
//                 on a grid of cell_size metres, blurred with a Gaussian of
//                 blur_sigma metres, shown on a log scale
//                 v = log(1 + d / d_ref) / log(1 + d_max / d_ref), d_ref = d_max / 1000;
//                 with a colour bar in seconds of dwell per cell;
//   spaghetti.svg every product's path (samples decimated to steps >= max(0.1 m,
//                 2 px), the step doubled until <= max_path_vertices vertices), one
//                 colour and dash per product (ProductStyle), with a legend.
// Both show the hall outline, the columns, a scale bar in metres and every
// facility's captured footprint (solid) and zone (dashed) with its name;
// names are placed without overlaps (PlaceLabels), with a leader line when
// a name had to move off its facility. Plant frame: x to the
// right, y up (the image's rows run downward). The trace must be in the plant
// frame. Both return the encoded file in memory (write it with WriteFileAtomically).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/flow/flow_analysis.h"
#include "plantshadow/flow/flow_layout.h"
#include "plantshadow/flow/rtls_trace.h"

namespace plantshadow {

struct FlowRenderOptions {
  double pixels_per_metre = 40.0;
  double border_px = 40.0;
  double cell_size = 0.1;            // m
  double blur_sigma = 0.25;          // m
  double max_sample_weight_s = 5.0;  // a drop-out adds no dwell beyond this
  int max_pixels = 4000;             // on the longer side; pixels_per_metre shrinks to fit
  int64_t max_path_vertices = 300000;  // spaghetti.svg: the decimation step grows until the paths fit (~10 MB)

  Status Check() const;
};

// Exposed for tests. A product's line style: k-th of 10 well-separated
// qualitative colours (Tableau 10), cycling through 4 dash patterns every 10
// products (dash 0 = solid), so 40 products are told apart.
struct ProductStyle {
  double r = 0, g = 0, b = 0;  // 0..1
  int dash = 0;                // 0..3
};
ProductStyle ProductStyleOf(size_t k);

// Label placement: each label (w x h pixels) wants its anchor (x, y, the
// facility centre in pixels); candidates are the anchor, then above, below,
// left and right of the facility's pixel box (ax0, ay0, ax1, ay1); the first
// candidate that overlaps no placed label and stays inside the canvas wins,
// else the least-overlapping one. `moved` asks for a leader line.
struct LabelRequest {
  double x = 0, y = 0, w = 0, h = 0;            // anchor and size
  double ax0 = 0, ay0 = 0, ax1 = 0, ay1 = 0;    // the facility's box
};
struct LabelPlace {
  double x = 0, y = 0;  // top-left corner
  bool moved = false;
};
std::vector<LabelPlace> PlaceLabels(const std::vector<LabelRequest>& labels, double width, double height);

// Colour-bar ticks of the heatmap's log scale: dwell values (s per cell)
// d_max / 10^k that lie above the drawn threshold, largest first.
std::vector<double> HeatmapTicks(double d_max);

Result<std::string> RenderHeatmapPng(const FlowLayout& layout, const RtlsTrace& trace_in_plant,
                                     const FlowRenderOptions& options);
Result<std::string> RenderSpaghettiSvg(const FlowLayout& layout, const RtlsTrace& trace_in_plant,
                                       const FlowRenderOptions& options);

}  // namespace plantshadow
