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
// Heights (HeightMode::kMeasured, the adjusted chain): the plan puts a mark at
//   z_p = floor(x, y) + base_height + marker.z   ± sqrt(σ_floor² + σ_mount²)
// (plant/floor.h: the floor's tolerance or its surveyed heights); the tag's
// quad gives its range, divided by the batch's print scale calibrated from the
// landmarks' quads (survey/mark_height.h); the mark is the least-squares point
// of both along its ray (geometry/ranged_mark.h), and σ_xy carries the height's
// uncertainty. The range alone gives the facility's measured base height; one
// more than 3 σ off the plan is reported (a message and FacilityResult::height)
// and placed by its range alone. A quad that is not square falls back to the
// plan's height with its σ, and says so.
//
// Every facility carries the (x, y, yaw) covariance propagated from the camera
// covariance, the bearing's angular σ, the homography's yaw σ, the height and
// the marker mounting σ (per facility in the plant file; geometry/
// facility_uncertainty.h); where the paper method's σ comes from is in
// paper_solver.h. Every landmark is listed: seen ones with their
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

// kMeasured: each mark's height from its tag's range and the plan's height as a
// prior (survey/mark_height.h); kAssumed: the mark at the plan's height, exactly
// (the method before issue 14; the paper method always assumes).
enum class HeightMode { kMeasured, kAssumed };
const char* ToString(HeightMode mode);  // "measured" | "assumed"

struct SolveOptions {
  SolveMethod method = SolveMethod::kAdjusted;
  HeightMode height = HeightMode::kMeasured;
  // The corner σ the range assumes at least (pixels): 0.1 px worst-corner, a stated
  // assumption for real, gamma-encoded camera frames (issue 14) until measured.
  double min_corner_sigma_px = 0.1;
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
