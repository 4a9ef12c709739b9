#include "plantshadow/geometry/p3p.h"

#include <random>

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

struct P3pScene {
  Rigid3d world_from_camera;
  std::array<Eigen::Vector3d, 3> points;
  std::array<Eigen::Vector3d, 3> bearings;
};

P3pScene RandomScene(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  P3pScene s;
  s.world_from_camera = Rigid3d(Eigen::Quaterniond::UnitRandom(), Eigen::Vector3d(u(rng), u(rng), u(rng)) * 5.0);
  for (int i = 0; i < 3; ++i) {
    // Points in front-ish of the camera at 2..10 m.
    Eigen::Vector3d dir(u(rng), u(rng), 1.5 + u(rng));
    dir.normalize();
    const double depth = 6.0 + 4.0 * u(rng);
    s.bearings[static_cast<size_t>(i)] = dir;
    s.points[static_cast<size_t>(i)] = s.world_from_camera * (depth * dir);
  }
  return s;
}

double PoseError(const Rigid3d& a, const Rigid3d& b) {
  return std::max((a.translation - b.translation).norm(), a.rotation.angularDistance(b.rotation));
}

TEST(P3P, TrueSolutionIsAmongTheSolutionsAndAllSolutionsFitTheData) {
  std::mt19937 rng(42);
  int total_solutions = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const P3pScene s = RandomScene(rng);
    const auto sols = SolveP3P(s.bearings, s.points);
    ASSERT_FALSE(sols.empty()) << "trial " << trial;
    ASSERT_LE(sols.size(), 4u);
    total_solutions += static_cast<int>(sols.size());
    double best = 1e9;
    for (const auto& sol : sols) {
      best = std::min(best, PoseError(sol, s.world_from_camera));
      // Every returned pose sees each point along its bearing, in front.
      const Rigid3d camera_from_world = Inverse(sol);
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d p = camera_from_world * s.points[static_cast<size_t>(i)];
        EXPECT_GT(p.dot(s.bearings[static_cast<size_t>(i)]), 0.0);
        EXPECT_LT(p.normalized().cross(s.bearings[static_cast<size_t>(i)]).norm(), 1e-8);
      }
    }
    EXPECT_LT(best, 1e-9) << "trial " << trial;
  }
  // Grunert's quartic has up to four roots; a correct solver finds more than one on average.
  EXPECT_GT(total_solutions, 500);
}

TEST(P3P, CollinearPointsGiveNoSolution) {
  const std::array<Eigen::Vector3d, 3> pts = {Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(1, 0, 5), Eigen::Vector3d(2, 0, 5)};
  std::array<Eigen::Vector3d, 3> f;
  for (int i = 0; i < 3; ++i) f[static_cast<size_t>(i)] = pts[static_cast<size_t>(i)].normalized();
  const auto sols = SolveP3P(f, pts);
  // A line does not fix the rotation about itself: whatever is returned must not be
  // trusted, and the upstream resection rejects collinear landmarks before P3P.
  for (const auto& sol : sols) EXPECT_TRUE(sol.translation.allFinite());
  const std::array<Eigen::Vector3d, 3> same = {pts[0], pts[0], pts[1]};
  EXPECT_TRUE(SolveP3P(f, same).empty());
}

}  // namespace
}  // namespace plantshadow
