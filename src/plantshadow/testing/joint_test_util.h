// Tests and benchmarks only (survey/): a plant with several cameras built in
// code, and each camera's fine observations rendered by an ideal pinhole camera
// (solve_test_util.h's RenderTag) with Gaussian noise of a stated σ on the
// reported pan and tilt and on the pixels, so that a joint solve can be checked
// against the truth it never sees. Which camera sees which tag is stated, not
// rendered: a landmark by the list given per camera, a mark when its horizontal
// distance to the camera is below `reach`.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "plantshadow/core/units.h"
#include "plantshadow/model/observations.h"
#include "plantshadow/plant/plant.h"
#include "plantshadow/testing/solve_test_util.h"

namespace plantshadow::joint_test {

struct JointScene {
  Plant plant;  // with a cameras: list; no simulation section
  std::vector<Rigid3d> camera_truth;          // per plant.cameras entry
  std::vector<Eigen::Vector3d> landmark_truth;  // where they really are (survey = truth + noise)
  std::vector<PlanarPose> facility_truth;
  std::vector<Observations> units;            // one per camera
};

struct JointSceneOptions {
  unsigned seed = 1;
  double angular_sigma = DegToRad(0.005);  // radians, on the reported pan and tilt
  double pixel_sigma = 0.2;                // pixels, on centres and corners
  double survey_sigma = 0.003;             // metres: stated and drawn
  double reach = 16.0;                     // metres, horizontal: marks a camera sees
  double bump = 0.0;                       // metres along +y, landmark `bumped` (true position)
  int bumped = -1;
  bool noise = true;
};

// 60 x 30 m, three cameras at 9 m on the hall's long axis (x = 12, 30, 48).
// Landmarks (z about 3 m): L1-L4 seen by CAM1, L3-L6 by CAM2 (L3, L4 by both),
// L6-L7 by CAM3 alone (CAM3 sees 2 landmarks: solved through tie marks).
// Facilities every 3 m in x (x = 1.5 .. 58.5) on 4 rows (y = 6, 12, 18, 24),
// marks at 0.8-1.2 m, seen by every camera within `reach`.
inline JointScene MakeJointScene(const JointSceneOptions& o = {}) {
  JointScene s;
  Plant& p = s.plant;
  p.name = "joint test plant";
  p.source_path = "joint-test";
  p.hall.length = 60.0;
  p.hall.width = 30.0;
  p.hall.height = 10.0;
  p.markers.size = 0.15;
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double xs[] = {12.0, 30.0, 48.0};
  const double yaws[] = {10.0, -35.0, 80.0};
  for (int k = 0; k < 3; ++k) {
    CameraSpec c;
    c.id = "CAM" + std::to_string(k + 1);
    c.approximate_position = Eigen::Vector3d(xs[k], 15.0, 9.0);
    p.cameras.push_back(c);
    const Eigen::Matrix3d r = RotZ(DegToRad(yaws[k])) * RotY(DegToRad(0.3 * (k - 1))) * RotX(kPi + DegToRad(0.4));
    s.camera_truth.emplace_back(r, Eigen::Vector3d(xs[k] + 0.02 * k, 15.0 - 0.03 * k, 9.0 + 0.01 * k));
  }
  p.camera = p.cameras.front();
  const std::vector<Eigen::Vector3d> landmarks = {{0.2, 8.0, 3.0},   {6.0, 29.8, 3.2}, {20.0, 0.2, 2.9},
                                                  {22.0, 29.8, 3.1}, {38.0, 0.2, 3.0}, {42.0, 29.8, 2.8},
                                                  {59.8, 20.0, 3.0}};
  const std::vector<std::vector<int>> sees = {{0, 1, 2, 3}, {2, 3, 4, 5}, {5, 6}};
  for (size_t i = 0; i < landmarks.size(); ++i) {
    Landmark l;
    l.id = "L" + std::to_string(i + 1);
    l.tag_id = 500 + static_cast<int>(i);
    Eigen::Vector3d truth = landmarks[i];
    if (static_cast<int>(i) == o.bumped) truth.y() += o.bump;
    s.landmark_truth.push_back(truth);
    l.position = landmarks[i] + (o.noise ? o.survey_sigma : 0.0) * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    l.survey_sigma = o.survey_sigma;
    p.landmarks.push_back(l);
  }
  int tag = 0;
  for (double y : {6.0, 12.0, 18.0, 24.0}) {
    for (double x = 1.5; x < 60.0; x += 3.0) {
      Facility f;
      f.id = "F" + std::to_string(tag);
      f.name = f.id;
      f.kind = "machine";
      f.tag_id = tag;
      const double h = 0.8 + 0.1 * (tag % 5);
      f.shape.size = {1.0, 1.0, h};
      f.facility_from_marker = {{0.2, -0.1, h}, DegToRad(15.0 * (tag % 4))};
      p.facilities.push_back(f);
      s.facility_truth.push_back({{x + 0.01 * (tag % 3), y - 0.02 * (tag % 2), 0.0}, DegToRad(7.0 * (tag % 9) - 20.0)});
      ++tag;
    }
  }
  const double quad = p.markers.QuadEdge();
  auto noisy = [&](TagObservation t) {
    if (!o.noise) return t;
    t.reported.pan += o.angular_sigma * n01(rng);
    t.reported.tilt += o.angular_sigma * n01(rng);
    t.centre += o.pixel_sigma * Eigen::Vector2d(n01(rng), n01(rng));
    for (auto& c : t.corners) c += o.pixel_sigma * Eigen::Vector2d(n01(rng), n01(rng));
    return t;
  };
  for (size_t k = 0; k < 3; ++k) {
    Observations u;
    u.plant_name = p.name;
    u.camera_id = p.cameras[k].id;
    u.camera = "test camera " + u.camera_id;
    u.strategy = "fast";
    u.clock = "virtual";
    u.angular_sigma = o.angular_sigma;
    u.pixel_sigma = o.pixel_sigma;
    u.fine_scan_seconds = 60.0 + 10.0 * static_cast<double>(k);
    const Rigid3d& cam = s.camera_truth[k];
    for (int i : sees[k]) {
      const Eigen::Vector3d& x = s.landmark_truth[static_cast<size_t>(i)];
      u.tags.push_back(noisy(solve_test::RenderTag(cam, p.landmarks[static_cast<size_t>(i)].tag_id, x,
                                                   solve_test::FaceUpCorners(x, 0.0, quad), x)));
    }
    for (size_t f = 0; f < p.facilities.size(); ++f) {
      const PlanarPose marker = s.facility_truth[f] * p.facilities[f].facility_from_marker;
      if ((marker.position.head<2>() - cam.translation.head<2>()).norm() > o.reach) continue;
      u.tags.push_back(noisy(solve_test::RenderTag(cam, p.facilities[f].tag_id, marker.position,
                                                   solve_test::FaceUpCorners(marker.position, marker.yaw, quad),
                                                   marker.position)));
    }
    for (auto& t : u.tags) t.camera_id = u.camera_id;
    s.units.push_back(u);
  }
  return s;
}

}  // namespace plantshadow::joint_test
