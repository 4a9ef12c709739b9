// Joint adjustment of several cameras: the observations of every camera of a
// plant (one Observations unit per camera, model/observations.h) -> one shadow.
//
//   min over {R_k, c_k}, {X_i}, {Y_t} of
//       sum_(k,i) rho(|W E^T b(R_k, c_k, X_i)|^2)                 landmark i seen by camera k
//     + sum_(k,t) rho(|W E^T b(R_k, c_k, Y_t)|^2)                 tie mark t seen by camera k
//     + sum_i |(X_i - X_i^survey) / sigma_survey_i|^2             survey priors
// with b, E, W the bearing residual of geometry/adjusted_resection.h (each
// camera's angular σ from its unit), R_k = Exp(delta_k) R_k0 (left perturbation,
// as in adjusted_resection.h), rho the Huber loss (`huber_threshold`), and Y_t
// the 3D position of a TIE MARK: a facility's measure mark seen by at least two
// cameras, intersected from its rays with no height assumption. Marks seen by
// one camera carry no information on the poses (two unknowns, two residuals);
// they are located afterwards at the adjusted pose by the adjusted chain
// (LocateFacilityAdjusted: the ray cut with the mark's plane of the flat model).
//
// Start: every camera that sees >= 3 landmarks by its own adjusted resection;
// then, repeatedly, a camera with fewer landmarks by a resection on its
// landmarks plus the tie marks it shares with cameras already started (their
// positions cut from a started camera's ray at the mark's nominal height, with
// a 0.05 m prior σ for the start only). A camera is solvable when it sees >= 3
// landmarks, or when landmarks + tie marks >= 3 and tie marks >= min_tie_marks
// ("a camera added without a new survey").
//
// Landmark rejection across cameras: after convergence each landmark's cost
//   T_i = sum over the cameras k that see it of |r_ki|^2 + |prior_i|^2
// is approximately chi-square with 2 n_i degrees of freedom (the prior's three
// residuals balance X_i's three parameters). The landmark with the smallest
// p-value below `rejection_alpha` is rejected (all its sightings and its prior
// leave the problem) and the problem re-solved, as long as every camera stays
// solvable and at least 4 landmarks remain.
//
// Covariance (ceres::Covariance, the full problem's information inverted):
// each camera's 6x6 [delta_theta, delta_c] block, and each tie mark's 3x3. A
// tie-mark facility's (x, y) comes from its Y_t with that covariance; its yaw is
// the information-weighted mean of the yaws its cameras measure (each with the
// chain's σ); the facility pose follows by P_F = P_M (F_M)^-1 with the mounting
// σ (as facility_uncertainty.h). The correlation between a tie mark's position
// and its yaw (through the camera rotation) is neglected.
//
// Errors (typed, naming what they concern): a unit whose camera id is not in the
// plant or appears twice, a plant without a `cameras:` list, inputs SolveShadow
// refuses, a camera that cannot be solved (it says how many landmarks and tie
// marks it had), a failed adjustment.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/facility_uncertainty.h"
#include "plantshadow/model/observations.h"
#include "plantshadow/model/shadow.h"
#include "plantshadow/plant/plant.h"
#include "plantshadow/survey/solve.h"

namespace plantshadow {

struct JointSolveOptions {
  SolveOptions single;              // mounting σ, the per-camera start's resection options
  double huber_threshold = 3.0;     // normalised units, per bearing block
  double rejection_alpha = 1e-3;    // chi-square test level of a landmark's cost
  bool reject_outliers = true;
  int min_tie_marks = 4;            // a camera with < 3 landmarks needs this many tie marks
  int max_iterations = 100;
  Status Check() const;
};

// Per camera: its adjusted pose and what it contributed.
struct JointCameraReport {
  std::string id;
  std::string camera;                  // the unit's Describe()
  CameraPoseWithCovariance pose;
  std::vector<std::string> landmarks;  // ids used (not rejected)
  int tie_marks = 0;                   // marks it shares with other cameras
  int single_marks = 0;                // marks only it saw
  int bearings = 0;                    // residual blocks it has in the adjustment
  double rms_normalised = 0.0;         // RMS of its normalised bearing residuals (1 = as σ predicts)
  double max_normalised = 0.0;
  bool through_tie_marks = false;      // solved with < 3 landmarks
  double camera_seconds = 0.0;         // its scan's camera time
};

struct JointLandmarkReport {
  std::string id;
  int tag_id = -1;
  std::vector<std::string> cameras;  // that saw it
  bool rejected = false;
  double chi2 = 0.0;                 // T_i at the last solve it was part of
  int dof = 0;
  double p_value = 1.0;
  double shift = 0.0;                // |X_i - survey| at the solution, metres (before rejection if rejected)
  std::string message;
};

struct JointFacilityReport {
  std::string id;
  std::vector<std::string> cameras;  // that measured its mark
  bool tie_mark = false;             // its (x, y) intersected from >= 2 cameras
  double marker_z = 0.0;             // the intersected height of a tie mark, metres
};

struct JointSolution {
  Shadow shadow;  // facilities (FacilityResult::cameras set), landmarks; shadow.cameras every camera
  std::vector<JointCameraReport> cameras;
  std::vector<JointLandmarkReport> landmarks;
  std::vector<JointFacilityReport> facilities;
  std::vector<std::string> messages;  // for people: rejections, cameras through tie marks, not seen
  std::string report;                 // a brief report of the adjustment
  int solves = 0;
};

Result<JointSolution> SolveJointShadow(const Plant& plant, const std::vector<Observations>& units,
                                       const JointSolveOptions& options = {});

// Upper tail of the chi-square distribution with an even number of degrees of
// freedom: P(chi2_dof > x) = exp(-x/2) sum_{j < dof/2} (x/2)^j / j!.
double ChiSquareSurvivalEvenDof(double x, int dof);

}  // namespace plantshadow
