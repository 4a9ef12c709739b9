// Tests only (survey/): a plant built in code and its fine observations rendered
// by an ideal pinhole camera, with no noise, so that a solver must return the
// truth. The rendering is independent of the solvers: a point's pixel is its
// projection in the view that the camera's reading names.
//
// The camera hangs 6 m above (10, 7.5) looking down (C's +z down, plumb); five landmarks at wall and column height around it; three
// facilities, F1 with its mark straight below the camera (seen face-on, where
// the paper's Eq. 18 yaw is exact), F2 and F3 off to the sides.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "plantshadow/core/units.h"
#include "plantshadow/geometry/bearing.h"
#include "plantshadow/geometry/planar_pose.h"
#include "plantshadow/geometry/rigid3.h"
#include "plantshadow/geometry/tag_yaw.h"
#include "plantshadow/geometry/adjusted_resection.h"
#include "plantshadow/model/observations.h"
#include "plantshadow/model/view_geometry.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow::solve_test {

struct SolveScene {
  Plant plant;
  Rigid3d plant_from_camera;                      // truth
  std::vector<Eigen::Vector3d> landmark_truth;    // where the landmarks really are
  std::vector<PlanarPose> facility_truth;         // plant_from_facility
  Observations observations;                      // one fine sighting of every tag, noise-free
};

inline Intrinsics SceneIntrinsics() { return Intrinsics::CentredPinhole(8000.0); }

// The sighting of a tag whose centre is `centre` and whose corners (libapriltag
// order) are `corners`, all in the plant, from a view aimed at `aim` (a plant point)
// with intrinsics `k`.
inline TagObservation RenderTag(const Rigid3d& plant_from_camera, int tag_id, const Eigen::Vector3d& centre,
                                const std::array<Eigen::Vector3d, 4>& corners, const Eigen::Vector3d& aim,
                                const Intrinsics& k = SceneIntrinsics()) {
  const Rigid3d camera_from_plant = Inverse(plant_from_camera);
  TagObservation t;
  t.tag_id = tag_id;
  t.family = "tagStandard52h13";
  t.phase = ScanPhase::kFine;
  t.reported = PanTiltFromBearing(camera_from_plant * aim);
  t.intrinsics = k;
  const Rigid3d view_from_plant =
      Inverse(plant_from_camera * Rigid3d(CameraFromViewRotation(t.reported), Eigen::Vector3d::Zero()));
  ProjectToPixel(t.intrinsics, view_from_plant * centre, &t.centre);
  for (size_t c = 0; c < 4; ++c) ProjectToPixel(t.intrinsics, view_from_plant * corners[c], &t.corners[c]);
  t.decision_margin = 100.0;
  return t;
}

// The corners of a face-up tag (its +z along the plant's +z) at `centre` with `yaw`.
inline std::array<Eigen::Vector3d, 4> FaceUpCorners(const Eigen::Vector3d& centre, double yaw, double quad_edge) {
  std::array<Eigen::Vector3d, 4> out;
  const auto in_tag = ApriltagCornersInTag(quad_edge);
  for (size_t c = 0; c < 4; ++c) out[c] = centre + RotZ(yaw) * Eigen::Vector3d(in_tag[c].x(), in_tag[c].y(), 0.0);
  return out;
}

inline SolveScene MakeSolveScene() {
  SolveScene s;
  Plant& p = s.plant;
  p.name = "solve test plant";
  p.source_path = "test";
  p.hall.length = 20.0;
  p.hall.width = 15.0;
  p.hall.height = 8.0;
  p.markers.size = 0.1;
  // A plumb pan axis (the paper's Eq. 18 assumes one), turned 20 deg about it.
  s.plant_from_camera = Rigid3d(Eigen::Matrix3d(RotZ(DegToRad(20.0)) * RotX(kPi)), Eigen::Vector3d(10.0, 7.5, 6.0));
  const std::vector<Eigen::Vector3d> landmarks = {
      {0.2, 4.0, 3.0}, {19.8, 10.0, 3.1}, {7.0, 14.8, 2.9}, {14.0, 0.2, 3.0}, {12.5, 9.5, 2.5}};
  for (size_t i = 0; i < landmarks.size(); ++i) {
    Landmark l;
    l.id = "L" + std::to_string(i + 1);
    l.tag_id = 100 + static_cast<int>(i);
    l.position = landmarks[i];
    l.survey_sigma = 0.005;
    p.landmarks.push_back(l);
    s.landmark_truth.push_back(landmarks[i]);
  }
  struct Spec {
    const char* id;
    int tag;
    PlanarPose facility;
    PlanarPose mount;
  };
  // F1's mark lies straight below the camera centre (10, 7.5).
  const double c30 = std::cos(DegToRad(30.0)), s30 = std::sin(DegToRad(30.0));
  const Spec specs[] = {
      {"F1", 10, {{10.0 - (0.1 * c30 - 0.3 * s30), 7.5 - (0.1 * s30 + 0.3 * c30), 0.0}, DegToRad(30.0)},
       {{0.1, 0.3, 1.0}, DegToRad(-30.0)}},
      {"F2", 11, {{4.0, 5.0, 0.0}, DegToRad(120.0)}, {{0.3, -0.2, 0.9}, DegToRad(15.0)}},
      {"F3", 12, {{15.5, 11.0, 0.0}, DegToRad(-70.0)}, {{-0.2, 0.1, 1.2}, 0.0}},
  };
  for (const Spec& spec : specs) {
    Facility f;
    f.id = spec.id;
    f.name = std::string("facility ") + spec.id;
    f.kind = "machine";
    f.tag_id = spec.tag;
    f.shape.size = {1.0, 1.0, spec.mount.position.z()};
    f.facility_from_marker = spec.mount;
    p.facilities.push_back(f);
    s.facility_truth.push_back(spec.facility);
  }
  Observations& o = s.observations;
  o.plant_name = p.name;
  o.camera = "test camera";
  o.strategy = "fast";
  o.clock = "virtual";
  o.angular_sigma = DegToRad(0.005);
  o.pixel_sigma = 0.2;
  o.fine_scan_seconds = 10.0;
  const double quad = p.markers.QuadEdge();
  for (size_t i = 0; i < p.landmarks.size(); ++i) {
    const Eigen::Vector3d& x = s.landmark_truth[i];
    o.tags.push_back(RenderTag(s.plant_from_camera, p.landmarks[i].tag_id, x, FaceUpCorners(x, 0.0, quad), x));
  }
  for (size_t k = 0; k < p.facilities.size(); ++k) {
    const PlanarPose marker = s.facility_truth[k] * p.facilities[k].facility_from_marker;
    o.tags.push_back(RenderTag(s.plant_from_camera, p.facilities[k].tag_id, marker.position,
                               FaceUpCorners(marker.position, marker.yaw, quad), marker.position));
  }
  return s;
}

// The landmark sightings of `s` (the first plant.landmarks.size() tags) as the
// solvers take them: each landmark's surveyed position and true bearing.
inline std::vector<LandmarkObservation> SceneLandmarks(const SolveScene& s) {
  std::vector<LandmarkObservation> out;
  for (size_t i = 0; i < s.plant.landmarks.size(); ++i) {
    LandmarkObservation l;
    l.id = s.plant.landmarks[i].id;
    l.tag_id = s.plant.landmarks[i].tag_id;
    l.position_in_plant = s.plant.landmarks[i].position;
    const TagObservation& t = s.observations.tags[i];
    l.bearing_in_camera = TrueBearingOfPixel(s.observations.axis_correction, t.reported, t.intrinsics, t.centre);
    l.sigma_pan = l.sigma_tilt = s.observations.angular_sigma;
    out.push_back(l);
  }
  return out;
}

}  // namespace plantshadow::solve_test
