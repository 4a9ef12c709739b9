#include "plantshadow/flow/move_fit.h"

#include <random>

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

constexpr double kMoveT0 = 1765540800.0;

TEST(MoveFit, SignedProgressExtendsTheEndLegs) {
  const std::vector<Eigen::Vector2d> path = {{0, 0}, {4, 0}, {4, 3}};
  EXPECT_NEAR(SignedProgress(path, {-0.5, 0.1}), -0.5, 1e-12);
  EXPECT_NEAR(SignedProgress(path, {2.0, -0.2}), 2.0, 1e-12);
  EXPECT_NEAR(SignedProgress(path, {4.1, 2.0}), 6.0, 1e-12);
  EXPECT_NEAR(SignedProgress(path, {4.0, 3.5}), 7.5, 1e-12);
}

TEST(MoveFit, DouglasPeuckerKeepsTheCorner) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i <= 10; ++i) p.emplace_back(0.4 * i, 0.01 * (i % 2));
  for (int i = 1; i <= 10; ++i) p.emplace_back(4.0, 0.3 * i);
  const auto q = SimplifyPolyline(p, 0.1);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_NEAR(q[1].x(), 4.0, 1e-12);
  EXPECT_NEAR(q[1].y(), 0.0, 0.011);
}

// A carrier stands at A, accelerates at a to v along an L-shaped path, brakes
// into B. Under sigma 0.2 m at 2 Hz the first motion and the arrival come out
// within 1 s, the length within 3 % (a ramp-blind fit is off by v / 2a = 1.7 s).
TEST(MoveFit, TrapezoidalMoveTimesAndLengthUnderNoise) {
  const double a = 0.3, v = 1.0, t_leave = 60.0;
  const std::vector<Eigen::Vector2d> truth_path = {{2, 2}, {8, 2}, {8, 6}};
  const double L = 10.0, ramp = v / a, T = L / v + v / a;
  const auto at = [&](double t) -> Eigen::Vector2d {
    const double u = std::clamp(t - t_leave, 0.0, T);
    const double d = u < ramp ? 0.5 * a * u * u
                     : u > T - ramp ? L - 0.5 * a * (T - u) * (T - u)
                                    : 0.5 * a * ramp * ramp + v * (u - ramp);
    return d <= 6.0 ? Eigen::Vector2d(2.0 + d, 2.0) : Eigen::Vector2d(8.0, 2.0 + d - 6.0);
  };
  int within = 0, runs = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 0.2);
    std::vector<RtlsSample> s;
    for (double t = 0.25 * seed / 10.0; t <= 140.0; t += 0.5) {
      const Eigen::Vector2d p = at(t);
      s.push_back({kMoveT0 + t, p.x() + n(rng), p.y() + n(rng)});
    }
    // Stand-still A up to the sample before t_leave + 1 s, B from t_leave + T - 1 s (as a segmenter gives them).
    size_t a_last = 0, b_first = 0;
    while (s[a_last + 1].t < kMoveT0 + t_leave + 1.0) ++a_last;
    while (s[b_first].t < kMoveT0 + t_leave + T - 1.0) ++b_first;
    const std::vector<bool> outlier(s.size(), false);
    const MoveFit m = FitMove(s, outlier, 0, s.size() - 1, Eigen::Vector2d(2, 2), a_last, Eigen::Vector2d(8, 6),
                              b_first, 0.2, {});
    ASSERT_TRUE(m.departure.ok && m.arrival.ok) << seed;
    ++runs;
    const double e0 = m.departure.t - (kMoveT0 + t_leave), e1 = m.arrival.t - (kMoveT0 + t_leave + T);
    EXPECT_LT(std::abs(e0), 1.0) << seed;
    EXPECT_LT(std::abs(e1), 1.0) << seed;
    EXPECT_NEAR(m.length, L, 0.03 * L) << seed;
    within += std::abs(e0) < 0.5 && std::abs(e1) < 0.5;
    EXPECT_GT(m.departure.sigma_t, 0.0);
    EXPECT_LT(m.departure.sigma_t, 1.0);
  }
  EXPECT_GE(within, 8) << "of " << runs;
}

// One carrier (a = 0.4 m/s^2, v = 1 m/s) makes 24 straight 8 m moves under
// sigma 0.2 m at 2 Hz. Alone, each move's ramp is barely visible and its
// start and duration trade off against its ramp time (rms duration error
// ~0.9 s); with the acceleration shared by all moves the durations are
// closer to the truth and the acceleration comes out within 30 %.
TEST(MoveFit, SharedAccelerationOfOneCarrierTightensTheDurations) {
  const double a = 0.4, v = 1.0, L = 8.0, ramp = v / a, T = L / v + v / a, t_leave = 40.0;
  std::vector<MoveFit> fits;
  std::vector<double> truth_start;
  for (unsigned seed = 1; seed <= 24; ++seed) {
    std::mt19937_64 rng(100 + seed);
    std::normal_distribution<double> n(0.0, 0.2);
    std::vector<RtlsSample> s;
    for (double t = 0.02 * seed; t <= 100.0; t += 0.5) {
      const double u = std::clamp(t - t_leave, 0.0, T);
      const double d = u < ramp ? 0.5 * a * u * u
                       : u > T - ramp ? L - 0.5 * a * (T - u) * (T - u)
                                      : 0.5 * a * ramp * ramp + v * (u - ramp);
      s.push_back({kMoveT0 + t, 1.0 + d + n(rng), 3.0 + n(rng)});
    }
    size_t a_last = 0, b_first = 0;
    while (s[a_last + 1].t < kMoveT0 + t_leave + 1.0) ++a_last;
    while (s[b_first].t < kMoveT0 + t_leave + T - 1.0) ++b_first;
    const std::vector<bool> outlier(s.size(), false);
    fits.push_back(FitMove(s, outlier, 0, s.size() - 1, Eigen::Vector2d(1, 3), a_last, Eigen::Vector2d(9, 3), b_first,
                           0.2, {}));
    ASSERT_TRUE(fits.back().whole) << seed;
  }
  const auto rms_duration_error = [&] {
    double ss = 0.0;
    for (const MoveFit& m : fits) ss += std::pow(m.arrival.t - m.departure.t - T, 2);
    return std::sqrt(ss / static_cast<double>(fits.size()));
  };
  const double alone = rms_duration_error();
  std::vector<MoveFit*> moves;
  for (MoveFit& m : fits) moves.push_back(&m);
  const double shared = SharedAccelRefit(moves, 0.2, {});
  EXPECT_NEAR(shared, a, 0.3 * a);
  EXPECT_LT(rms_duration_error(), 0.8 * alone) << "alone " << alone;
}

}  // namespace
}  // namespace plantshadow
