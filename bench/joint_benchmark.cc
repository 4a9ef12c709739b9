// Joint adjustment of plant-site's six cameras against each camera solved alone
// (issue 15), on the same observations, median over seeds.
//
// Observations: every camera's fine sightings rendered by the ideal pinhole of
// testing/solve_test_util.h at the scenario's true camera and facility poses,
// with Gaussian noise on the reported pan/tilt (--sigma-deg) and 0.2 px on the
// pixels; the landmarks' true positions are the survey plus N(0, 3 mm) per axis
// (the σ the plant file states). Which camera measures what is planned from the
// plant file alone (approximate camera positions, expected poses):
//   landmarks: within 28 m horizontally and in line of sight (plant/line_of_sight.h);
//   marks:     in line of sight within 25 m; assigned to the camera with the
//              smallest predicted σ (the ray-plane error grows as (H² + ρ²) / H),
//              and also to the second best when its predicted σ is within 1.6×
//              (overlap zones observed by two cameras on purpose).
// No virtual-camera rendering and no scan: camera time is not measured here.
// The run checks its result against the truth first (exit 1 if the joint max XY
// exceeds 50 mm or a camera is not solved).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "plantshadow/core/units.h"
#include "plantshadow/plant/cameras.h"
#include "plantshadow/plant/line_of_sight.h"
#include "plantshadow/plant/scenarios.h"
#include "plantshadow/survey/joint_solver.h"
#include "plantshadow/survey/solve.h"
#include "plantshadow/testing/solve_test_util.h"

namespace plantshadow {
namespace {

struct Plan {
  std::vector<std::vector<int>> landmarks;   // per camera: landmark indices
  std::vector<std::vector<int>> facilities;  // per camera: facility indices
};

Plan PlanAssignment(const Plant& p) {
  Plan plan;
  plan.landmarks.resize(p.cameras.size());
  plan.facilities.resize(p.cameras.size());
  for (size_t k = 0; k < p.cameras.size(); ++k) {
    const Eigen::Vector3d eye = *p.cameras[k].approximate_position;
    for (size_t i = 0; i < p.landmarks.size(); ++i)
      if ((eye.head<2>() - p.landmarks[i].position.head<2>()).norm() <= 28.0 &&
          !BlockerOfSight(p, eye, p.landmarks[i].position))
        plan.landmarks[k].push_back(static_cast<int>(i));
  }
  for (size_t f = 0; f < p.facilities.size(); ++f) {
    const Facility& fac = p.facilities[f];
    const Eigen::Vector3d mark = (*fac.expected_plant_from_facility * fac.facility_from_marker).position;
    std::vector<std::pair<double, size_t>> sigma;
    for (size_t k = 0; k < p.cameras.size(); ++k) {
      const Eigen::Vector3d eye = *p.cameras[k].approximate_position;
      const double rho = (eye.head<2>() - mark.head<2>()).norm();
      const double h = eye.z() - mark.z();
      if (rho > 25.0 || BlockerOfSight(p, eye, mark, &fac)) continue;
      sigma.emplace_back((h * h + rho * rho) / h, k);
    }
    std::sort(sigma.begin(), sigma.end());
    for (size_t j = 0; j < sigma.size() && j < 2; ++j)
      if (j == 0 || sigma[j].first <= 1.6 * sigma[0].first) plan.facilities[sigma[j].second].push_back(static_cast<int>(f));
  }
  return plan;
}

struct SeedResult {
  double joint_max = 0, joint_rms = 0, alone_max = 0, alone_rms = 0;
  double overlap_joint_rms = 0, overlap_alone_rms = 0, tie_max = 0, cam5_max = 0, nees = 0;
  int found = 0, overlap = 0, cam5_ties = 0, cam5_landmarks = 0;
  bool bump_rejected_alone = false;
  double solve_s = 0;
};

std::vector<Observations> Render(const Plant& p, const Plan& plan, const std::vector<Eigen::Vector3d>& lm_truth,
                                 unsigned seed, double sigma) {
  std::mt19937 rng(seed * 7919u + 1u);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double quad = p.markers.QuadEdge();
  std::vector<Observations> units;
  for (size_t k = 0; k < p.cameras.size(); ++k) {
    Observations u;
    u.plant_name = p.name;
    u.camera_id = p.cameras[k].id;
    u.camera = "synthetic " + u.camera_id;
    u.strategy = "fast";
    u.clock = "virtual";
    u.angular_sigma = sigma;
    u.pixel_sigma = 0.2;
    const Rigid3d cam = p.simulation->plant_from_camera_by_id.at(u.camera_id);
    auto add = [&](int tag, const Eigen::Vector3d& x, double yaw) {
      TagObservation t = solve_test::RenderTag(cam, tag, x, solve_test::FaceUpCorners(x, yaw, quad), x);
      t.reported.pan += sigma * n01(rng);
      t.reported.tilt += sigma * n01(rng);
      t.centre += 0.2 * Eigen::Vector2d(n01(rng), n01(rng));
      for (auto& c : t.corners) c += 0.2 * Eigen::Vector2d(n01(rng), n01(rng));
      t.camera_id = u.camera_id;
      u.tags.push_back(t);
    };
    for (int i : plan.landmarks[k]) add(p.landmarks[static_cast<size_t>(i)].tag_id, lm_truth[static_cast<size_t>(i)], 0.0);
    for (int f : plan.facilities[k]) {
      const Facility& fac = p.facilities[static_cast<size_t>(f)];
      const PlanarPose m = p.simulation->plant_from_facility.at(fac.id) * fac.facility_from_marker;
      add(fac.tag_id, m.position, m.yaw);
    }
    units.push_back(u);
  }
  return units;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

}  // namespace
}  // namespace plantshadow

int main(int argc, char** argv) {
  using namespace plantshadow;  // NOLINT(google-build-using-namespace)
  CLI::App app("joint adjustment of plant-site's cameras against each camera alone");
  int seeds = 10;
  double sigma_deg = 0.005;
  std::string bump_id = "S2";
  app.add_option("--seeds", seeds, "seeds (median over them)");
  app.add_option("--sigma-deg", sigma_deg, "angular noise of one fine observation, degrees");
  app.add_option("--bump", bump_id, "landmark bumped 0.2 m in the bump runs");
  CLI11_PARSE(app, argc, argv);
  auto loaded = LoadScenario("plant-site");
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().ToString().c_str());
    return 1;
  }
  const Plant& p = *loaded;
  const Plan plan = PlanAssignment(p);
  int measured = 0;
  for (size_t k = 0; k < p.cameras.size(); ++k) {
    std::printf("%s: %zu landmarks, %zu marks assigned\n", p.cameras[k].id.c_str(), plan.landmarks[k].size(),
                plan.facilities[k].size());
    measured += static_cast<int>(plan.facilities[k].size());
  }
  std::printf("marks assigned: %d sightings of %zu facilities\n", measured, p.facilities.size());
  const double sigma = DegToRad(sigma_deg);
  size_t bump_index = 0;
  while (bump_index < p.landmarks.size() && p.landmarks[bump_index].id != bump_id) ++bump_index;
  std::vector<SeedResult> results;
  int rejected_right = 0;
  bool failed = false;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::normal_distribution<double> n01(0.0, 1.0);
    std::vector<Eigen::Vector3d> lm_truth;
    for (const Landmark& l : p.landmarks)
      lm_truth.push_back(l.position + l.survey_sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
    const auto units = Render(p, plan, lm_truth, static_cast<unsigned>(seed), sigma);
    const auto t0 = std::chrono::steady_clock::now();
    auto joint = SolveJointShadow(p, units);
    SeedResult r;
    r.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!joint.ok()) {
      std::fprintf(stderr, "seed %d: %s\n", seed, joint.error().ToString().c_str());
      return 1;
    }
    std::map<std::string, Solution> alone;
    for (size_t k = 0; k < p.cameras.size(); ++k) {
      if (plan.landmarks[k].size() < 3) continue;
      auto solved = SolveShadow(*PlantForCamera(p, p.cameras[k].id), units[k]);
      if (solved.ok()) alone.emplace(p.cameras[k].id, *solved);
    }
    double j2 = 0, a2 = 0, oj2 = 0, oa2 = 0;
    int na = 0, noa = 0;
    for (size_t f = 0; f < p.facilities.size(); ++f) {
      const FacilityResult& jf = joint->shadow.facilities[f];
      if (!jf.found) continue;
      const Eigen::Vector2d truth = p.simulation->plant_from_facility.at(jf.id).position.head<2>();
      const double e = (jf.plant_from_facility.position.head<2>() - truth).norm();
      ++r.found;
      j2 += e * e;
      r.joint_max = std::max(r.joint_max, e);
      r.nees += (e / jf.SigmaXy()) * (e / jf.SigmaXy());
      const bool two = jf.cameras.size() >= 2;
      if (two) r.tie_max = std::max(r.tie_max, e);
      if (jf.cameras == std::vector<std::string>{"CAM5"}) r.cam5_max = std::max(r.cam5_max, e);
      for (const std::string& id : jf.cameras) {
        auto it = alone.find(id);
        if (it == alone.end()) continue;
        const FacilityResult& af = it->second.shadow.facilities[f];
        const double ea = (af.plant_from_facility.position.head<2>() - truth).norm();
        a2 += ea * ea;
        ++na;
        r.alone_max = std::max(r.alone_max, ea);
        if (two) {
          oa2 += ea * ea;
          oj2 += e * e;
          ++noa;
        }
      }
    }
    r.joint_rms = std::sqrt(j2 / r.found);
    r.alone_rms = std::sqrt(a2 / std::max(1, na));
    r.overlap_joint_rms = std::sqrt(oj2 / std::max(1, noa));
    r.overlap_alone_rms = std::sqrt(oa2 / std::max(1, noa));
    r.overlap = noa;
    r.nees /= r.found;
    for (const auto& c : joint->cameras)
      if (c.id == "CAM5") {
        r.cam5_ties = c.tie_marks;
        r.cam5_landmarks = static_cast<int>(c.landmarks.size());
      }
    if (r.joint_max > 0.05) failed = true;
    // The bump run: the same seed with one landmark moved 0.2 m along its wall.
    std::vector<Eigen::Vector3d> bumped = lm_truth;
    const Eigen::Vector3d along = p.landmarks[bump_index].plant_from_tag_rotation.col(0);
    bumped[bump_index] += 0.2 * along;
    auto jb = SolveJointShadow(p, Render(p, plan, bumped, static_cast<unsigned>(seed), sigma));
    bool right = jb.ok();
    for (size_t i = 0; right && i < jb->landmarks.size(); ++i)
      right = jb->landmarks[i].rejected == (i == bump_index);
    bool named = false;
    if (jb.ok())
      for (const auto& m : jb->messages) named = named || m.find("landmark " + bump_id + " ") != std::string::npos;
    rejected_right += right && named ? 1 : 0;
    std::printf("seed %2d: joint max %.1f mm rms %.2f mm | alone max %.1f mm rms %.2f mm | overlap (%d pairs) joint "
                "%.2f alone %.2f mm | two-ray max %.1f mm | CAM5 (%d landmarks, %d tie marks) max %.1f mm | NEES %.2f | "
                "bump %s | solve %.2f s\n",
                seed, r.joint_max * 1e3, r.joint_rms * 1e3, r.alone_max * 1e3, r.alone_rms * 1e3, r.overlap,
                r.overlap_joint_rms * 1e3, r.overlap_alone_rms * 1e3, r.tie_max * 1e3, r.cam5_landmarks, r.cam5_ties,
                r.cam5_max * 1e3, r.nees, right && named ? "rejected" : "MISSED", r.solve_s);
    results.push_back(r);
  }
  auto med = [&](auto field) {
    std::vector<double> v;
    for (const auto& r : results) v.push_back(field(r));
    return Median(v);
  };
  std::printf("\nmedian over %d seeds (sigma %.4f deg, survey 3 mm):\n", seeds, sigma_deg);
  std::printf("  joint:  max XY %.1f mm, RMS %.2f mm (%d facilities found)\n", med([](auto& r) { return r.joint_max * 1e3; }),
              med([](auto& r) { return r.joint_rms * 1e3; }), results.front().found);
  std::printf("  alone:  max XY %.1f mm, RMS %.2f mm (cameras with >= 3 landmarks, each alone)\n",
              med([](auto& r) { return r.alone_max * 1e3; }), med([](auto& r) { return r.alone_rms * 1e3; }));
  const double oj = med([](auto& r) { return r.overlap_joint_rms; }), oa = med([](auto& r) { return r.overlap_alone_rms; });
  std::printf("  overlap zones: joint RMS %.2f mm vs alone %.2f mm: %.0f %% better\n", oj * 1e3, oa * 1e3,
              100.0 * (1.0 - oj / oa));
  std::printf("  two-ray marks: max XY %.1f mm (flat floor)\n", med([](auto& r) { return r.tie_max * 1e3; }));
  std::printf("  CAM5 (2 landmarks): solved, its own facilities max XY %.1f mm, %d tie marks\n",
              med([](auto& r) { return r.cam5_max * 1e3; }), results.front().cam5_ties);
  std::printf("  landmark %s bumped 0.2 m: rejected and named %d of %d\n", bump_id.c_str(), rejected_right, seeds);
  std::printf("  sigma honesty: median of mean (error / sigma_xy)^2 = %.2f\n", med([](auto& r) { return r.nees; }));
  std::printf("  joint solve wall time: median %.2f s\n", med([](auto& r) { return r.solve_s; }));
  return failed ? 1 : 0;
}
