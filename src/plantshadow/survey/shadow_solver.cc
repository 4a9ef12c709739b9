#include "plantshadow/survey/shadow_solver.h"

#include "plantshadow/survey/adjusted_solver.h"
#include "plantshadow/survey/paper_solver.h"

namespace plantshadow {

const char* ToString(SolveMethod method) { return method == SolveMethod::kPaper ? "paper" : "adjusted"; }

Result<SolveMethod> ParseSolveMethod(const std::string& name) {
  if (name == "adjusted") return SolveMethod::kAdjusted;
  if (name == "paper") return SolveMethod::kPaper;
  return MakeError(ErrorCode::kInvalidArgument, "method \"" + name + "\": expected adjusted or paper");
}

MarkerSighting ToMarkerSighting(const MarkSighting& sighting, double height, double yaw) {
  MarkerSighting ms;
  ms.bearing_in_camera = sighting.bearing_in_camera;
  ms.sigma_pan = sighting.sigma_pan;
  ms.sigma_tilt = sighting.sigma_tilt;
  ms.marker_height = height;
  ms.marker_yaw_in_plant = yaw;
  ms.sigma_marker_yaw = sighting.sigma_marker_yaw;
  return ms;
}

RangedMarkInput ToRangedMarkInput(const MarkSighting& sighting) {
  PS_CHECK(sighting.height.has_value(), "ToRangedMarkInput: a sighting without a height");
  const MarkHeight& h = *sighting.height;
  RangedMarkInput in;
  in.bearing_in_camera = sighting.bearing_in_camera;
  in.sigma_pan = sighting.sigma_pan;
  in.sigma_tilt = sighting.sigma_tilt;
  in.range = h.range;
  in.sigma_range = h.sigma_range;
  in.prior_height = h.planned;
  in.sigma_prior_height = h.sigma_planned;
  in.sigma_marker_yaw = sighting.sigma_marker_yaw;
  return in;
}

std::unique_ptr<ShadowSolver> MakeShadowSolver(SolveMethod method, const AdjustedResectionOptions& resection) {
  switch (method) {
    case SolveMethod::kPaper: return std::make_unique<PaperSolver>(resection);
    case SolveMethod::kAdjusted: break;
  }
  return std::make_unique<AdjustedSolver>(resection);
}

}  // namespace plantshadow
