// The move between two stand-stills of a track (issue 18's motion model, step
// 4): its path, its length, and the moments of first motion and of arrival.
//
// Path: the stand-still position A, the moving samples between the two
// stand-stills (outliers left out) smoothed by a component-wise running median
// over +-smoothing_half_s (a median keeps right-angle corners, a mean cuts
// them), simplified by Douglas-Peucker with tolerance max(dp_sigmas sigma,
// dp_min_m), and the stand-still position B. length = that polyline's length
// (the distance the carrier travelled as the RTLS saw it, noise removed).
// Progress s_i of a sample = arc length of its nearest point on the path, the
// first and last legs extended beyond A and B so that a sample at rest has
// zero-mean progress noise (no bias from clamping at the ends).
// Departure: a trapezoidal start from rest fitted (Ceres, Huber loss at
// 2 sigma) to the progress of the samples from plateau_s before the end of
// stand-still A until the first sample past min(length / 2, ramp_window_m):
//   s(t) = 0 for t < t0;  a (t - t0)^2 / 2 until v / a;  v (t - t0) - v^2 / (2a) after,
// parameters t0, a in [0.05, 20] m/s^2, v in [0.05, 4] m/s. Arrival: the same,
// mirrored, at B (L - s against t1 - t). Only the ends are fitted, so a pause
// or a slow-down half-way does not bias t0 or t1; the acceleration is part of
// the model, so neither the stop radius nor the ramp time shifts them. A side
// with fewer than 2 moving samples in its window is not fitted (ok = false).
// sigma_t0/sigma_t1: the fit's standard deviation of t0/t1 (from the Jacobian,
// scaled by the estimated noise).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/flow/rtls_trace.h"

namespace plantshadow {

struct MoveFitOptions {
  double smoothing_half_s = 1.0;
  double dp_sigmas = 3.0;
  double dp_min_m = 0.15;
  double plateau_s = 6.0;
  double ramp_window_m = 5.0;
  bool refine_corners = true;     // corners where the fitted straight legs meet
  bool whole_move = true;         // fit both ends at once (shared cruise speed and length)
  bool symmetric_ramps = true;    // one ramp time for acceleration and braking
  double max_whole_rms_sigmas = 2.0;
  // One acceleration per track (a vehicle's drive limit), estimated from all
  // its whole moves at once (see SharedAccelRefit); the moves are refitted with it.
  bool shared_accel = true;
};

struct MoveEnd {
  bool ok = false;
  double t = 0.0;        // t0 (departure) or t1 (arrival)
  double sigma_t = 0.0;  // s
  double accel = 0.0, speed = 0.0;
};

struct MoveFit {
  std::vector<Eigen::Vector2d> path;
  double length = 0.0;
  MoveEnd departure, arrival;
  bool whole = false;       // the times come from the whole-move fit
  double whole_rms = 0.0;   // its rms residual, m
  double accel = 0.0;       // m/s^2, the whole fit's (first) ramp acceleration
  // The samples of the whole fit: times relative to t_ref, signed progress.
  double t_ref = 0.0;
  std::vector<double> whole_t, whole_p;
};

// Samples [from, to] of `s` (indices, inclusive) span the move with the end of
// stand-still A at index a_last (or none: the track starts moving) and the
// start of stand-still B at b_first (or none: the track ends moving).
// `outlier` flags samples left out. sigma: the track's noise (per axis).
MoveFit FitMove(const std::vector<RtlsSample>& s, const std::vector<bool>& outlier, size_t from, size_t to,
                std::optional<Eigen::Vector2d> a, size_t a_last, std::optional<Eigen::Vector2d> b, size_t b_first,
                double sigma, const MoveFitOptions& options);

// The shared acceleration of a track's moves (MoveFitOptions::shared_accel).
// A carrier's ramp is hard to see in one move under UWB noise (its first
// metre is a few sigma), so the start and the ramp time of one move trade off
// against each other (sigma_t0 ~ sigma_tau / 2). A vehicle accelerates and
// brakes at its drive's limit, the same on every move: the acceleration that
// minimises the summed robust cost of all whole moves of the track (each
// refitted with only t0 and T free, the ramp time following from L, T and a),
// searched on a log grid over [0.1, 4] m/s^2 and refined by golden section,
// is applied to every whole move whose refit rms stays <= max_whole_rms_sigmas
// sigma. Needs >= 2 whole moves (else nothing changes). Returns the
// acceleration used (0 if none).
double SharedAccelRefit(std::vector<MoveFit*> moves, double sigma, const MoveFitOptions& options);

// Exposed for tests: arc length of the point of `path` nearest p, the first
// and last legs extended beyond the ends (negative before the start).
double SignedProgress(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& p);
// Douglas-Peucker simplification keeping the first and last point.
std::vector<Eigen::Vector2d> SimplifyPolyline(const std::vector<Eigen::Vector2d>& points, double tolerance);

}  // namespace plantshadow
