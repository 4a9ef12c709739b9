// A measure mark's height, measured rather than assumed (issue 14; geometry/
// ranged_mark.h has the geometry):
//
//   range      TagRangeOf: the range along the ray from the tag's quad at the
//              fine view (its corners' bearings at that view's intrinsics and
//              the tag's plane: face-up for a mark, its surveyed orientation for
//              a landmark), with the nominal quad edge; corner σ = the larger of
//              the observations' pixel_sigma and `min_pixel_sigma`.
//   print scale CalibratePrintScale: k = measured range / true range over the
//              landmarks seen (their true range |X - c| once the camera is
//              solved), weighted by 1 / (σ_quad² + (σ_survey / r)² + σ_print²),
//              one pass of 3 σ rejection about the median; a batch printed s too large reads
//              every range 1 / (1 + s) short, so dividing by k cancels it.
//              No usable landmark: k = 1 with σ 0.5 % (a printer's typical
//              scale error, DESIGN.md) and a note.
//   mark range r = r_quad / k, σ_r² = r² (σ_quad² + σ_print² + (σ_k / k)²),
//              σ_print the plant file's markers.print_scale_sigma (per tag).
//   square?    QuadIsSquare: the quad's shape residual within 5 times what the
//              corner noise gives (and 0.5 %): a mark tilted 0.5 deg seen at 60 deg is distorted by ~1 % and so falls back to the plan's height too (hall_benchmark: with a 2 % floor learning-factory row 3 gave 53 mm max XY, with 0.5 % 28.5 mm): else the range is not used (a
//              corner off, the tag partly hidden) and the caller says so.
//   plan test  CheckHeight: d = z_range - z_plan, σ_d² = σ_range² + σ_plan²;
//              off plan when |d| > 3 σ_d. HeightMessage words it for people:
//              "PR1 stands 98 ± 9 mm higher than planned".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/ranged_mark.h"
#include "plantshadow/model/observations.h"

namespace plantshadow {

struct MeasuredQuad {
  TagRange range;   // at the nominal edge
  double edge_px = 0.0;
  double pixel_sigma = 0.0;
};

Result<MeasuredQuad> TagRangeOf(const Observations& observations, const TagObservation& tag,
                                const Eigen::Matrix3d& plant_from_camera_rotation,
                                const Eigen::Vector3d& tag_normal_in_plant, double quad_edge, double min_pixel_sigma);

bool QuadIsSquare(const MeasuredQuad& quad);

struct LandmarkRange {
  std::string id;
  MeasuredQuad quad;
  double true_range = 0.0;    // |surveyed position - camera centre|
  double survey_sigma = 0.0;  // per axis, metres
};

struct PrintScaleCalibration {
  double factor = 1.0;  // k: measured / true range
  double sigma = 0.005;
  int landmarks = 0;    // used
  std::vector<std::string> messages;
};

PrintScaleCalibration CalibratePrintScale(const std::vector<LandmarkRange>& landmarks, double print_scale_sigma);

// The mark's range from its quad, the batch scale divided out (check
// QuadIsSquare first).
struct MarkRange {
  double range = 0.0;
  double sigma = 0.0;
};
MarkRange ScaledRange(const MeasuredQuad& quad, const PrintScaleCalibration& scale, double print_scale_sigma);

struct HeightCheck {
  double difference = 0.0;  // measured - planned, metres
  double sigma = 0.0;
  bool off_plan = false;
};
HeightCheck CheckHeight(double measured, double sigma_measured, double planned, double sigma_planned);
std::string HeightMessage(const std::string& facility, const HeightCheck& check);

}  // namespace plantshadow
