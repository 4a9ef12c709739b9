#include "plantshadow/flow/move_fit.h"

#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace plantshadow {
namespace {

double MedianValue(std::vector<double>* v) {
  const size_t mid = v->size() / 2;
  std::nth_element(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(mid), v->end());
  return (*v)[mid];
}

// Progress from rest: 0 before t0, a (t - t0)^2 / 2 until v / a, then v (t - t0) - v^2 / (2a).
template <typename T>
T RampProgress(const T& t, const T& t0, const T& a, const T& v) {
  const T u = t - t0;
  if (u <= T(0.0)) return T(0.0);
  const T ramp = v / a;
  if (u < ramp) return T(0.5) * a * u * u;
  return v * u - v * v / (T(2.0) * a);
}

struct RampResidual {
  double t, s;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(s) - RampProgress(T(t), p[0], p[1], p[2]);
    return true;
  }
};

// Fits (t0, a, v) to (t_i, s_i), times relative to t_ref; returns the cost.
double SolveRamp(const std::vector<double>& t, const std::vector<double>& s, double sigma, double p[3]) {
  ceres::Problem problem;
  for (size_t i = 0; i < t.size(); ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RampResidual, 1, 3>(new RampResidual{t[i], s[i]}),
                             new ceres::HuberLoss(2.0 * sigma), p);
  }
  problem.SetParameterLowerBound(p, 1, 0.05);
  problem.SetParameterUpperBound(p, 1, 20.0);
  problem.SetParameterLowerBound(p, 2, 0.05);
  problem.SetParameterUpperBound(p, 2, 4.0);
  ceres::Solver::Options options;
  options.max_num_iterations = 50;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return summary.final_cost;
}

// sigma of t0 from the Jacobian at the solution (finite differences), noise sigma.
double SigmaT0(const std::vector<double>& t, const double p[3], double sigma) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (const double ti : t) {
    Eigen::Vector3d j;
    for (int k = 0; k < 3; ++k) {
      double q[3] = {p[0], p[1], p[2]};
      const double e = 1e-4 * std::max(1.0, std::abs(q[k]));
      q[k] += e;
      const double up = RampProgress(ti, q[0], q[1], q[2]);
      q[k] -= 2.0 * e;
      j[k] = (up - RampProgress(ti, q[0], q[1], q[2])) / (2.0 * e);
    }
    h += j * j.transpose();
  }
  const Eigen::Matrix3d cov = h.completeOrthogonalDecomposition().pseudoInverse();
  return sigma * std::sqrt(std::max(0.0, cov(0, 0)));
}

// One end: (time, progress-from-this-end) pairs, `moving` of them after the stand-still.
MoveEnd FitRampEnd(const std::vector<double>& t, const std::vector<double>& s, int moving, double t_guess,
                   double sigma) {
  MoveEnd end;
  if (moving < 2 || t.size() < 4) return end;
  const double t_ref = t_guess;
  std::vector<double> rel(t.size());
  for (size_t i = 0; i < t.size(); ++i) rel[i] = t[i] - t_ref;
  const double v0 = std::clamp((s.back() - s.front()) / std::max(rel.back() - rel.front(), 0.5), 0.2, 2.0);
  double best = std::numeric_limits<double>::infinity();
  double best_p[3] = {0.0, 0.5, v0};
  for (const double start : {-2.0, 0.0, 1.5}) {
    double p[3] = {start, 0.5, v0};
    const double cost = SolveRamp(rel, s, sigma, p);
    if (cost < best) {
      best = cost;
      std::copy(p, p + 3, best_p);
    }
  }
  end.ok = std::isfinite(best) && best_p[0] >= rel.front() - 1.0 && best_p[0] <= rel.back();
  end.t = t_ref + best_p[0];
  end.accel = best_p[1];
  end.speed = best_p[2];
  end.sigma_t = SigmaT0(rel, best_p, sigma);
  return end;
}

// The whole move from rest to rest over length L: t0, duration T, ramp times
// tau_k = f_k T / 2 (f_k in [0, 1]); cruise speed v = L / (T - (tau_1 + tau_2) / 2).
template <typename T>
T TrapezoidProgress(const T& t, const T& t0, const T& duration, const T& f1, const T& f2, double L) {
  const T tau1 = f1 * duration * T(0.5), tau2 = f2 * duration * T(0.5);
  const T v = T(L) / (duration - T(0.5) * (tau1 + tau2));
  const T u = t - t0;
  if (u <= T(0.0)) return T(0.0);
  if (u >= duration) return T(L);
  if (u < tau1) return T(0.5) * v * u * u / tau1;
  if (u > duration - tau2) return T(L) - T(0.5) * v * (duration - u) * (duration - u) / tau2;
  return v * (u - T(0.5) * tau1);
}

struct TrapezoidResidual {
  double t, s, L;
  bool symmetric;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(s) - TrapezoidProgress(T(t), p[0], p[1], p[2], symmetric ? p[2] : p[3], L);
    return true;
  }
};

// Returns the rms residual (robust fit with Huber loss); p = {t0 - t_ref, T, f1, f2}.
double SolveTrapezoid(const std::vector<double>& t, const std::vector<double>& s, double L, double sigma,
                      bool symmetric, double p[4]) {
  ceres::Problem problem;
  for (size_t i = 0; i < t.size(); ++i) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<TrapezoidResidual, 1, 4>(new TrapezoidResidual{t[i], s[i], L, symmetric}),
        new ceres::HuberLoss(2.0 * sigma), p);
  }
  problem.SetParameterLowerBound(p, 1, 0.2);
  for (int k = 2; k < 4; ++k) {
    problem.SetParameterLowerBound(p, k, 1e-3);
    problem.SetParameterUpperBound(p, k, 1.0);
  }
  ceres::Solver::Options options;
  options.max_num_iterations = 60;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  double ss = 0.0;
  for (size_t i = 0; i < t.size(); ++i) {
    const double r = s[i] - TrapezoidProgress(t[i], p[0], p[1], p[2], symmetric ? p[2] : p[3], L);
    ss += r * r;
  }
  return std::sqrt(ss / static_cast<double>(t.size()));
}

// The trapezoid of a given acceleration a over L in time T: the ramp time tau
// solves tau (T - tau) = L / a (cruise v = a tau); a move too short for a
// trapezoid at that acceleration is a triangle (tau = T / 2).
template <typename T>
T RampFraction(const T& duration, double L, double a) {
  using std::sqrt;
  const T disc = duration * duration - T(4.0 * L / a);
  if (disc <= T(0.0)) return T(1.0);
  return (duration - sqrt(disc)) / duration;  // f = 2 tau / T
}

struct FixedAccelResidual {
  double t, s, L, a;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    const T f = RampFraction(p[1], L, a);
    r[0] = T(s) - TrapezoidProgress(T(t), p[0], p[1], f, f, L);
    return true;
  }
};

// Refits t0 and T of a whole move at acceleration a (p = {t0 - t_ref, T} in
// and out); returns the robust cost, *rms the plain rms residual.
double SolveFixedAccel(const MoveFit& fit, double a, double sigma, double p[2], double* rms) {
  ceres::Problem problem;
  for (size_t i = 0; i < fit.whole_t.size(); ++i) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FixedAccelResidual, 1, 2>(
                                 new FixedAccelResidual{fit.whole_t[i], fit.whole_p[i], fit.length, a}),
                             new ceres::HuberLoss(2.0 * sigma), p);
  }
  problem.SetParameterLowerBound(p, 1, 0.2);
  ceres::Solver::Options options;
  options.max_num_iterations = 30;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  double ss = 0.0;
  const double f = RampFraction(p[1], fit.length, a);
  for (size_t i = 0; i < fit.whole_t.size(); ++i) {
    const double r = fit.whole_p[i] - TrapezoidProgress(fit.whole_t[i], p[0], p[1], f, f, fit.length);
    ss += r * r;
  }
  *rms = std::sqrt(ss / static_cast<double>(std::max<size_t>(fit.whole_t.size(), 1)));
  return summary.final_cost;
}

// The summed robust cost of all moves at acceleration a.
double SharedAccelCost(const std::vector<MoveFit*>& moves, double a, double sigma) {
  double cost = 0.0;
  for (const MoveFit* m : moves) {
    double p[2] = {m->departure.t - m->t_ref, m->arrival.t - m->departure.t};
    double rms = 0.0;
    cost += SolveFixedAccel(*m, a, sigma, p, &rms);
  }
  return cost;
}

double PolylineLength(const std::vector<Eigen::Vector2d>& r) {
  double d = 0.0;
  for (size_t i = 1; i < r.size(); ++i) d += (r[i] - r[i - 1]).norm();
  return d;
}

void SimplifyRange(const std::vector<Eigen::Vector2d>& p, size_t a, size_t b, double tol, std::vector<bool>* keep) {
  if (b <= a + 1) return;
  const Eigen::Vector2d d = p[b] - p[a];
  const double len = d.norm();
  double worst = -1.0;
  size_t at = a;
  for (size_t i = a + 1; i < b; ++i) {
    const Eigen::Vector2d q = p[i] - p[a];
    const double dist = len > 1e-12 ? std::abs(d.x() * q.y() - d.y() * q.x()) / len : q.norm();
    if (dist > worst) {
      worst = dist;
      at = i;
    }
  }
  if (worst <= tol) return;
  (*keep)[at] = true;
  SimplifyRange(p, a, at, tol, keep);
  SimplifyRange(p, at, b, tol, keep);
}

// The smoothed moving samples (component-wise running median over +-half seconds of all kept samples).
std::vector<Eigen::Vector2d> SmoothedMovingPoints(const std::vector<RtlsSample>& s, const std::vector<bool>& outlier,
                                                  size_t from, size_t to, size_t first_moving, size_t last_moving,
                                                  double half) {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> xs, ys;
  size_t lo = from;
  for (size_t i = first_moving; i <= last_moving && i <= to; ++i) {
    if (outlier[i]) continue;
    while (s[lo].t < s[i].t - half) ++lo;
    xs.clear();
    ys.clear();
    for (size_t j = lo; j <= to && s[j].t <= s[i].t + half; ++j) {
      if (outlier[j]) continue;
      xs.push_back(s[j].x);
      ys.push_back(s[j].y);
    }
    points.emplace_back(MedianValue(&xs), MedianValue(&ys));
  }
  return points;
}

// Both ends at once (see the header): replaces the end fits when it fits.
void FitWholeMove(const std::vector<RtlsSample>& s, const std::vector<bool>& outlier, size_t from, size_t to,
                  size_t a_last, size_t b_first, double sigma, const MoveFitOptions& o, MoveFit* fit) {
  std::vector<double> t, p;
  const double t_ref = s[a_last].t;
  int moving = 0;
  for (size_t i = from; i <= to; ++i) {
    if (outlier[i] || s[i].t < s[a_last].t - o.plateau_s || s[i].t > s[b_first].t + o.plateau_s) continue;
    t.push_back(s[i].t - t_ref);
    p.push_back(SignedProgress(fit->path, {s[i].x, s[i].y}));
    moving += p.back() > 0.1 * fit->length && p.back() < 0.9 * fit->length;
  }
  if (moving < 2 || !(fit->length > 0.0)) return;
  const double t0 = fit->departure.ok ? fit->departure.t - t_ref : 0.0;
  const double t1 = fit->arrival.ok ? fit->arrival.t - t_ref : s[b_first].t - t_ref;
  double best[4] = {t0, std::max(t1 - t0, 0.5), 0.5, 0.5};
  const double rms = SolveTrapezoid(t, p, fit->length, sigma, o.symmetric_ramps, best);
  fit->whole_rms = rms;
  if (!(rms <= o.max_whole_rms_sigmas * sigma) || !std::isfinite(best[0])) return;
  fit->whole = true;
  const double tau = best[2] * best[1] * 0.5;
  fit->accel = fit->length / (best[1] - 0.5 * (best[2] + (o.symmetric_ramps ? best[2] : best[3])) * best[1] * 0.5) / tau;
  fit->t_ref = t_ref;
  fit->whole_t = std::move(t);
  fit->whole_p = std::move(p);
  fit->departure.ok = fit->arrival.ok = true;
  fit->departure.t = t_ref + best[0];
  fit->arrival.t = t_ref + best[0] + best[1];
}

// Squared distance from q to the segment a b.
double SegmentDistance2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& q) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((q - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + u * d - q).squaredNorm();
}

// Corners of the simplified path placed where the straight legs meet: every
// raw sample assigned to its nearest leg, each leg's line fitted to its
// samples (total least squares; through A for the first leg and through B for
// the last, which are known from the stand-stills), neighbouring lines
// intersected; three rounds. A smoothed corner is cut (the path too short by
// up to 2-10 % at 2 Hz), a Douglas-Peucker vertex is the noisiest point near it.
void RefineCorners(const std::vector<Eigen::Vector2d>& samples, bool fixed_start, bool fixed_end,
                   std::vector<Eigen::Vector2d>* path) {
  const size_t m = path->size();
  if (m < 3) return;
  struct Line {
    Eigen::Vector2d point, dir;
    bool ok = false;
  };
  for (int round = 0; round < 3; ++round) {
    std::vector<std::vector<Eigen::Vector2d>> legs(m - 1);
    for (const Eigen::Vector2d& q : samples) {
      size_t best = 0;
      double best_d2 = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k + 1 < m; ++k) {
        const double d2 = SegmentDistance2((*path)[k], (*path)[k + 1], q);
        if (d2 < best_d2) {
          best_d2 = d2;
          best = k;
        }
      }
      legs[best].push_back(q);
    }
    std::vector<Line> lines(m - 1);
    for (size_t k = 0; k + 1 < m; ++k) {
      const bool through_a = fixed_start && k == 0, through_b = fixed_end && k + 2 == m;
      const std::vector<Eigen::Vector2d>& pts = legs[k];
      if (pts.size() < (through_a || through_b ? 2u : 3u)) continue;
      Eigen::Vector2d centre = Eigen::Vector2d::Zero();
      if (through_a) {
        centre = path->front();
      } else if (through_b) {
        centre = path->back();
      } else {
        for (const Eigen::Vector2d& q : pts) centre += q;
        centre /= static_cast<double>(pts.size());
      }
      Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
      for (const Eigen::Vector2d& q : pts) c += (q - centre) * (q - centre).transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(c);
      lines[k] = {centre, eig.eigenvectors().col(1), true};
    }
    for (size_t k = 1; k + 1 < m; ++k) {
      const Line &l0 = lines[k - 1], &l1 = lines[k];
      if (!l0.ok || !l1.ok) continue;
      const double cross = l0.dir.x() * l1.dir.y() - l0.dir.y() * l1.dir.x();
      if (std::abs(cross) < 0.2) continue;  // nearly parallel: no sharp corner
      const Eigen::Vector2d d = l1.point - l0.point;
      const Eigen::Vector2d corner = l0.point + ((d.x() * l1.dir.y() - d.y() * l1.dir.x()) / cross) * l0.dir;
      if ((corner - (*path)[k]).norm() < 1.5) (*path)[k] = corner;
    }
  }
}

}  // namespace

double SharedAccelRefit(std::vector<MoveFit*> moves, double sigma, const MoveFitOptions& o) {
  std::erase_if(moves, [](const MoveFit* m) { return !m->whole || m->whole_t.empty(); });
  if (moves.size() < 2) return 0.0;
  // Coarse log grid, then golden section in the best cell (the cost is smooth in log a).
  constexpr int kGrid = 12;
  const double lo = std::log(0.1), hi = std::log(4.0), step = (hi - lo) / (kGrid - 1);
  int best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kGrid; ++i) {
    const double c = SharedAccelCost(moves, std::exp(lo + step * i), sigma);
    if (c < best_cost) {
      best_cost = c;
      best = i;
    }
  }
  double a = std::max(lo, lo + step * (best - 1)), b = std::min(hi, lo + step * (best + 1));
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = SharedAccelCost(moves, std::exp(x1), sigma), f2 = SharedAccelCost(moves, std::exp(x2), sigma);
  for (int it = 0; it < 12; ++it) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = SharedAccelCost(moves, std::exp(x1), sigma);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = SharedAccelCost(moves, std::exp(x2), sigma);
    }
  }
  const double accel = std::exp(0.5 * (a + b));
  for (MoveFit* m : moves) {
    double p[2] = {m->departure.t - m->t_ref, m->arrival.t - m->departure.t};
    double rms = 0.0;
    SolveFixedAccel(*m, accel, sigma, p, &rms);
    if (!(rms <= o.max_whole_rms_sigmas * sigma) || !std::isfinite(p[0]) || !std::isfinite(p[1])) continue;
    m->departure.t = m->t_ref + p[0];
    m->arrival.t = m->t_ref + p[0] + p[1];
    m->accel = accel;
  }
  return accel;
}

double SignedProgress(const std::vector<Eigen::Vector2d>& r, const Eigen::Vector2d& p) {
  if (r.size() < 2) return 0.0;
  double best_d2 = std::numeric_limits<double>::infinity(), best_s = 0.0, s0 = 0.0;
  for (size_t i = 1; i < r.size(); ++i) {
    const Eigen::Vector2d seg = r[i] - r[i - 1];
    const double len2 = seg.squaredNorm();
    const double lo = i == 1 ? -std::numeric_limits<double>::infinity() : 0.0;
    const double hi = i + 1 == r.size() ? std::numeric_limits<double>::infinity() : 1.0;
    const double u = len2 > 0.0 ? std::clamp((p - r[i - 1]).dot(seg) / len2, lo, hi) : 0.0;
    const double d2 = (r[i - 1] + u * seg - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s0 + u * std::sqrt(len2);
    }
    s0 += std::sqrt(len2);
  }
  return best_s;
}

std::vector<Eigen::Vector2d> SimplifyPolyline(const std::vector<Eigen::Vector2d>& p, double tolerance) {
  if (p.size() <= 2) return p;
  std::vector<bool> keep(p.size(), false);
  keep.front() = keep.back() = true;
  SimplifyRange(p, 0, p.size() - 1, tolerance, &keep);
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < p.size(); ++i) {
    if (keep[i]) out.push_back(p[i]);
  }
  return out;
}

MoveFit FitMove(const std::vector<RtlsSample>& s, const std::vector<bool>& outlier, size_t from, size_t to,
                std::optional<Eigen::Vector2d> a, size_t a_last, std::optional<Eigen::Vector2d> b, size_t b_first,
                double sigma, const MoveFitOptions& o) {
  MoveFit fit;
  // The path runs through the smoothed samples between the stand-stills and
  // plateau_s into each: a stand-still's first/last samples may be the slow end
  // of a ramp (a corner right before B would otherwise be cut).
  size_t first = from, last = to;
  if (a) {
    while (first < a_last && s[first].t < s[a_last].t - o.plateau_s) ++first;
  }
  if (b) {
    while (last > b_first && s[last].t > s[b_first].t + o.plateau_s) --last;
  }
  std::vector<Eigen::Vector2d> points;
  if (a) points.push_back(*a);
  if (first <= last) {
    const std::vector<Eigen::Vector2d> mid = SmoothedMovingPoints(s, outlier, from, to, first, last, o.smoothing_half_s);
    points.insert(points.end(), mid.begin(), mid.end());
  }
  if (b) points.push_back(*b);
  if (points.size() < 2) return fit;
  fit.path = SimplifyPolyline(points, std::max(o.dp_sigmas * sigma, o.dp_min_m));
  {
    std::vector<Eigen::Vector2d> raw;
    for (size_t i = first; i <= last; ++i) {
      if (!outlier[i]) raw.emplace_back(s[i].x, s[i].y);
    }
    if (o.refine_corners) RefineCorners(raw, a.has_value(), b.has_value(), &fit.path);
  }
  fit.length = PolylineLength(fit.path);
  const double reach = std::min(0.5 * fit.length, o.ramp_window_m);
  // Departure: from plateau_s before the end of A to the first sample past `reach`.
  if (a) {
    std::vector<double> t, p;
    int moving = 0;
    for (size_t i = from; i <= to; ++i) {
      if (outlier[i] || s[i].t < s[a_last].t - o.plateau_s) continue;
      const double progress = SignedProgress(fit.path, {s[i].x, s[i].y});
      t.push_back(s[i].t);
      p.push_back(progress);
      // Moving: clearly away from A (the stand-still's last samples may already move).
      moving += progress > 0.1 * fit.length;
      if (i > a_last && progress >= reach) break;
    }
    fit.departure = FitRampEnd(t, p, moving, s[a_last].t, sigma);
  }
  // Arrival: mirrored in time, progress counted from B.
  if (b) {
    std::vector<double> t, p;
    int moving = 0;
    for (size_t i = to + 1; i-- > from;) {
      if (outlier[i] || s[i].t > s[b_first].t + o.plateau_s) continue;
      const double progress = fit.length - SignedProgress(fit.path, {s[i].x, s[i].y});
      t.push_back(-s[i].t);
      p.push_back(progress);
      moving += progress > 0.1 * fit.length;
      if (i < b_first && progress >= reach) break;
    }
    fit.arrival = FitRampEnd(t, p, moving, -s[b_first].t, sigma);
    fit.arrival.t = -fit.arrival.t;
  }
  if (a && b && o.whole_move) FitWholeMove(s, outlier, from, to, a_last, b_first, sigma, o, &fit);
  return fit;
}

}  // namespace plantshadow
