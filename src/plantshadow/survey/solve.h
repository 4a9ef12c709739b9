// Solve: observations of one scan -> the digital shadow (model/shadow.h).
//
//   bearing_k   = TrueCameraFromView(axes, reported_k) * ray(K_k, centre_k)       (model/view_geometry.h)
//   landmark i  = one bearing, the mean of its sightings' (σ / sqrt(n))
//   camera      = ShadowSolver::SolveCamera over the landmarks' bearings
//   facility i  = ShadowSolver::LocateFacility for each sighting of its mark,
//                 the sightings combined by their information (inverse covariance)
// with the solver of `options.method` (shadow_solver.h): AdjustedSolver
// (adjusted_solver.h) or PaperSolver (paper_solver.h), each a chain of its own.
//
// Every facility carries the (x, y, yaw) covariance propagated from the camera
// covariance, the bearing's angular σ, the homography's yaw σ and the marker
// mounting σ (geometry/facility_uncertainty.h); where the paper method's σ comes
// from is in paper_solver.h. Every landmark is listed: seen ones with their
// residual and, when the resection rejected one, the reason; unseen ones as such.
//
// Errors: fewer than 3 landmarks seen (the message names the ones not seen),
// and the solver's own errors (with the facility and tag they concern). A
// facility whose tag was not seen is listed with found = false, never with an
// invented pose.
#pragma once

#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/adjusted_resection.h"
#include "plantshadow/model/observations.h"
#include "plantshadow/model/shadow.h"
#include "plantshadow/plant/plant.h"
#include "plantshadow/survey/shadow_solver.h"

namespace plantshadow {

struct SolveOptions {
  SolveMethod method = SolveMethod::kAdjusted;
  double mounting_sigma_position = 0.002;     // metres per axis
  double mounting_sigma_yaw = 0.0034906585;   // radians (0.2 deg)
  AdjustedResectionOptions resection;
  Status Check() const;
};

struct Solution {
  Shadow shadow;
  std::string resection_report;  // the resection's brief report
  std::vector<std::string> messages;  // for people: rejected landmarks, facilities not seen
};

Result<Solution> SolveShadow(const Plant& plant, const Observations& observations, const SolveOptions& options = {});

// One step of SolveShadow on its own: a fine sighting of a measure mark as the
// solvers take it (true bearings of its centre and corners, σ of the bearing
// from angular_sigma and pixel_sigma, σ of its yaw from the corners).
MarkSighting MarkSightingOf(const Observations& observations, const TagObservation& tag, double quad_edge);

// Information-weighted mean of planar estimates of one mark or facility (yaw
// unwrapped about the first; z the plain mean): how SolveShadow and the joint
// solver combine several sightings.
PlanarEstimate CombinePlanarEstimates(const std::vector<PlanarEstimate>& estimates);

}  // namespace plantshadow
