#include "plantshadow/geometry/helmert.h"

#include <random>

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {
namespace {

Sim3d RandomSim3(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector4d q(u(rng), u(rng), u(rng), u(rng));
  return Sim3d(1.0 + 0.3 * u(rng), Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized(),
               Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10.0);
}

std::vector<HelmertPointPair> PairsFor(const Sim3d& target_from_source, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  std::vector<HelmertPointPair> pairs;
  for (int i = 0; i < n; ++i) {
    HelmertPointPair p;
    p.id = "P" + std::to_string(i);
    p.x_in_source = Eigen::Vector3d(u(rng), u(rng), u(rng));
    p.x_in_target = target_from_source * p.x_in_source;
    pairs.push_back(p);
  }
  return pairs;
}

TEST(Sim3d, InverseAndCompositionAreConsistent) {
  std::mt19937 rng(1);
  for (int k = 0; k < 20; ++k) {
    const Sim3d a_from_b = RandomSim3(rng);
    const Sim3d b_from_c = RandomSim3(rng);
    const Eigen::Vector3d x(0.3, -1.2, 2.5);
    EXPECT_LT(((a_from_b * b_from_c) * x - a_from_b * (b_from_c * x)).norm(), 1e-12);
    EXPECT_LT((Inverse(a_from_b) * (a_from_b * x) - x).norm(), 1e-12);
    EXPECT_NEAR((a_from_b * Inverse(a_from_b)).scale, 1.0, 1e-14);
  }
}

TEST(HelmertAngles, Eq6RotationRoundTrip) {
  for (double a : {-3.0, -1.0, 0.2, 3.1}) {
    for (double b : {-1.5, -0.4, 0.0, 1.2}) {
      for (double g : {-2.9, 0.0, 1.7}) {
        const Eigen::Vector3d abg(a, b, g);
        const Eigen::Matrix3d r = RotationFromHelmertAngles(abg);
        EXPECT_LT((RotationFromHelmertAngles(HelmertAnglesFromRotation(r)) - r).norm(), 1e-12);
        EXPECT_LT((HelmertAnglesFromRotation(r) - abg).norm(), 1e-9);
      }
    }
  }
  // Eq. 6 as written: Rz(g) Ry(b) Rx(a) applied to a camera frame.
  const Eigen::Matrix3d r = RotationFromHelmertAngles({kPi, 0.0, 0.5});
  EXPECT_LT((r * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  EXPECT_LT((r * Eigen::Vector3d::UnitX() - Eigen::Vector3d(std::cos(0.5), std::sin(0.5), 0)).norm(), 1e-15);
}

TEST(EstimateHelmert, ExactRecoveryMinimalAndOverdetermined) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const Sim3d truth = RandomSim3(rng);
    for (int n : {3, 4, 12}) {
      const auto pairs = PairsFor(truth, n, rng);
      const Result<HelmertFit> fit = EstimateHelmert(pairs);
      ASSERT_TRUE(fit.ok()) << fit.error().ToString();
      EXPECT_NEAR(fit->target_from_source.scale, truth.scale, 1e-12);
      EXPECT_LT(RotationAngleBetween(fit->target_from_source.RotationMatrix(), truth.RotationMatrix()), 1e-9);
      EXPECT_LT((fit->target_from_source.translation - truth.translation).norm(), 1e-9);
      EXPECT_LT(fit->rms, 1e-9);
    }
  }
}

TEST(EstimateHelmert, CeilingCameraAtGimbalLockOfEulerAngles) {
  // beta = 90 deg: the Euler parametrisation is singular, the increment is not.
  const Sim3d truth(1.0, RotationFromHelmertAngles({0.3, kPi / 2, -0.8}), Eigen::Vector3d(4, 5, 7));
  std::mt19937 rng(5);
  const Result<HelmertFit> fit = EstimateHelmert(PairsFor(truth, 5, rng));
  ASSERT_TRUE(fit.ok());
  EXPECT_LT(RotationAngleBetween(fit->target_from_source.RotationMatrix(), truth.RotationMatrix()), 1e-9);
  EXPECT_LT((RotationFromHelmertAngles(fit->alpha_beta_gamma) - truth.RotationMatrix()).norm(), 1e-9);
}

TEST(EstimateHelmert, NoisyFitIsTheLeastSquaresOptimum) {
  // First-order conditions of min sum |y_i - (t + m R x_i)|^2 at the solution:
  //   sum r_i = 0 (t), sum r_i . R x_i = 0 (m), sum (R x_i) x r_i = 0 (R).
  // A fit that stopped early or parametrised wrongly fails these.
  std::mt19937 rng(21);
  std::normal_distribution<double> noise(0.0, 0.01);
  const Sim3d truth = RandomSim3(rng);
  auto pairs = PairsFor(truth, 10, rng);
  for (auto& p : pairs) p.x_in_target += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const Result<HelmertFit> fit = EstimateHelmert(pairs);
  ASSERT_TRUE(fit.ok());
  EXPECT_TRUE(fit->converged);
  const Eigen::Matrix3d r = fit->target_from_source.RotationMatrix();
  Eigen::Vector3d sum_r = Eigen::Vector3d::Zero();
  double sum_m = 0.0;
  Eigen::Vector3d sum_w = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::Vector3d& ri = fit->residuals[i];
    const Eigen::Vector3d rx = r * pairs[i].x_in_source;
    sum_r += ri;
    sum_m += ri.dot(rx);
    sum_w += rx.cross(ri);
  }
  EXPECT_LT(sum_r.norm(), 1e-10);
  EXPECT_LT(std::abs(sum_m), 1e-9);
  EXPECT_LT(sum_w.norm(), 1e-9);
  // And close to the truth: 10 points over +-8 m with 1 cm noise.
  EXPECT_NEAR(fit->target_from_source.scale, truth.scale, 3e-3);
  EXPECT_LT(RotationAngleBetween(r, truth.RotationMatrix()), 3e-3);
  EXPECT_NEAR(fit->rms, 0.01 * std::sqrt(3.0 * (10 - 7) / 10.0), 0.01);
}

TEST(EstimateHelmert, DegenerateInputNamesThePoint) {
  std::mt19937 rng(2);
  const Sim3d truth = RandomSim3(rng);
  auto pairs = PairsFor(truth, 2, rng);
  EXPECT_EQ(EstimateHelmert(pairs).error().code, ErrorCode::kDegenerate);

  pairs = PairsFor(truth, 4, rng);
  pairs[2].x_in_target.y() = std::nan("");
  const auto nan = EstimateHelmert(pairs);
  ASSERT_FALSE(nan.ok());
  EXPECT_EQ(nan.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(nan.error().message.find("'P2'"), std::string::npos) << nan.error().message;

  std::vector<HelmertPointPair> line;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d x = Eigen::Vector3d(1, 2, 3) + i * Eigen::Vector3d(0.5, -0.2, 0.1);
    line.push_back({"L" + std::to_string(i), x, truth * x});
  }
  const auto collinear = EstimateHelmert(line);
  ASSERT_FALSE(collinear.ok());
  EXPECT_EQ(collinear.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(collinear.error().message.find("collinear"), std::string::npos);
  EXPECT_NE(collinear.error().message.find("'L4'"), std::string::npos);

  std::vector<HelmertPointPair> same(3, HelmertPointPair{"X", {1, 1, 1}, {2, 2, 2}});
  EXPECT_EQ(EstimateHelmert(same).error().code, ErrorCode::kDegenerate);
}

TEST(PositionVectorTransform, EpsgGuidanceNote7_2Example) {
  // IOGP Guidance Note 7-2, EPSG method 1033 (position vector), WGS 72 -> WGS 84:
  // tX = tY = 0, tZ = +4.5 m, rX = rY = 0, rZ = +0.554", dS = +0.219 ppm.
  PositionVectorTransform t;
  t.translation = {0.0, 0.0, 4.5};
  t.rotation = {0.0, 0.0, ArcsecToRad(0.554)};
  t.scale_ppm = 0.219;
  const Eigen::Vector3d out = t * Eigen::Vector3d(3657660.66, 255768.55, 5201382.11);
  // The formula gives X = 3657660.774; the note prints 3657660.78 (its own rounding).
  EXPECT_NEAR(out.x(), 3657660.78, 0.01);
  EXPECT_NEAR(out.y(), 255778.43, 0.005);
  EXPECT_NEAR(out.z(), 5201387.75, 0.005);
  // The exact similarity agrees to O(r^2 |X|) = 5e-5 m here.
  EXPECT_LT((t.ToSim3() * Eigen::Vector3d(3657660.66, 255768.55, 5201382.11) - out).norm(), 1e-4);
}

}  // namespace
}  // namespace plantshadow
