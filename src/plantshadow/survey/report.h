// The capture report (report.json) and its accuracy figures against a truth.
//
// report.json (docs/observations.md lists every key):
//   camera:     pose (x y z, roll pitch yaw in degrees), σ, landmark residuals, rejected landmarks
//   facilities: per facility the pose, σ_x σ_y σ_yaw, its base height (null when not
//               measured; else planned_base_mm, planned_sigma_mm, measured_base_mm,
//               sigma_mm, off_plan, and with a truth true_base_mm), and with a truth
//               error_xy_mm, error_yaw_deg
//   heights_off_plan: ids of the facilities more than 3 σ off their planned height
//   accuracy:   with a truth: max_xy_error_mm, rms_xy_error_mm, max_abs_yaw_error_deg, rms_yaw_error_deg
//   timing:     rough_scan_s, fine_scan_s, fine_scan_per_marker_s, total_s, clock (virtual | wall)
//   markers:    expected, found, missing (ids), unknown (ids)
//   messages:   what a person should know (rejected landmarks, facilities not seen)
// The truth is the plant file's simulation section (the virtual camera's world);
// a real capture has none and the report leaves the error fields out.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "plantshadow/plant/plant.h"
#include "plantshadow/model/observations.h"
#include "plantshadow/model/shadow.h"

namespace plantshadow {

struct FacilityError {
  std::string id;
  double xy_error = 0.0;   // metres
  double yaw_error = 0.0;  // radians, signed, wrapped
};

struct Accuracy {
  std::vector<FacilityError> facilities;  // found facilities only
  double max_xy_error = 0.0;              // metres
  double rms_xy_error = 0.0;
  double max_abs_yaw_error = 0.0;         // radians
  double rms_yaw_error = 0.0;
  double mean_predicted_sigma_xy = 0.0;   // metres: mean sqrt(σx² + σy²)
  // Whether the reported σ can be trusted: the mean of (error / σ)² over the
  // facilities with σ > 0 is 1 when σ is the true spread, below 1 when it is
  // conservative, above 1 when it promises more than the capture delivers.
  double mean_normalised_xy_error2 = 0.0;   // (xy error / σ_xy)²
  double mean_normalised_yaw_error2 = 0.0;  // (yaw error / σ_yaw)²
  int beyond_2_sigma_xy = 0;                // facilities whose xy error exceeds 2 σ_xy
};

// Errors of the found facilities against `truth` (plant id -> true pose);
// nullopt when there is no truth or no facility was found.
std::optional<Accuracy> CompareWithTruth(const Shadow& shadow, const std::optional<SimulationSpec>& truth);

std::string ReportJson(const Plant& plant, const Observations& observations, const Shadow& shadow,
                       const std::vector<std::string>& messages);

}  // namespace plantshadow
