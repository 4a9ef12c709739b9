#include "plantshadow/model/observations.h"

#include <cstdint>

#include "plantshadow/core/json_reader.h"
#include "plantshadow/core/units.h"
#include "plantshadow/model/record.h"
#include "plantshadow/plant/cameras.h"

namespace plantshadow {
namespace {

using nlohmann::json;

json IntrinsicsToJson(const Intrinsics& k) {
  return {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"k1", k.k1},
          {"k2", k.k2}, {"width", k.width}, {"height", k.height}};
}

json PixelToJson(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

}  // namespace

const char* ToString(ScanPhase phase) { return phase == ScanPhase::kRough ? "rough" : "fine"; }

std::set<int> Observations::FineTagIds() const {
  std::set<int> ids;
  for (const TagObservation& t : tags)
    if (t.phase == ScanPhase::kFine) ids.insert(t.tag_id);
  return ids;
}

double Observations::FineSecondsPerMarker() const {
  const size_t markers = FineTagIds().size();
  return markers == 0 ? 0.0 : fine_scan_seconds / static_cast<double>(markers);
}

std::string ObservationsToJson(const Observations& obs) {
  json j = RecordHeader(kObservationsRecord);
  j["plant"] = obs.plant_name;
  j["camera"] = obs.camera;
  if (!obs.camera_id.empty()) j["camera_id"] = obs.camera_id;
  j["strategy"] = obs.strategy;
  j["clock"] = obs.clock;
  j["seed"] = obs.seed;
  const AxisCorrection& a = obs.axis_correction;
  j["axis_correction"] = {{"tilt_slope", a.tilt_slope},
                          {"tilt_bias_deg", RadToDeg(a.tilt_bias)},
                          {"tilt_offset_deg", RadToDeg(a.tilt_offset)},
                          {"pan_offset_deg", RadToDeg(a.pan_offset)},
                          {"tilt_axis_offset_deg", RadToDeg(a.tilt_axis_offset)}};
  j["angular_sigma_deg"] = RadToDeg(obs.angular_sigma);
  j["pixel_sigma"] = obs.pixel_sigma;
  j["timing"] = {{"rough_scan_s", obs.rough_scan_seconds}, {"fine_scan_s", obs.fine_scan_seconds}};
  json tags = json::array();
  for (const auto& t : obs.tags) {
    PS_CHECK(t.camera_id.empty() || t.camera_id == obs.camera_id,
             "a sighting of camera " + t.camera_id + " in the unit of camera " + obs.camera_id);
    json corners = json::array();
    for (const auto& c : t.corners) corners.push_back(PixelToJson(c));
    tags.push_back({{"tag_id", t.tag_id},
                    {"family", t.family},
                    {"phase", ToString(t.phase)},
                    {"pan_deg", RadToDeg(t.reported.pan)},
                    {"tilt_deg", RadToDeg(t.reported.tilt)},
                    {"zoom", t.zoom},
                    {"intrinsics", IntrinsicsToJson(t.intrinsics)},
                    {"centre_px", PixelToJson(t.centre)},
                    {"corners_px", corners},
                    {"decision_margin", t.decision_margin},
                    {"camera_time_s", t.camera_time}});
  }
  j["tags"] = tags;
  j["unknown_tags"] = obs.unknown_tags;
  j["missing_tags"] = obs.missing_tags;
  j["hidden_tags"] = obs.hidden_tags;
  // Full precision: a re-solve must reproduce the capture bit for bit.
  return j.dump(1) + "\n";
}

namespace {

// Plausible ranges (docs/observations.md): wide enough for every camera and
// correction we know, narrow enough that a value like 1e30 is an error and
// never a facility pose.
constexpr double kMaxPanDeg = 360.0;        // a full turn either way
constexpr double kMaxTiltDeg = 180.0;
constexpr double kMaxCorrectionDeg = 30.0;  // Eq. 23's bias is about 1.2 deg
constexpr double kMaxSeconds = 1e7;         // 115 days of camera time
constexpr int kMaxImageSide = 100000;

unsigned ReadSeed(JsonReader& r, const nlohmann::json& j) {
  const nlohmann::json* v = r.Field(j, "$", "seed");
  if (v == nullptr) return 0;
  if (!v->is_number_integer() || v->get<std::int64_t>() < 0 || v->get<std::uint64_t>() > 0xFFFFFFFFu) {
    r.Fail("$.seed", "expected an integer in [0, 4294967295]");
    return 0;
  }
  return static_cast<unsigned>(v->get<std::uint64_t>());
}

void ReadIntrinsics(JsonReader& r, const nlohmann::json& k, const std::string& pk, Intrinsics& out) {
  r.OnlyKeys(k, pk, {"fx", "fy", "cx", "cy", "k1", "k2", "width", "height"});
  out.width = r.Int(k, pk, "width");
  out.height = r.Int(k, pk, "height");
  if (!r.error() && (out.width <= 0 || out.width > kMaxImageSide || out.height <= 0 || out.height > kMaxImageSide)) {
    r.Fail(pk, "expected width and height in [1, " + std::to_string(kMaxImageSide) + "] px");
  }
  const double w = out.width, h = out.height;
  out.fx = r.NumberIn(k, pk, "fx", 1e-3, 1e7, "px");
  out.fy = r.NumberIn(k, pk, "fy", 1e-3, 1e7, "px");
  out.cx = r.NumberIn(k, pk, "cx", -w, 2 * w, "px (about the image's width)");
  out.cy = r.NumberIn(k, pk, "cy", -h, 2 * h, "px (about the image's height)");
  out.k1 = r.NumberIn(k, pk, "k1", -10, 10);
  out.k2 = r.NumberIn(k, pk, "k2", -100, 100);
  if (!r.error()) {
    const Status ok = out.Check();
    if (!ok.ok()) r.Fail(pk, ok.error().message);
  }
}

// A pixel of a detection lies in the image, with a quarter of it to spare
// (a corner fitted to a tag at the border may fall just outside).
void CheckPixelInImage(JsonReader& r, const Eigen::Vector2d& p, const Intrinsics& k, const std::string& path) {
  if (r.error()) return;
  const double mx = 0.25 * k.width, my = 0.25 * k.height;
  if (p.x() < -mx || p.x() > k.width + mx || p.y() < -my || p.y() > k.height + my) {
    r.Fail(path, "pixel (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ") lies outside the " +
                     std::to_string(k.width) + " x " + std::to_string(k.height) + " px image");
  }
}

TagObservation ReadTag(JsonReader& r, const nlohmann::json& jt, const std::string& p) {
  r.OnlyKeys(jt, p, {"tag_id", "family", "phase", "pan_deg", "tilt_deg", "zoom", "intrinsics", "centre_px",
                     "corners_px", "decision_margin", "camera_time_s"});
  TagObservation t;
  t.tag_id = r.Int(jt, p, "tag_id");
  if (!r.error() && t.tag_id < 0) r.Fail(p + ".tag_id", "expected a tag id >= 0");
  t.family = r.String(jt, p, "family");
  const std::string phase = r.String(jt, p, "phase");
  if (phase == ToString(ScanPhase::kRough)) {
    t.phase = ScanPhase::kRough;
  } else if (phase == ToString(ScanPhase::kFine)) {
    t.phase = ScanPhase::kFine;
  } else if (!r.error()) {
    r.Fail(p + ".phase", "expected \"rough\" or \"fine\"");
  }
  t.reported.pan = DegToRad(r.NumberIn(jt, p, "pan_deg", -kMaxPanDeg, kMaxPanDeg, "deg"));
  t.reported.tilt = DegToRad(r.NumberIn(jt, p, "tilt_deg", -kMaxTiltDeg, kMaxTiltDeg, "deg"));
  t.zoom = r.NumberIn(jt, p, "zoom", 0.0, 1e6, "camera steps");
  if (const nlohmann::json* k = r.Field(jt, p, "intrinsics")) ReadIntrinsics(r, *k, p + ".intrinsics", t.intrinsics);
  t.centre = r.Vector<2>(jt, p, "centre_px");
  CheckPixelInImage(r, t.centre, t.intrinsics, p + ".centre_px");
  const auto corners = r.Matrix<4, 2>(jt, p, "corners_px");
  for (int c = 0; c < 4; ++c) {
    t.corners[static_cast<size_t>(c)] = corners.row(c).transpose();
    CheckPixelInImage(r, t.corners[static_cast<size_t>(c)], t.intrinsics,
                      p + ".corners_px[" + std::to_string(c) + "]");
  }
  t.decision_margin = r.NumberIn(jt, p, "decision_margin", -1e6, 1e6);
  t.camera_time = r.NumberIn(jt, p, "camera_time_s", 0.0, kMaxSeconds, "s");
  return t;
}

}  // namespace

Result<Observations> ObservationsFromJson(const std::string& text, const std::string& source) {
  auto parsed = ParseRecord(text, kObservationsRecord, source);
  if (!parsed.ok()) return parsed.error();
  const json& j = *parsed;
  JsonReader r(source);
  r.OnlyKeys(j, "$", {"format", "version", "plant", "camera", "camera_id", "strategy", "clock", "seed",
                      "axis_correction", "angular_sigma_deg", "pixel_sigma", "timing", "tags", "unknown_tags", "missing_tags",
                      "hidden_tags"});
  Observations obs;
  obs.plant_name = r.String(j, "$", "plant");
  obs.camera = r.String(j, "$", "camera");
  if (j.contains("camera_id")) {  // optional (multi-camera plants, v1.2)
    obs.camera_id = r.String(j, "$", "camera_id");
    if (!r.error() && !IsValidCameraId(obs.camera_id))
      r.Fail("$.camera_id", "expected a camera id of 1 to 64 letters, digits, '_', '-' or '.'");
  }
  obs.strategy = r.String(j, "$", "strategy");
  obs.clock = r.String(j, "$", "clock");
  obs.seed = ReadSeed(r, j);
  if (const json* a = r.Field(j, "$", "axis_correction")) {
    const std::string p = "$.axis_correction";
    r.OnlyKeys(*a, p, {"tilt_slope", "tilt_bias_deg", "tilt_offset_deg", "pan_offset_deg", "tilt_axis_offset_deg"});
    const double m = kMaxCorrectionDeg;
    obs.axis_correction.tilt_slope = r.NumberIn(*a, p, "tilt_slope", -0.5, 0.5);
    obs.axis_correction.tilt_bias = DegToRad(r.NumberIn(*a, p, "tilt_bias_deg", -m, m, "deg"));
    obs.axis_correction.tilt_offset = DegToRad(r.NumberIn(*a, p, "tilt_offset_deg", -m, m, "deg"));
    obs.axis_correction.pan_offset = DegToRad(r.NumberIn(*a, p, "pan_offset_deg", -m, m, "deg"));
    obs.axis_correction.tilt_axis_offset = DegToRad(r.NumberIn(*a, p, "tilt_axis_offset_deg", -m, m, "deg"));
  }
  obs.angular_sigma = DegToRad(r.NumberIn(j, "$", "angular_sigma_deg", 0.0, 10.0, "deg"));
  obs.pixel_sigma = r.NumberIn(j, "$", "pixel_sigma", 0.0, 100.0, "px");
  if (const json* t = r.Field(j, "$", "timing")) {
    r.OnlyKeys(*t, "$.timing", {"rough_scan_s", "fine_scan_s"});
    obs.rough_scan_seconds = r.NumberIn(*t, "$.timing", "rough_scan_s", 0.0, kMaxSeconds, "s");
    obs.fine_scan_seconds = r.NumberIn(*t, "$.timing", "fine_scan_s", 0.0, kMaxSeconds, "s");
  }
  if (const json* tags = r.Array(j, "$", "tags")) {
    for (size_t i = 0; i < tags->size() && !r.error(); ++i) {
      obs.tags.push_back(ReadTag(r, (*tags)[i], "$.tags[" + std::to_string(i) + "]"));
    }
  }
  for (TagObservation& t : obs.tags) t.camera_id = obs.camera_id;
  obs.unknown_tags = r.IntList(j, "$", "unknown_tags");
  obs.missing_tags = r.IntList(j, "$", "missing_tags");
  if (j.contains("hidden_tags"))
    obs.hidden_tags = r.IntList(j, "$", "hidden_tags");  // optional (added in v1.1)
  if (r.error()) return *r.error();
  return obs;
}

}  // namespace plantshadow
