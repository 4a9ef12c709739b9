#include "plantshadow/geometry/umeyama.h"

#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace plantshadow {
namespace {

std::vector<Eigen::Vector3d> RandomPoints(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  return pts;
}

TEST(Umeyama, RecoversSimilarityExactlyFromMinimalAndOverdetermined) {
  std::mt19937 rng(7);
  for (int n : {3, 5, 50}) {
    for (int trial = 0; trial < 10; ++trial) {
      const auto src = RandomPoints(rng, n);
      const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * trial + 0.1, Eigen::Vector3d(1, 2, 3 - trial).normalized()));
      const Eigen::Vector3d t(1.0, -2.0, 0.5 * trial);
      const double s = 0.5 + 0.2 * trial;
      std::vector<Eigen::Vector3d> dst;
      for (const auto& p : src) dst.push_back(s * (q * p) + t);
      const auto est = AlignUmeyama(src, dst, UmeyamaScale::kEstimate);
      ASSERT_TRUE(est.ok()) << est.error().ToString();
      EXPECT_NEAR(est->scale, s, 1e-12);
      EXPECT_LT(est->dst_from_src.rotation.angularDistance(q), 1e-12);
      EXPECT_LT((est->dst_from_src.translation - t).norm(), 1e-11);
      EXPECT_LT(est->rms_residual, 1e-11);
      // Without scale on rigid data: the same rotation, scale exactly one.
      std::vector<Eigen::Vector3d> rigid_dst;
      for (const auto& p : src) rigid_dst.push_back(q * p + t);
      const auto rig = AlignUmeyama(src, rigid_dst, UmeyamaScale::kFixedToOne);
      ASSERT_TRUE(rig.ok());
      EXPECT_EQ(rig->scale, 1.0);
      EXPECT_LT(rig->dst_from_src.rotation.angularDistance(q), 1e-12);
      EXPECT_LT((rig->dst_from_src.translation - t).norm(), 1e-11);
    }
  }
}

TEST(Umeyama, AgreesWithEigenUmeyamaOnNoisyData) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  const auto src = RandomPoints(rng, 20);
  std::vector<Eigen::Vector3d> dst;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(2.0, Eigen::Vector3d(0.2, -1, 0.4).normalized()));
  for (const auto& p : src) dst.push_back(1.3 * (q * p) + Eigen::Vector3d(3, 2, 1) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  Eigen::Matrix3Xd a(3, 20), b(3, 20);
  for (int i = 0; i < 20; ++i) {
    a.col(i) = src[static_cast<size_t>(i)];
    b.col(i) = dst[static_cast<size_t>(i)];
  }
  for (bool with_scale : {true, false}) {
    const Eigen::Matrix4d ref = Eigen::umeyama(a, b, with_scale);
    const auto est = AlignUmeyama(src, dst, with_scale ? UmeyamaScale::kEstimate : UmeyamaScale::kFixedToOne);
    ASSERT_TRUE(est.ok());
    const Eigen::Matrix3d sr = est->scale * est->dst_from_src.RotationMatrix();
    EXPECT_LT((sr - ref.topLeftCorner<3, 3>()).norm(), 1e-10);
    EXPECT_LT((est->dst_from_src.translation - ref.topRightCorner<3, 1>()).norm(), 1e-10);
    EXPECT_GT(est->rms_residual, 0.03);  // noise of 0.05 per axis leaves a residual
  }
}

TEST(Umeyama, ReflectionIsNeverReturned) {
  // Mirror-image data: the best proper rotation must still have det = +1.
  std::mt19937 rng(3);
  const auto src = RandomPoints(rng, 8);
  std::vector<Eigen::Vector3d> dst;
  for (const auto& p : src) dst.emplace_back(p.x(), p.y(), -p.z());
  const auto est = AlignUmeyama(src, dst, UmeyamaScale::kFixedToOne);
  ASSERT_TRUE(est.ok());
  EXPECT_NEAR(est->dst_from_src.RotationMatrix().determinant(), 1.0, 1e-12);
  EXPECT_GT(est->rms_residual, 0.1);
}

TEST(Umeyama, DegenerateInputFailsWithTypedError) {
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  const auto collinear = AlignUmeyama(line, line, UmeyamaScale::kEstimate);
  ASSERT_FALSE(collinear.ok());
  EXPECT_EQ(collinear.error().code, ErrorCode::kDegenerate);
  const auto too_few = AlignUmeyama({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}, UmeyamaScale::kEstimate);
  ASSERT_FALSE(too_few.ok());
  EXPECT_NE(too_few.error().message.find("at least 3"), std::string::npos);
  const auto mismatch = AlignUmeyama(line, {{0, 0, 0}}, UmeyamaScale::kEstimate);
  EXPECT_FALSE(mismatch.ok());
  std::vector<Eigen::Vector3d> nan_pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  nan_pts[1].x() = std::nan("");
  const auto nan = AlignUmeyama(nan_pts, nan_pts, UmeyamaScale::kEstimate);
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().message.find("pair 1"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow
