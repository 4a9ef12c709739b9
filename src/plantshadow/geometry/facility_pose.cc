#include "plantshadow/geometry/facility_pose.h"

#include <cmath>

#include "plantshadow/core/error.h"
#include "plantshadow/core/units.h"

namespace plantshadow {
namespace {

void CheckFinite(const PlanarPose& p) {
  PS_CHECK(p.position.allFinite() && std::isfinite(p.yaw), "planar pose must be finite");
}

}  // namespace

PlanarPose FacilityPoseFromMarker(const PlanarPose& plant_from_marker, const PlanarPose& facility_from_marker) {
  CheckFinite(plant_from_marker);
  CheckFinite(facility_from_marker);
  return plant_from_marker * Inverse(facility_from_marker);
}

PlanarPose FacilityPoseFromMarkerEq22(const PlanarPose& plant_from_marker, const PlanarPose& facility_from_marker) {
  CheckFinite(plant_from_marker);
  CheckFinite(facility_from_marker);
  const double gamma_pf = WrapAngle(plant_from_marker.yaw - facility_from_marker.yaw);
  const double c = std::cos(gamma_pf);
  const double s = std::sin(gamma_pf);
  const Eigen::Vector3d& m = plant_from_marker.position;
  const Eigen::Vector3d& f = facility_from_marker.position;
  PlanarPose out;
  out.yaw = gamma_pf;
  out.position = {m.x() - (f.x() * c - f.y() * s), m.y() - (f.x() * s + f.y() * c), m.z() - f.z()};
  return out;
}

PlanarPose MarkerPoseFromFacility(const PlanarPose& plant_from_facility, const PlanarPose& facility_from_marker) {
  CheckFinite(plant_from_facility);
  CheckFinite(facility_from_marker);
  return plant_from_facility * facility_from_marker;
}

Rigid3d FacilityPoseFromMarker(const Rigid3d& plant_from_marker, const Rigid3d& facility_from_marker) {
  return plant_from_marker * Inverse(facility_from_marker);
}

Rigid3d MarkerPoseFromFacility(const Rigid3d& plant_from_facility, const Rigid3d& facility_from_marker) {
  return plant_from_facility * facility_from_marker;
}

PlanarPose PlanarFromRigid(const Rigid3d& pose) {
  PlanarPose out;
  out.position = pose.translation;
  out.yaw = WrapAngle(YawOf(pose.RotationMatrix()));
  return out;
}

}  // namespace plantshadow
