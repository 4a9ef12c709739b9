#include "plantshadow/geometry/tag_yaw.h"

#include <gtest/gtest.h>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {
namespace {

constexpr double kQuadEdge = 0.06;  // tagStandard52h13 at 100 mm: the 6-cell quad

Intrinsics Hd(double f) { return Intrinsics::CentredPinhole(f); }

struct TagScene {
  Rigid3d plant_from_camera;
  Rigid3d plant_from_marker;
  PanTilt pan_tilt;
  Intrinsics k = Hd(2200.0);

  Rigid3d ViewFromMarker() const {
    const Rigid3d plant_from_view = plant_from_camera * Rigid3d(CameraFromViewRotation(pan_tilt), Eigen::Vector3d::Zero());
    return Inverse(plant_from_view) * plant_from_marker;
  }
  // Project the tag's corners (and any tag-frame point) through our conventions.
  Eigen::Vector2d Pixel(const Eigen::Vector2d& x_in_tag) const {
    Eigen::Vector2d px;
    const bool ok = ProjectToPixel(k, ViewFromMarker() * Eigen::Vector3d(x_in_tag.x(), x_in_tag.y(), 0.0), &px);
    PS_CHECK(ok, "tag behind the camera");
    return px;
  }
  std::vector<Eigen::Vector2d> Corners() const {
    const auto c = ApriltagCornersInTag(kQuadEdge);
    return {c.begin(), c.end()};
  }
  std::vector<Eigen::Vector2d> Pixels() const {
    std::vector<Eigen::Vector2d> out;
    for (const auto& c : Corners()) out.push_back(Pixel(c));
    return out;
  }
};

// A ceiling camera 7 m up, z down, looking at a face-up tag on a facility top.
TagScene CeilingScene(double marker_yaw, const Eigen::Vector3d& marker_position, double pan_off_deg = 0.0,
                   double tilt_off_deg = 0.0) {
  TagScene s;
  s.plant_from_camera = Rigid3d(Eigen::Matrix3d(RotZ(0.4) * RotX(kPi)), Eigen::Vector3d(9.5, 7.2, 7.0));
  s.plant_from_marker = Rigid3d(RotZ(marker_yaw), marker_position);
  s.pan_tilt = PanTiltFromBearing(Inverse(s.plant_from_camera) * marker_position);
  s.pan_tilt.pan += DegToRad(pan_off_deg);
  s.pan_tilt.tilt += DegToRad(tilt_off_deg);
  return s;
}

TEST(TagYaw, GeneralFormExactAnywhereInTheImage) {
  const std::vector<Eigen::Vector3d> positions = {
      {9.6, 7.1, 0.9}, {12.0, 9.0, 0.8}, {3.0, 2.0, 1.1}, {18.0, 13.0, 0.75}, {1.0, 14.0, 0.9}};
  double max_paper_error_off_centre = 0.0;
  for (const auto& p : positions) {
    for (double yaw_deg = -175; yaw_deg <= 180; yaw_deg += 35) {
      for (const auto& [dp, dt] : std::vector<std::pair<double, double>>{{0, 0}, {8, 5}, {-10, -4}}) {
        const TagScene s = CeilingScene(DegToRad(yaw_deg), p, dp, dt);
        const Result<MarkerYaw> r =
            MarkerYawFromCorners(s.Corners(), s.Pixels(), s.k, s.pan_tilt, s.plant_from_camera.RotationMatrix());
        ASSERT_TRUE(r.ok()) << r.error().ToString();
        EXPECT_NEAR(WrapAngle(r->yaw - DegToRad(yaw_deg)), 0.0, 1e-9) << p.transpose() << " " << yaw_deg;
        EXPECT_NEAR(r->marker_tilt, 0.0, 1e-9);
        const Rigid3d truth = s.ViewFromMarker();
        EXPECT_LT((r->view.view_from_marker.translation - truth.translation).norm(), 1e-9);
        EXPECT_LT(RotationAngleBetween(r->view.view_from_marker.RotationMatrix(), truth.RotationMatrix()), 1e-9);
        EXPECT_NEAR(r->view.column_norm_ratio, 1.0, 1e-9);
        if (dp != 0.0) {
          max_paper_error_off_centre =
              std::max(max_paper_error_off_centre, std::abs(WrapAngle(r->paper_yaw - DegToRad(yaw_deg))));
        }
      }
    }
  }
  // The paper's Eq. 18-19 is not exact for these off-centre, off-nadir views.
  EXPECT_GT(RadToDeg(max_paper_error_off_centre), 1.0);
}

TEST(TagYaw, PaperFormExactStraightDownEvenOffCentre) {
  for (double yaw_deg = -170; yaw_deg <= 180; yaw_deg += 20) {
    // Tag below the camera at tilt -90 deg; once centred, once 250 px off centre.
    TagScene s = CeilingScene(DegToRad(yaw_deg), {9.5, 7.2, 0.9});
    s.pan_tilt = {0.7, -kPi / 2};
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(9.5, 7.2, 0.9), Eigen::Vector3d(10.2, 6.8, 0.9)}) {
      s.plant_from_marker.translation = p;
      const auto r = MarkerYawFromCorners(s.Corners(), s.Pixels(), s.k, s.pan_tilt, s.plant_from_camera.RotationMatrix());
      ASSERT_TRUE(r.ok());
      EXPECT_NEAR(WrapAngle(r->paper_yaw - DegToRad(yaw_deg)), 0.0, 1e-9) << yaw_deg;
      EXPECT_NEAR(WrapAngle(r->yaw - DegToRad(yaw_deg)), 0.0, 1e-9) << yaw_deg;
    }
  }
}

TEST(TagYaw, PaperFormDriftsAwayFromTheNadir) {
  // Centred tag seen at polar angle theta = 30 deg (tilt -60 deg): the paper's
  // form peaks at asin(tan^2(15 deg)) = 4.12 deg; the general form stays exact.
  const Rigid3d plant_from_camera(Eigen::Matrix3d(RotZ(0.4) * RotX(kPi)), Eigen::Vector3d(9.5, 7.2, 7.0));
  const double theta = DegToRad(30.0);
  const double pan = DegToRad(25.0);
  const Eigen::Vector3d dir = plant_from_camera.rotation * BearingFromPanTilt({pan, theta - kPi / 2});
  const Eigen::Vector3d p = plant_from_camera.translation + dir * ((0.9 - 7.0) / dir.z());
  double max_paper_error = 0.0;
  for (double yaw_deg = -180; yaw_deg < 180; yaw_deg += 1.0) {
    TagScene s = CeilingScene(DegToRad(yaw_deg), p);
    s.pan_tilt = {pan, theta - kPi / 2};
    const auto r = MarkerYawFromCorners(s.Corners(), s.Pixels(), s.k, s.pan_tilt, plant_from_camera.RotationMatrix());
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(WrapAngle(r->yaw - DegToRad(yaw_deg)), 0.0, 1e-9);
    max_paper_error = std::max(max_paper_error, std::abs(WrapAngle(r->paper_yaw - DegToRad(yaw_deg))));
  }
  const double t2 = std::tan(theta / 2);
  EXPECT_NEAR(RadToDeg(max_paper_error), RadToDeg(std::asin(t2 * t2)), 0.02);
}

TEST(TagYaw, SignsForACameraLookingDown) {
  // Camera z down, no yaw: C x = plant x, C y = plant -y. At pan 0, tilt -90 the
  // view is Rz(pi/2): image right = C y = plant -y, image down = C -x = plant -x.
  TagScene s;
  s.plant_from_camera = Rigid3d(Eigen::Matrix3d(RotX(kPi)), Eigen::Vector3d(5, 5, 7));
  s.plant_from_marker = Rigid3d(RotZ(DegToRad(30.0)), Eigen::Vector3d(5, 5, 0));
  s.pan_tilt = {0.0, -kPi / 2};
  const Eigen::Vector2d centre = s.Pixel({0.0, 0.0});
  EXPECT_NEAR(centre.x(), s.k.cx, 1e-9);
  EXPECT_NEAR(centre.y(), s.k.cy, 1e-9);
  // Plant +x is image up; plant +y is image left.
  const Eigen::Vector3d along_plant_x = s.plant_from_marker.rotation.conjugate() * Eigen::Vector3d(0.03, 0, 0);
  const Eigen::Vector2d up = s.Pixel(along_plant_x.head<2>()) - centre;
  EXPECT_NEAR(up.x(), 0.0, 1e-9);
  EXPECT_LT(up.y(), -5.0);
  // The tag's +x (yaw +30 deg, toward plant +y) points image up and left.
  const Eigen::Vector2d tag_x = s.Pixel({0.03, 0.0}) - centre;
  EXPECT_LT(tag_x.y(), 0.0);
  EXPECT_LT(tag_x.x(), 0.0);
  EXPECT_NEAR(std::atan2(-tag_x.x(), -tag_x.y()), DegToRad(30.0), 1e-9);
  // libapriltag's p[0] is the printed bottom-left corner: below-left of centre
  // along the tag's own axes, in T (-h, -h).
  const auto r = MarkerYawFromCorners(s.Corners(), s.Pixels(), s.k, s.pan_tilt, s.plant_from_camera.RotationMatrix());
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->yaw, DegToRad(30.0), 1e-12);
  EXPECT_NEAR(r->paper_yaw, DegToRad(30.0), 1e-12);
  // The marker faces the camera: its +z is -z of V.
  EXPECT_NEAR(r->view.view_from_marker.RotationMatrix()(2, 2), -1.0, 1e-12);
  EXPECT_NEAR(r->view.view_from_marker.translation.z(), 7.0, 1e-9);
}

TEST(TagYaw, ApriltagHomographyConvention) {
  const TagScene s = CeilingScene(DegToRad(40.0), {11.0, 8.0, 0.9});
  const Result<Eigen::Matrix3d> h_tag = EstimateHomography(s.Corners(), s.Pixels());
  ASSERT_TRUE(h_tag.ok());
  // What libapriltag would report: ideal (x, y) with y down the printed tag.
  const double h = kQuadEdge / 2;
  const Eigen::Matrix3d apriltag_h = *h_tag * Eigen::Vector3d(h, -h, 1.0).asDiagonal();
  EXPECT_LT((TagHomographyFromApriltag(apriltag_h, kQuadEdge) - *h_tag).norm(), 1e-12 * h_tag->norm());
  // det->p[0..3] = H(-1,+1), H(+1,+1), H(+1,-1), H(-1,-1) = our corners 0..3.
  const Eigen::Vector2d ideal[4] = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}};
  const auto pixels = s.Pixels();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d q = apriltag_h * ideal[i].homogeneous();
    EXPECT_LT((q.hnormalized() - pixels[i]).norm(), 1e-9) << i;
  }
}

TEST(TagYaw, DistortedPixelsAreUndistortedFirst) {
  TagScene s = CeilingScene(DegToRad(-65.0), {14.0, 3.0, 0.9}, 6.0, -3.0);
  s.k.k1 = -0.05;
  s.k.k2 = 0.01;
  const auto r = MarkerYawFromCorners(s.Corners(), s.Pixels(), s.k, s.pan_tilt, s.plant_from_camera.RotationMatrix());
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->yaw, DegToRad(-65.0), 1e-9);
}

TEST(TagYaw, DegenerateCornersAreErrors) {
  const TagScene s = CeilingScene(0.3, {11.0, 8.0, 0.9});
  auto pixels = s.Pixels();
  pixels[2] = 0.5 * (pixels[1] + pixels[3]);  // corner 2 on the diagonal 1-3... collinear with 1 and 3
  auto r = EstimateHomography(s.Corners(), pixels);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(r.error().message.find("collinear"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("corners 1, 2, 3"), std::string::npos) << r.error().message;

  std::vector<Eigen::Vector2d> three = {s.Corners()[0], s.Corners()[1], s.Corners()[2]};
  EXPECT_EQ(EstimateHomography(three, {pixels[0], pixels[1], pixels[3]}).error().code, ErrorCode::kDegenerate);
  pixels = s.Pixels();
  pixels[0].x() = std::nan("");
  EXPECT_EQ(EstimateHomography(s.Corners(), pixels).error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(DecomposeTagHomography(Eigen::Matrix3d::Zero(), s.k).ok());
}

}  // namespace
}  // namespace plantshadow
