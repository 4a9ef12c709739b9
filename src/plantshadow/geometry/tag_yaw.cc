#include "plantshadow/geometry/tag_yaw.h"

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

// Hartley normalisation: centroid to the origin, mean distance sqrt(2).
Eigen::Matrix3d Normaliser(const std::vector<Eigen::Vector2d>& x) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : x) c += p;
  c /= static_cast<double>(x.size());
  double mean = 0.0;
  for (const auto& p : x) mean += (p - c).norm();
  mean /= static_cast<double>(x.size());
  const double s = std::sqrt(2.0) / mean;
  Eigen::Matrix3d t;
  t << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return t;
}

bool Collinear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a;
  const Eigen::Vector2d v = c - a;
  const double cross = u.x() * v.y() - u.y() * v.x();
  return std::abs(cross) <= 1e-9 * u.norm() * v.norm();
}

Status CheckPoints(const std::vector<Eigen::Vector2d>& x, const char* what) {
  const size_t n = x.size();
  for (size_t i = 0; i < n; ++i) {
    if (!x[i].allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument, std::string("homography: ") + what + " of corner " +
                                                        std::to_string(i) + " (0-based) is not finite");
    }
  }
  if (n == 4) {
    for (size_t i = 0; i < 4; ++i) {
      const size_t j = (i + 1) % 4;
      const size_t k = (i + 2) % 4;
      if (Collinear(x[i], x[j], x[k])) {
        return MakeError(ErrorCode::kDegenerate, std::string("homography: the ") + what + " of corners " +
                                                     std::to_string(i) + ", " + std::to_string(j) + ", " +
                                                     std::to_string(k) +
                                                     " (0-based) are collinear; expected a quadrilateral");
      }
    }
  }
  bool any_triangle = false;
  for (size_t k = 2; k < n && !any_triangle; ++k) any_triangle = !Collinear(x[0], x[1], x[k]);
  if (!any_triangle) {
    return MakeError(ErrorCode::kDegenerate, std::string("homography: all ") + what + " are collinear");
  }
  return Status::Ok();
}

}  // namespace

std::array<Eigen::Vector2d, 4> ApriltagCornersInTag(double quad_edge) {
  const double h = 0.5 * quad_edge;
  return {Eigen::Vector2d(-h, -h), Eigen::Vector2d(h, -h), Eigen::Vector2d(h, h), Eigen::Vector2d(-h, h)};
}

Eigen::Matrix3d TagHomographyFromApriltag(const Eigen::Matrix3d& apriltag_h, double quad_edge) {
  PS_CHECK(quad_edge > 0.0, "quad edge must be > 0");
  const double h = 0.5 * quad_edge;
  return apriltag_h * Eigen::Vector3d(1.0 / h, -1.0 / h, 1.0).asDiagonal();
}

Result<Eigen::Matrix3d> EstimateHomography(const std::vector<Eigen::Vector2d>& x_in_tag,
                                           const std::vector<Eigen::Vector2d>& pixels) {
  if (x_in_tag.size() != pixels.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "homography: " + std::to_string(x_in_tag.size()) +
                                                      " tag points but " + std::to_string(pixels.size()) + " pixels");
  }
  if (x_in_tag.size() < 4) {
    return MakeError(ErrorCode::kDegenerate, "homography: needs at least 4 corner correspondences, got " +
                                                 std::to_string(x_in_tag.size()));
  }
  PS_RETURN_IF_ERROR(CheckPoints(x_in_tag, "tag-frame positions"));
  PS_RETURN_IF_ERROR(CheckPoints(pixels, "pixels"));
  const Eigen::Matrix3d ts = Normaliser(x_in_tag);
  const Eigen::Matrix3d td = Normaliser(pixels);
  const auto n = static_cast<Eigen::Index>(x_in_tag.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 9);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d p = ts * x_in_tag[static_cast<size_t>(i)].homogeneous();
    const Eigen::Vector3d q = td * pixels[static_cast<size_t>(i)].homogeneous();
    // q x (H p) = 0: two independent rows per correspondence.
    a.block<1, 3>(2 * i, 3) = -q.z() * p.transpose();
    a.block<1, 3>(2 * i, 6) = q.y() * p.transpose();
    a.block<1, 3>(2 * i + 1, 0) = q.z() * p.transpose();
    a.block<1, 3>(2 * i + 1, 6) = -q.x() * p.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Eigen::Matrix3d hn;
  hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  Eigen::Matrix3d out = td.inverse() * hn * ts;
  if (std::abs(out(2, 2)) > 1e-12 * out.norm()) {
    out /= out(2, 2);
  } else {
    out /= out.norm();
  }
  return out;
}

Result<TagViewPose> DecomposeTagHomography(const Eigen::Matrix3d& h_tag, const Intrinsics& k) {
  if (!h_tag.allFinite()) return MakeError(ErrorCode::kInvalidArgument, "homography decomposition: H is not finite");
  if (!(k.fx > 0.0) || !(k.fy > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "homography decomposition: focal lengths must be > 0");
  }
  Eigen::Matrix3d k_inv;
  k_inv << 1.0 / k.fx, 0.0, -k.cx / k.fx, 0.0, 1.0 / k.fy, -k.cy / k.fy, 0.0, 0.0, 1.0;
  Eigen::Matrix3d m = k_inv * h_tag;
  const double n1 = m.col(0).norm();
  const double n2 = m.col(1).norm();
  if (!(n1 > 0.0) || !(n2 > 0.0) || !(std::min(n1, n2) > 1e-9 * std::max(n1, n2))) {
    return MakeError(ErrorCode::kDegenerate, "homography decomposition: H is singular (a column of K^-1 H vanishes)");
  }
  double s = 0.5 * (n1 + n2);  // Eq. 16: the mean of the two column norms
  if (m(2, 2) < 0.0) m = -m;   // the tag is in front of the camera: t_z > 0
  const Eigen::Vector3d r1 = m.col(0) / s;
  const Eigen::Vector3d r2 = m.col(1) / s;
  Eigen::Matrix3d r_approx;
  r_approx << r1, r2, r1.cross(r2);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r_approx, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  const Eigen::Matrix3d v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0.0) u.col(2) = -u.col(2);
  TagViewPose out;
  out.view_from_marker = Rigid3d(Eigen::Matrix3d(u * v.transpose()), Eigen::Vector3d(m.col(2) / s));
  out.scale = s;
  out.column_norm_ratio = n1 / n2;
  return out;
}

double PaperMarkerYawInPlant(const Eigen::Matrix3d& plant_from_camera_rotation, const PanTilt& pan_tilt,
                             const Eigen::Matrix3d& view_from_marker) {
  const double gamma_cm = pan_tilt.pan + 0.5 * kPi + std::atan2(view_from_marker(1, 0), view_from_marker(0, 0));
  const double gamma_pc = YawOf(plant_from_camera_rotation);
  const double sigma = plant_from_camera_rotation(2, 2) >= 0.0 ? 1.0 : -1.0;
  return WrapAngle(gamma_pc + sigma * gamma_cm);
}

double MarkerYawInPlant(const Eigen::Matrix3d& plant_from_camera_rotation, const PanTilt& pan_tilt,
                        const Eigen::Matrix3d& view_from_marker) {
  return WrapAngle(YawOf(plant_from_camera_rotation * CameraFromViewRotation(pan_tilt) * view_from_marker));
}

Result<MarkerYaw> MarkerYawFromCorners(const std::vector<Eigen::Vector2d>& x_in_tag,
                                       const std::vector<Eigen::Vector2d>& pixels, const Intrinsics& k,
                                       const PanTilt& pan_tilt, const Eigen::Matrix3d& plant_from_camera_rotation) {
  PS_RETURN_IF_ERROR(k.Check());
  std::vector<Eigen::Vector2d> ideal = pixels;
  if (k.k1 != 0.0 || k.k2 != 0.0) {
    for (auto& p : ideal) {
      if (!p.allFinite()) continue;  // EstimateHomography names it
      const Eigen::Vector3d ray = ViewRayFromPixel(k, p);
      p = Eigen::Vector2d(k.fx * ray.x() / ray.z() + k.cx, k.fy * ray.y() / ray.z() + k.cy);
    }
  }
  Result<Eigen::Matrix3d> h = EstimateHomography(x_in_tag, ideal);
  if (!h.ok()) return h.error();
  Result<TagViewPose> view = DecomposeTagHomography(*h, k);
  if (!view.ok()) return view.error();
  MarkerYaw out;
  out.homography = *h;
  out.view = *view;
  const Eigen::Matrix3d r_vm = view->view_from_marker.RotationMatrix();
  out.plant_from_marker_rotation = plant_from_camera_rotation * CameraFromViewRotation(pan_tilt) * r_vm;
  out.yaw = WrapAngle(YawOf(out.plant_from_marker_rotation));
  out.paper_yaw = PaperMarkerYawInPlant(plant_from_camera_rotation, pan_tilt, r_vm);
  const Eigen::Matrix3d& rpm = out.plant_from_marker_rotation;
  out.marker_tilt = std::atan2(std::hypot(rpm(0, 2), rpm(1, 2)), rpm(2, 2));
  return out;
}

}  // namespace plantshadow
