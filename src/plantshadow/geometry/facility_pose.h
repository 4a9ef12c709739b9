// Facility pose from its measure mark (paper section 3.7, Eq. 20-22):
//   plant_from_facility = plant_from_marker * Inverse(facility_from_marker)        (Eq. 21)
// and, written out for planar poses xi = (x, y, z, gamma) (Eq. 22):
//   gamma_pf = gamma_pm - gamma_fm
//   x_pf = x_pm - (x_fm cos gamma_pf - y_fm sin gamma_pf)
//   y_pf = y_pm - (x_fm sin gamma_pf + y_fm cos gamma_pf)
//   z_pf = z_pm - z_fm
// (the paper's printed Eq. 22 lost its minus signs in extraction; these are the
// ones Eq. 21 gives). The inverse, for the simulator:
//   plant_from_marker = plant_from_facility * facility_from_marker.
// Preconditions (PS_CHECK): finite inputs. Angles in radians, wrapped to (-pi, pi].
#pragma once

#include "plantshadow/geometry/planar_pose.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

// Eq. 21 with PlanarPose algebra.
PlanarPose FacilityPoseFromMarker(const PlanarPose& plant_from_marker, const PlanarPose& facility_from_marker);
// Eq. 22, the paper's explicit form (same result).
PlanarPose FacilityPoseFromMarkerEq22(const PlanarPose& plant_from_marker, const PlanarPose& facility_from_marker);
// The inverse: where the mark is when the facility stands at plant_from_facility.
PlanarPose MarkerPoseFromFacility(const PlanarPose& plant_from_facility, const PlanarPose& facility_from_marker);
// Full 3D versions (a mark not lying flat): the same chain with Rigid3d.
Rigid3d FacilityPoseFromMarker(const Rigid3d& plant_from_marker, const Rigid3d& facility_from_marker);
Rigid3d MarkerPoseFromFacility(const Rigid3d& plant_from_facility, const Rigid3d& facility_from_marker);

// The planar pose (position, yaw of the x axis) of a 3D pose.
PlanarPose PlanarFromRigid(const Rigid3d& pose);

}  // namespace plantshadow
