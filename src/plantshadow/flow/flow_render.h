// Pictures of the material flow over the top-view plan (Cairo):
//   heatmap.png   dwell density: each sample counts for the time until the next
//                 sample of its tag (capped at max_sample_weight_s), accumulated
//                 on a grid of cell_size metres, blurred with a Gaussian of
//                 blur_sigma metres, shown on a log scale
//                 v = log(1 + d / d_ref) / log(1 + d_max / d_ref), d_ref = d_max / 1000;
//   spaghetti.svg every product's path (samples decimated to steps >= 0.1 m), one
//                 colour per product, with a legend.
// Both show the hall outline, the columns and every facility's captured
// footprint (solid) and zone (dashed) with its name. Plant frame: x to the
// right, y up (the image's rows run downward). The trace must be in the plant
// frame. Both return the encoded file in memory (write it with WriteFileAtomically).
#pragma once

#include <string>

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

  Status Check() const;
};

Result<std::string> RenderHeatmapPng(const FlowLayout& layout, const RtlsTrace& trace_in_plant,
                                     const FlowRenderOptions& options);
Result<std::string> RenderSpaghettiSvg(const FlowLayout& layout, const RtlsTrace& trace_in_plant,
                                       const FlowRenderOptions& options);

}  // namespace plantshadow
