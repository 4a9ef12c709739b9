// The paper's test setup (Hermann et al. 2023, section 4.2) as a synthetic
// generator, and the three solve pipelines compared by the benchmarks. The
// pipelines run the product's chains step by step (survey/adjusted_solver.h,
// survey/paper_solver.h); only OpenGV's resection is the benchmark's own.
//
// Setup: a 25 m x 20 m hall; the camera 7 m above the floor near the hall
// centre, ceiling mount (C's +z down) with a small mounting tilt (0.5 deg, 0.3
// deg); 5 landmarks about 3 m up on the four walls and one column, spread
// around the camera; 8 facilities on a line parallel to Y (x = 10.5 m, 2.5 m
// apart), all at yaw 180 deg, each with its measure mark on top at 0.8-1.2 m.
//
// Error model of one capture (every trial draws all of it anew):
//   pan   reading S_p = q * round((pan_true - e_p) / q), e_p ~ N(0, sigma_rep):
//         the fine scan steps the set value in q = 0.01 deg until the tag is
//         centred; the axis really goes to S + e (repeatability), and the
//         reading is the set value. sigma_rep = 0.02 deg / 4 = 0.005 deg: the
//         paper's repeatability RANGE at 1 % speed taken as +-2 sigma.
//   tilt  the same on the camera's own scale, with the systematic Eq. 23
//         error: the axis goes to S + a S + b + e (a = 0.0132, b = 1.241 deg).
//         The estimate uses a, b re-fitted from simulated calibration pairs
//         (-90..0 deg in 5 deg steps, 50 repetitions, reference = S + a S + b + e)
//         with FitTiltCorrection, so a small residual remains.
//   landmark survey error sigma 5 mm per axis; marker mounting error 2 mm per
//   axis and 0.2 deg; corner noise 0.2 px on the 4 corners of the detected quad
//   (100 mm tagStandard52h13, quad edge 60 mm) rendered at the real axis
//   direction with fx = fy = 10973 px (hfov 10 deg at 1920 px: a fine-scan
//   zoom where the quad spans about 80-100 px at 6-9 m).
// Not modelled: backlash (every tag approached from the same side), the tilt-
// axis offset and the pan zero (both calibrated away in the paper), lens
// distortion, detection failures.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opengv/absolute_pose/CentralAbsoluteAdapter.hpp>
#include <opengv/absolute_pose/methods.hpp>

#include "plantshadow/core/error.h"
#include "plantshadow/core/units.h"
#include "plantshadow/geometry/adjusted_resection.h"
#include "plantshadow/geometry/axis_correction.h"
#include "plantshadow/geometry/bearing.h"
#include "plantshadow/geometry/donner_resection.h"
#include "plantshadow/geometry/facility_uncertainty.h"
#include "plantshadow/geometry/flat_marker_yaw.h"
#include "plantshadow/geometry/planar_pose.h"
#include "plantshadow/geometry/rigid3.h"
#include "plantshadow/geometry/tag_yaw.h"
#include "plantshadow/survey/adjusted_solver.h"
#include "plantshadow/survey/paper_solver.h"

namespace plantshadow::bench {

struct ErrorModel {
  double repeatability_sigma = DegToRad(0.02 / 4.0);  // range 0.02 deg ~ 4 sigma
  double readout_step = DegToRad(0.01);               // set/readout quantum
  double tilt_slope = 0.0132;                         // Eq. 23 a
  double tilt_bias = DegToRad(1.241);                 // Eq. 23 b
  int calibration_repetitions = 50;
  double survey_sigma = 0.005;        // metres per axis
  double mounting_sigma = 0.002;      // metres per axis
  double mounting_yaw_sigma = DegToRad(0.2);
  double corner_sigma_px = 0.2;
  double focal_px = 10973.0;  // hfov 10 deg at 1920 px
  double quad_edge = 0.06;    // 100 mm tagStandard52h13: 6 of 10 cells

  // The same setup with every error switched off (the self-check).
  static ErrorModel NoiseFree() {
    ErrorModel m;
    m.repeatability_sigma = 0.0;
    m.readout_step = 0.0;
    m.survey_sigma = m.mounting_sigma = m.mounting_yaw_sigma = m.corner_sigma_px = 0.0;
    return m;
  }
  // Angular sigma of one reading: repeatability and the uniform readout
  // quantisation (q^2 / 12), radians.
  double ReadingSigma() const { return std::sqrt(repeatability_sigma * repeatability_sigma + readout_step * readout_step / 12.0); }
  Intrinsics Camera() const { return Intrinsics::CentredPinhole(focal_px); }
};

struct FacilityTruth {
  std::string id;
  PlanarPose plant_from_facility;
  PlanarPose facility_from_marker;  // nominal mounting (what the plant file says)
};

struct PaperSetup {
  Rigid3d plant_from_camera;
  std::vector<std::string> landmark_ids;
  std::vector<Eigen::Vector3d> landmarks;  // true positions
  std::vector<FacilityTruth> facilities;

  static PaperSetup Make(int num_landmarks = 5, unsigned seed = 1) {
    PaperSetup s;
    s.plant_from_camera = Rigid3d(Eigen::Matrix3d(RotZ(DegToRad(25.0)) * RotX(kPi) * RotY(DegToRad(0.5)) * RotX(DegToRad(-0.3))),
                                  Eigen::Vector3d(12.0, 10.0, 7.0));
    const std::vector<Eigen::Vector3d> five = {
        {0.2, 6.0, 3.0}, {24.8, 13.0, 3.1}, {9.0, 19.8, 2.9}, {16.0, 0.2, 3.0}, {15.2, 12.5, 3.05}};
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(0.2, 24.8), uy(0.2, 19.8), uz(2.5, 3.5);
    for (int i = 0; i < num_landmarks; ++i) {
      s.landmark_ids.push_back("L" + std::to_string(i + 1));
      s.landmarks.push_back(i < 5 ? five[static_cast<size_t>(i)] : Eigen::Vector3d(ux(rng), uy(rng), uz(rng)));
    }
    const double heights[8] = {0.8, 0.9, 1.0, 1.1, 1.2, 0.85, 0.95, 1.05};
    for (int k = 0; k < 8; ++k) {
      FacilityTruth f;
      f.id = "F" + std::to_string(k + 1);
      f.plant_from_facility = PlanarPose{Eigen::Vector3d(10.5, 10.0 + (k - 3.5) * 2.5, 0.0), kPi};
      f.facility_from_marker = PlanarPose{Eigen::Vector3d(0.3, -0.2 + 0.05 * k, heights[k]), 0.0};
      s.facilities.push_back(f);
    }
    return s;
  }
};

// One fine-scan observation of a tag centre.
struct TagObservation {
  PanTilt reading;    // the set values the camera reports
  PanTilt corrected;  // after the fitted Eq. 23 (the estimate of the real axis)
  PanTilt real;       // where the axis really was (truth; renders the corners)
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitZ();  // BearingFromPanTilt(corrected)
};

struct MarkerObservation {
  TagObservation tag;
  std::vector<Eigen::Vector2d> corners_px;  // libapriltag order (ApriltagCornersInTag)
  double height = 0.0;                      // nominal marker height in the plant
};

struct Capture {
  std::vector<TagObservation> landmarks;
  std::vector<Eigen::Vector3d> surveyed;  // landmark positions as surveyed (with survey error)
  std::vector<MarkerObservation> markers;
  AxisCorrectionFit tilt_fit;
  double tilt_fit_sigma_max = 0.0;  // max sigma of the fitted correction over the observed tilts, radians
  std::vector<PlanarPose> true_facility;
};

class CaptureSimulator {
 public:
  CaptureSimulator(const PaperSetup& setup, const ErrorModel& model) : s_(setup), m_(model) {}

  Capture Simulate(std::mt19937& rng) const {
    std::normal_distribution<double> g(0.0, 1.0);
    Capture cap;
    // Calibration pairs and the Eq. 23 fit.
    std::vector<std::pair<double, double>> pairs;
    for (int deg = -90; deg <= 0; deg += 5) {
      for (int r = 0; r < m_.calibration_repetitions; ++r) {
        const double set = DegToRad(deg);
        pairs.emplace_back(set, set + m_.tilt_slope * set + m_.tilt_bias + m_.repeatability_sigma * g(rng));
      }
    }
    cap.tilt_fit = FitTiltCorrection(pairs).value();
    // Line-fit covariance sigma^2 (X^T X)^-1 for [a, b] to predict the residual.
    Eigen::Matrix2d xtx = Eigen::Matrix2d::Zero();
    for (const auto& p : pairs) {
      const Eigen::Vector2d row(p.first, 1.0);
      xtx += row * row.transpose();
    }
    fit_cov_ = m_.repeatability_sigma * m_.repeatability_sigma * xtx.inverse();
    const Rigid3d camera_from_plant = Inverse(s_.plant_from_camera);
    for (size_t i = 0; i < s_.landmarks.size(); ++i) {
      cap.landmarks.push_back(Observe(camera_from_plant * s_.landmarks[i], cap.tilt_fit, rng));
      cap.surveyed.push_back(s_.landmarks[i] + m_.survey_sigma * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
    const Intrinsics k = m_.Camera();
    const auto corners_in_tag = ApriltagCornersInTag(m_.quad_edge);
    for (const FacilityTruth& f : s_.facilities) {
      PlanarPose mount = f.facility_from_marker;
      mount.position.x() += m_.mounting_sigma * g(rng);
      mount.position.y() += m_.mounting_sigma * g(rng);
      mount.yaw += m_.mounting_yaw_sigma * g(rng);
      const PlanarPose marker = f.plant_from_facility * mount;
      MarkerObservation mo;
      mo.height = f.facility_from_marker.position.z();
      mo.tag = Observe(camera_from_plant * marker.position, cap.tilt_fit, rng);
      const Rigid3d plant_from_view = s_.plant_from_camera * Rigid3d(CameraFromViewRotation(mo.tag.real), Eigen::Vector3d::Zero());
      const Rigid3d view_from_plant = Inverse(plant_from_view);
      for (const auto& c : corners_in_tag) {
        const Eigen::Vector3d x = marker.position + RotZ(marker.yaw) * Eigen::Vector3d(c.x(), c.y(), 0.0);
        Eigen::Vector2d px;
        ProjectToPixel(k, view_from_plant * x, &px);
        mo.corners_px.push_back(px + m_.corner_sigma_px * Eigen::Vector2d(g(rng), g(rng)));
      }
      cap.markers.push_back(mo);
      cap.true_facility.push_back(f.plant_from_facility);
    }
    for (const auto* obs_list : {&cap.landmarks}) {
      for (const auto& o : *obs_list) cap.tilt_fit_sigma_max = std::max(cap.tilt_fit_sigma_max, FitSigma(o.reading.tilt));
    }
    for (const auto& mo : cap.markers) cap.tilt_fit_sigma_max = std::max(cap.tilt_fit_sigma_max, FitSigma(mo.tag.reading.tilt));
    return cap;
  }

  // Sigma of the fitted tilt correction at reading `tilt` (radians).
  double FitSigma(double tilt) const {
    const Eigen::Vector2d row(tilt, 1.0);
    return std::sqrt(std::max(0.0, row.dot(fit_cov_ * row)));
  }
  const ErrorModel& model() const { return m_; }

 private:
  TagObservation Observe(const Eigen::Vector3d& x_in_camera, const AxisCorrectionFit& fit, std::mt19937& rng) const {
    std::normal_distribution<double> g(0.0, 1.0);
    const PanTilt truth = PanTiltFromBearing(x_in_camera);
    const double ep = m_.repeatability_sigma * g(rng);
    const double et = m_.repeatability_sigma * g(rng);
    auto quantise = [&](double v) { return m_.readout_step > 0.0 ? m_.readout_step * std::round(v / m_.readout_step) : v; };
    TagObservation o;
    // Real axis = S + a S + b + e  ->  the set value that centres the tag.
    o.reading.pan = quantise(truth.pan - ep);
    o.reading.tilt = quantise((truth.tilt - et - m_.tilt_bias) / (1.0 + m_.tilt_slope));
    o.real.pan = o.reading.pan + ep;
    o.real.tilt = o.reading.tilt + m_.tilt_slope * o.reading.tilt + m_.tilt_bias + et;
    o.corrected.pan = o.reading.pan;
    o.corrected.tilt = o.reading.tilt + fit.tilt_slope * o.reading.tilt + fit.tilt_bias;
    o.bearing = BearingFromPanTilt(o.corrected);
    return o;
  }

  PaperSetup s_;
  ErrorModel m_;
  mutable Eigen::Matrix2d fit_cov_ = Eigen::Matrix2d::Zero();
};

// ---- the three pipelines -------------------------------------------------

enum class Method { kPaper, kAdjusted, kOpenGv };
inline const char* MethodName(Method m) {
  return m == Method::kPaper ? "paper" : m == Method::kAdjusted ? "adjusted" : "opengv";
}

struct FacilityResult {
  PlanarPose plant_from_facility;
  double predicted_sigma_radial = std::nan("");  // sqrt(sigma_x^2 + sigma_y^2), metres
  double predicted_sigma_yaw = std::nan("");
};

struct CaptureResult {
  Rigid3d plant_from_camera;
  std::vector<FacilityResult> facilities;
};

struct PipelineInputs {
  const PaperSetup* setup = nullptr;
  const CaptureSimulator* sim = nullptr;
};

inline std::vector<LandmarkObservation> AdjustedInputs(const PaperSetup& s, const Capture& cap, const ErrorModel& m,
                                                       const CaptureSimulator& sim) {
  std::vector<LandmarkObservation> out;
  const double sigma = std::max(m.ReadingSigma(), DegToRad(1e-4));
  for (size_t i = 0; i < cap.landmarks.size(); ++i) {
    LandmarkObservation l;
    l.id = s.landmark_ids[i];
    l.position_in_plant = cap.surveyed[i];
    l.survey_sigma = Eigen::Vector3d::Constant(std::max(m.survey_sigma, 1e-4));
    l.bearing_in_camera = cap.landmarks[i].bearing;
    l.sigma_pan = sigma;
    const double fit_sigma = sim.FitSigma(cap.landmarks[i].reading.tilt);
    l.sigma_tilt = std::sqrt(sigma * sigma * (1.0 + m.tilt_slope) * (1.0 + m.tilt_slope) + fit_sigma * fit_sigma);
    out.push_back(l);
  }
  return out;
}

// The flat-marker yaw of geometry/flat_marker_yaw.h from corner pixels.
inline Result<double> FlatMarkerYawFromPixels(const std::vector<Eigen::Vector2d>& corners_px, const Intrinsics& k,
                                              const PanTilt& pt, const Rigid3d& plant_from_camera, double height,
                                              double quad_edge) {
  std::array<Eigen::Vector3d, 4> bearings;
  for (size_t i = 0; i < 4; ++i) bearings[i] = BearingFromPixel(pt, k, corners_px[i]);
  return FlatMarkerYaw(bearings, plant_from_camera, height, quad_edge);
}

// Marker yaw sigma from the corner noise: first-order propagation through the
// whole homography chain by central differences over the 8 pixel coordinates.
inline double MarkerYawSigma(const MarkerObservation& mo, const ErrorModel& m, const Rigid3d& plant_from_camera) {
  if (m.corner_sigma_px <= 0.0) return 0.0;
  double var = 0.0;
  const double h = 1e-3;
  for (size_t c = 0; c < 4; ++c) {
    for (int axis = 0; axis < 2; ++axis) {
      auto px_plus = mo.corners_px;
      auto px_minus = mo.corners_px;
      px_plus[c](axis) += h;
      px_minus[c](axis) -= h;
      const auto yp = FlatMarkerYawFromPixels(px_plus, m.Camera(), mo.tag.corrected, plant_from_camera, mo.height, m.quad_edge);
      const auto ym = FlatMarkerYawFromPixels(px_minus, m.Camera(), mo.tag.corrected, plant_from_camera, mo.height, m.quad_edge);
      if (!yp.ok() || !ym.ok()) return std::nan("");
      const double d = WrapAngle(*yp - *ym) / (2.0 * h);
      var += d * d * m.corner_sigma_px * m.corner_sigma_px;
    }
  }
  return std::sqrt(var);
}

// The tilt σ of a reading: the reading's own, scaled by Eq. 23's slope, and the
// fitted correction's σ at that tilt.
inline double TiltSigma(const ErrorModel& m, const CaptureSimulator& sim, double reading_tilt) {
  const double sigma = m.ReadingSigma();
  const double fit_sigma = sim.FitSigma(reading_tilt);
  return std::sqrt(sigma * sigma * (1.0 + m.tilt_slope) * (1.0 + m.tilt_slope) + fit_sigma * fit_sigma);
}

// One marker observation as the product's chains take it (survey/shadow_solver.h).
inline MarkSighting SightingOf(const MarkerObservation& mo, const ErrorModel& m, const CaptureSimulator& sim,
                               double sigma_marker_yaw) {
  MarkSighting out;
  out.bearing_in_camera = mo.tag.bearing;
  out.sigma_pan = m.ReadingSigma();
  out.sigma_tilt = TiltSigma(m, sim, mo.tag.reading.tilt);
  const Intrinsics k = m.Camera();
  for (size_t c = 0; c < 4; ++c) {
    out.corners_px[c] = mo.corners_px[c];
    out.corner_bearings_in_camera[c] = BearingFromPixel(mo.tag.corrected, k, mo.corners_px[c]);
  }
  out.intrinsics = k;
  out.optical_axis = mo.tag.corrected;
  out.camera_from_view = CameraFromViewRotation(mo.tag.corrected);
  out.quad_edge = m.quad_edge;
  out.sigma_marker_yaw = sigma_marker_yaw;
  return out;
}

inline MarkerMounting MountingOf(const FacilityTruth& f, const ErrorModel& m) {
  MarkerMounting mount;
  mount.facility_from_marker = f.facility_from_marker;
  mount.sigma_position = m.mounting_sigma;
  mount.sigma_yaw = m.mounting_yaw_sigma;
  return mount;
}

// Facilities from a camera pose (+ covariance) by the adjusted chain's facility
// step (survey/adjusted_solver.h: direct intersection, flat-marker yaw, the
// prediction of geometry/facility_uncertainty.h).
inline Result<CaptureResult> FacilitiesFromCamera(const PaperSetup& s, const Capture& cap, const ErrorModel& m,
                                                  const CaptureSimulator& sim, const CameraPoseWithCovariance& cam,
                                                  const std::vector<double>& yaw_sigmas) {
  CaptureResult out;
  out.plant_from_camera = cam.plant_from_camera;
  for (size_t k = 0; k < cap.markers.size(); ++k) {
    const MarkSighting sighting = SightingOf(cap.markers[k], m, sim, yaw_sigmas.empty() ? 0.0 : yaw_sigmas[k]);
    const auto est = LocateFacilityAdjusted(cam, sighting, MountingOf(s.facilities[k], m), s.facilities[k].id);
    if (!est.ok()) return est.error();
    FacilityResult fr;
    fr.plant_from_facility = PlanarPose{est->facility.position, est->facility.yaw};
    fr.predicted_sigma_radial = est->facility.SigmaRadial();
    fr.predicted_sigma_yaw = est->facility.SigmaYaw();
    out.facilities.push_back(fr);
  }
  return out;
}

inline Result<Rigid3d> OpenGvResection(const std::vector<Eigen::Vector3d>& bearings, const std::vector<Eigen::Vector3d>& points) {
  opengv::bearingVectors_t b(bearings.begin(), bearings.end());
  opengv::points_t p(points.begin(), points.end());
  opengv::absolute_pose::CentralAbsoluteAdapter adapter(b, p);
  const size_t n = points.size();
  double best = std::numeric_limits<double>::infinity();
  opengv::transformation_t best_t;
  // Kneip's P3P on every triplet (deterministic, like our exhaustive start),
  // scored by the summed squared bearing error over all landmarks.
  for (size_t i = 0; i < n && n <= 12; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      for (size_t k = j + 1; k < n; ++k) {
        const std::vector<int> idx = {static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)};
        for (const auto& t : opengv::absolute_pose::p3p_kneip(adapter, idx)) {
          double score = 0.0;
          for (size_t m = 0; m < n; ++m) {
            const Eigen::Vector3d f = (t.block<3, 3>(0, 0).transpose() * (points[m] - t.col(3))).normalized();
            score += (f - bearings[m]).squaredNorm();
          }
          if (score < best) {
            best = score;
            best_t = t;
          }
        }
      }
    }
  }
  if (n > 12) {
    best_t = opengv::absolute_pose::epnp(adapter);
    best = 0.0;
  }
  if (!std::isfinite(best)) return MakeError(ErrorCode::kDegenerate, "opengv: no P3P solution");
  adapter.sett(best_t.col(3));
  adapter.setR(best_t.block<3, 3>(0, 0));
  const opengv::transformation_t refined = opengv::absolute_pose::optimize_nonlinear(adapter);
  return Rigid3d(Eigen::Matrix3d(refined.block<3, 3>(0, 0)), Eigen::Vector3d(refined.col(3)));
}

// The paper: the product's PaperSolver (Donner + Helmert, Eq. 7-12, Eq. 18-19,
// Eq. 22). The paper gives no σ, so none is reported here.
inline Result<CaptureResult> RunPaper(const PaperSetup& s, const Capture& cap, const ErrorModel& m,
                                      const CaptureSimulator& sim) {
  PaperSolver paper;
  const auto camera = paper.SolveCamera(AdjustedInputs(s, cap, m, sim));
  if (!camera.ok()) return camera.error();
  CaptureResult out;
  out.plant_from_camera = camera->camera.plant_from_camera;
  for (size_t k = 0; k < cap.markers.size(); ++k) {
    const auto est = paper.LocateFacility(SightingOf(cap.markers[k], m, sim, 0.0), MountingOf(s.facilities[k], m),
                                          s.facilities[k].id);
    if (!est.ok()) return est.error();
    FacilityResult fr;
    fr.plant_from_facility = PlanarPose{est->facility.position, est->facility.yaw};
    out.facilities.push_back(fr);
  }
  return out;
}

// The product's adjusted chain: its camera step, then its facility step.
inline Result<CaptureResult> RunAdjusted(const PaperSetup& s, const Capture& cap, const ErrorModel& m,
                                         const CaptureSimulator& sim, const std::vector<double>& yaw_sigmas,
                                         CameraPoseWithCovariance* camera_out = nullptr) {
  const auto camera = SolveCameraAdjusted(AdjustedInputs(s, cap, m, sim));
  if (!camera.ok()) return camera.error();
  if (camera_out != nullptr) *camera_out = camera->camera;
  return FacilitiesFromCamera(s, cap, m, sim, camera->camera, yaw_sigmas);
}

// OpenGV's pose, then the same facility solve as adjusted (with the adjusted
// covariance for the prediction if `adjusted_camera` is given, else none).
inline Result<CaptureResult> RunOpenGv(const PaperSetup& s, const Capture& cap, const ErrorModel& m,
                                       const CaptureSimulator& sim, const std::vector<double>& yaw_sigmas) {
  std::vector<Eigen::Vector3d> b, p;
  for (size_t i = 0; i < cap.landmarks.size(); ++i) {
    b.push_back(cap.landmarks[i].bearing);
    p.push_back(cap.surveyed[i]);
  }
  const auto pose = OpenGvResection(b, p);
  if (!pose.ok()) return pose.error();
  CameraPoseWithCovariance cam{*pose, Eigen::Matrix<double, 6, 6>::Zero()};
  auto out = FacilitiesFromCamera(s, cap, m, sim, cam, yaw_sigmas);
  if (out.ok()) {
    for (auto& f : out->facilities) f.predicted_sigma_radial = f.predicted_sigma_yaw = std::nan("");
  }
  return out;
}

}  // namespace plantshadow::bench
