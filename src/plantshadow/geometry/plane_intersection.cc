#include "plantshadow/geometry/plane_intersection.h"

#include <cmath>

#include <Eigen/Dense>

namespace plantshadow {
namespace {

Status CheckRay(const Sim3d& plant_from_camera, const Eigen::Vector3d& bearing, double height,
                const std::string& what) {
  if (!bearing.allFinite() || !(bearing.norm() > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, what + ": the bearing is not a finite non-zero vector");
  }
  if (!std::isfinite(height)) return MakeError(ErrorCode::kInvalidArgument, what + ": the mark height is not finite");
  if (!std::isfinite(plant_from_camera.scale) || !(plant_from_camera.scale > 0.0) ||
      !plant_from_camera.translation.allFinite() || !plant_from_camera.rotation.coeffs().allFinite()) {
    return MakeError(ErrorCode::kInvalidArgument, what + ": the camera pose is not finite (or its scale is not > 0)");
  }
  return Status::Ok();
}

}  // namespace

Status PlaneIntersectionOptions::Check() const {
  if (!(parallel_tolerance > 0.0 && parallel_tolerance < 1.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "plane intersection options: parallel_tolerance must be in (0, 1)");
  }
  return Status::Ok();
}

Result<BasePlane> BasePlaneFromLandmarks(const Sim3d& plant_from_camera,
                                         const std::vector<Eigen::Vector3d>& landmarks_in_plant) {
  if (landmarks_in_plant.size() < 3) {
    return MakeError(ErrorCode::kDegenerate, "base plane: needs at least 3 landmarks, got " +
                                                 std::to_string(landmarks_in_plant.size()));
  }
  const Sim3d camera_from_plant = Inverse(plant_from_camera);
  std::vector<Eigen::Vector3d> vl;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < landmarks_in_plant.size(); ++i) {
    if (!landmarks_in_plant[i].allFinite()) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "base plane: landmark " + std::to_string(i) + " (0-based) has a non-finite position");
    }
    vl.push_back(camera_from_plant * Eigen::Vector3d(landmarks_in_plant[i].x(), landmarks_in_plant[i].y(), 0.0));
    centroid += vl.back();
  }
  centroid /= static_cast<double>(vl.size());
  Eigen::MatrixXd centred(3, static_cast<Eigen::Index>(vl.size()));
  for (size_t i = 0; i < vl.size(); ++i) centred.col(static_cast<Eigen::Index>(i)) = vl[i] - centroid;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullU);
  const Eigen::VectorXd s = svd.singularValues();
  if (!(s(1) > 1e-9 * s(0))) {
    return MakeError(ErrorCode::kDegenerate, "base plane: the landmarks are collinear in x, y, so their floor points "
                                             "span no plane; expected at least 3 landmarks not on one line in plan");
  }
  BasePlane base;
  base.normal_in_camera = svd.matrixU().col(2).normalized();
  if (base.normal_in_camera.dot(centroid) < 0.0) base.normal_in_camera = -base.normal_in_camera;
  base.point_in_camera = centroid;
  return base;
}

Result<MarkPosition> IntersectPaper(const Sim3d& plant_from_camera, const BasePlane& base,
                                    const Eigen::Vector3d& bearing_in_camera, double mark_height,
                                    const std::string& what, const PlaneIntersectionOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  PS_RETURN_IF_ERROR(CheckRay(plant_from_camera, bearing_in_camera, mark_height, what));
  const Eigen::Vector3d a = bearing_in_camera.normalized();
  const Eigen::Vector3d& n = base.normal_in_camera;
  const Eigen::Vector3d r = base.point_in_camera - n * (mark_height / plant_from_camera.scale);  // Eq. 10
  const double na = n.dot(a);
  const double nr = n.dot(r);  // signed distance of the plane from the camera along n
  if (std::abs(na) < options.parallel_tolerance) {
    return MakeError(ErrorCode::kDegenerate, what + ": the ray is parallel to the plane at the mark's height");
  }
  const double s = nr / na;  // Eq. 11
  if (!(s > 0.0)) {
    return MakeError(ErrorCode::kDegenerate,
                     what + ": the ray points away from the plane at the mark's height (it would meet it behind "
                            "the camera)");
  }
  MarkPosition out;
  out.x_in_camera = s * a;
  out.ray_length = s;
  out.x_in_plant = plant_from_camera * out.x_in_camera;  // Eq. 12
  return out;
}

Result<MarkPosition> IntersectHorizontalPlane(const Sim3d& plant_from_camera, const Eigen::Vector3d& bearing_in_camera,
                                              double mark_height, const std::string& what,
                                              const PlaneIntersectionOptions& options) {
  PS_RETURN_IF_ERROR(options.Check());
  PS_RETURN_IF_ERROR(CheckRay(plant_from_camera, bearing_in_camera, mark_height, what));
  const Eigen::Vector3d a = bearing_in_camera.normalized();
  const Eigen::Vector3d d = plant_from_camera.rotation * a;
  const Eigen::Vector3d& c = plant_from_camera.translation;
  if (std::abs(d.z()) < options.parallel_tolerance) {
    return MakeError(ErrorCode::kDegenerate, what + ": the ray is horizontal, parallel to the plane z = " +
                                                 std::to_string(mark_height) + " m");
  }
  const double s = (mark_height - c.z()) / d.z();
  if (!(s > 0.0)) {
    return MakeError(ErrorCode::kDegenerate, what + ": the ray points away from the plane z = " +
                                                 std::to_string(mark_height) +
                                                 " m (it would meet it behind the camera)");
  }
  MarkPosition out;
  out.x_in_plant = c + s * d;
  out.ray_length = s / plant_from_camera.scale;
  out.x_in_camera = out.ray_length * a;
  return out;
}

}  // namespace plantshadow
