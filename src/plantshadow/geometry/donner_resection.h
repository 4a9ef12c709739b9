// The paper's camera resection (section 3.4, after Donner): camera pose from
// the bearings of n >= 3 surveyed landmarks.
//
//   d_ij^2 = |P_L_i - P_L_j|^2                                   (Eq. 2)
//   u_i    = unit bearing of landmark i in C                     (Eq. 3)
//   d_ij^2 = t_i^2 + t_j^2 - 2 t_i t_j u_i . u_j,  all i < j     (Eq. 4)
//            solved for the ray lengths t_i > 0 by least squares
//   C_L_i  = t_i u_i                                             (Eq. 5)
//   P_L_i  = Delta + m R C_L_i                                   (Eq. 6, EstimateHelmert)
//
// Initialisation of the t_i (the least-squares problem of Eq. 4 has several
// local minima; the three-landmark case is Grunert's problem with up to four
// solutions): pick the three landmarks spanning the largest triangle; with t_0
// as the only unknown, Eq. 4 for the pairs (0,1) and (0,2) gives
//   t_k = t_0 c_0k +- sqrt(d_0k^2 - t_0^2 (1 - c_0k^2)),  c_0k = u_0 . u_k,
// and the remaining equation (1,2) becomes a function of t_0 on
// (0, min_k d_0k / sin angle_0k]. A coarse search over `search_steps` samples
// of t_0 for each of the four sign branches finds every sign change (refined by
// bisection to machine precision) and every near-zero local minimum: these are
// all the real solutions with positive t. For each candidate the other
// landmarks' t_k are started from the similarity of the three (projection of
// the transformed landmark onto its ray); Eq. 4 over all pairs is then solved
// by Ceres (t_i >= min_ray_length), followed by the Helmert fit. The candidate
// with the smallest Helmert RMS wins; candidates within `tie_tolerance` of the
// best (always the case for n = 3, where every Grunert solution fits exactly)
// are told apart by the pan-axis hint: the one whose pan axis (C's +z) lies
// nearest `pan_axis_hint_in_plant` (default straight down, a ceiling camera;
// the paper's condition that C's z is not parallel to the plant floor).
// `ambiguous` reports when the hint decided.
//
// Preconditions on the input (typed errors naming the landmark): n >= 3,
// finite positions and bearings, |u| = 1 within 1e-6, no two landmarks closer
// than 1 mm or seen along the same bearing, landmarks not all collinear.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/helmert.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

struct LandmarkBearing {
  std::string id;                                          // the landmark's name, for messages
  Eigen::Vector3d x_in_plant = Eigen::Vector3d::Zero();   // surveyed position P_L_i, metres
  Eigen::Vector3d bearing_in_camera = Eigen::Vector3d::UnitZ();  // u_i, unit
};

struct DonnerResectionOptions {
  int search_steps = 4000;           // samples of t_0 in the coarse search
  double min_ray_length = 1e-3;      // metres, lower bound of every t_i
  double unit_tolerance = 1e-6;      // | |u| - 1 | allowed
  double tie_tolerance = 1e-6;       // metres of Helmert RMS: candidates this close are a tie
  Eigen::Vector3d pan_axis_hint_in_plant = Eigen::Vector3d(0.0, 0.0, -1.0);
  int max_iterations = 200;

  Status Check() const;
};

struct DonnerResection {
  Sim3d plant_from_camera_sim3;  // Eq. 6 with the paper's scale m
  Rigid3d plant_from_camera;     // the same rotation and translation (m dropped)
  Eigen::Vector3d alpha_beta_gamma = Eigen::Vector3d::Zero();  // Eq. 6 angles, radians
  std::vector<double> ray_lengths;                 // t_i, metres, input order
  std::vector<double> distance_residuals;          // Eq. 4 residual per pair (i<j, row-major), metres^2
  std::vector<Eigen::Vector3d> helmert_residuals;  // P_L_i - plant_from_camera_sim3 * C_L_i, metres
  double helmert_rms = 0.0;                        // metres
  int num_candidates = 0;  // distinct starts that converged (Grunert solutions)
  bool ambiguous = false;  // more than one candidate fitted equally well; the pan-axis hint decided
};

Result<DonnerResection> SolveDonnerResection(const std::vector<LandmarkBearing>& landmarks,
                                             const DonnerResectionOptions& options = {});

}  // namespace plantshadow
