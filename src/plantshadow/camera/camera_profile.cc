#include "plantshadow/camera/camera_profile.h"

#include <cmath>
#include <sstream>

#include "plantshadow/core/atomic_file.h"
#include "plantshadow/core/units.h"
#include "plantshadow/core/yaml_reader.h"

namespace plantshadow {
namespace {

using namespace yaml_schema;  // NOLINT(google-build-using-namespace): the schema walk

ZoomModel ReadZoom(const Parser& p, MapReader& root) {
  root.Require("zoom", "the zoom model");
  MapReader z(p, root.Value("zoom"), root.KeyMark("zoom"), "zoom");
  const int width = static_cast<int>(z.Integer("width", 1920));
  const int height = static_cast<int>(z.Integer("height", 1080));
  Result<ZoomModel> model = MakeError(ErrorCode::kInternal, "unset");
  if (z.Has("table")) {
    std::vector<ZoomRow> rows;
    ForEachInList(z, "table", [&](const YAML::Node& node, const YAML::Mark& mark, const std::string& path) {
      MapReader r(p, node, mark, path);
      ZoomRow row;
      row.zoom = r.RequiredNumber("zoom", " in camera steps");
      row.intrinsics.fx = r.RequiredNumber("fx", " in pixels");
      row.intrinsics.fy = r.RequiredNumber("fy", " in pixels");
      row.intrinsics.cx = r.OptionalNumber("cx", 0.5 * (width - 1), " in pixels");
      row.intrinsics.cy = r.OptionalNumber("cy", 0.5 * (height - 1), " in pixels");
      row.intrinsics.k1 = r.OptionalNumber("k1", 0.0, "");
      row.intrinsics.k2 = r.OptionalNumber("k2", 0.0, "");
      row.intrinsics.width = width;
      row.intrinsics.height = height;
      r.Finish();
      rows.push_back(row);
    });
    model = ZoomModel::FromTable(rows);
  } else {
    model = ZoomModel::FromFieldOfView(width, height, z.AngleDeg("hfov_wide_deg", std::nullopt),
                                       z.AngleDeg("hfov_tele_deg", std::nullopt), z.OptionalNumber("min_zoom", 1, ""),
                                       z.OptionalNumber("max_zoom", 9999, ""));
  }
  if (!model.ok()) p.Fail(root.KeyMark("zoom"), "zoom", model.error().message);
  z.Finish();
  return *model;
}

CameraProfile ReadProfile(const Parser& p, const YAML::Node& doc) {
  MapReader root(p, doc, doc.Mark(), "");
  CameraProfile profile;
  profile.model = root.Text("model", std::string("unknown"), false);
  profile.zoom = ReadZoom(p, root);
  if (root.Has("axes")) {
    MapReader a(p, root.Value("axes"), root.KeyMark("axes"), "axes");
    AxisCorrection& c = profile.axes;
    c.tilt_slope = a.OptionalNumber("tilt_slope", 0.0, " (dimensionless)");
    c.tilt_bias = a.AngleDeg("tilt_bias_deg", 0.0);
    c.tilt_offset = a.AngleDeg("tilt_offset_deg", 0.0);
    c.pan_offset = a.AngleDeg("pan_offset_deg", 0.0);
    c.tilt_axis_offset = a.AngleDeg("tilt_axis_offset_deg", 0.0);
    a.Finish();
    const Status ok = c.Check();
    if (!ok.ok()) p.Fail(root.KeyMark("axes"), "axes", ok.error().message);
  } else {
    profile.axes = AxisCorrection{};
  }
  profile.pan_backlash = profile.tilt_backlash = 0.0;
  if (root.Has("backlash")) {
    MapReader b(p, root.Value("backlash"), root.KeyMark("backlash"), "backlash");
    profile.pan_backlash = b.AngleDeg("pan_deg", 0.0);
    profile.tilt_backlash = b.AngleDeg("tilt_deg", 0.0);
    b.Finish();
  }
  profile.repeatability_range = profile.readout_resolution = 0.0;
  if (root.Has("repeatability")) {
    MapReader r(p, root.Value("repeatability"), root.KeyMark("repeatability"), "repeatability");
    profile.repeatability_range = r.AngleDeg("range_at_approach_speed_deg", 0.0);
    profile.readout_resolution = r.AngleDeg("readout_resolution_deg", 0.0);
    r.Finish();
  }
  if (root.Has("motion")) {
    MapReader m(p, root.Value("motion"), root.KeyMark("motion"), "motion");
    profile.motion_start_latency_s = m.RequiredNumber("start_latency_s", " in seconds");
    if (m.Has("start_latency_median_s")) {
      profile.motion_start_latency_median_s = m.Number("start_latency_median_s", " in seconds");
    }
    m.Finish();
  }
  if (root.Has("response")) {
    const YAML::Node node = root.Value("response");
    if (node.IsMap()) {
      MapReader r(p, node, root.KeyMark("response"), "response");
      profile.response.kind = CameraResponse::Kind::kTable;
      const YAML::Node list = r.Value("table");
      if (!list.IsSequence() || list.size() != 256) {
        r.Fail("table", "expected a list of 256 linear values in 0..1, one per code 0..255");
      }
      profile.response.table.clear();
      for (size_t i = 0; i < list.size(); ++i) {
        const YAML::Node item = list[i];
        profile.response.table.push_back(NumberOf(p, item, item.Mark().is_null() ? r.KeyMark("table") : item.Mark(),
                                                  "response.table[" + std::to_string(i) + "]", " in 0..1"));
      }
      r.Finish();
    } else {
      Result<CameraResponse> parsed = ParseCameraResponse(root.Text("response", std::nullopt, true));
      if (!parsed.ok()) p.Fail(root.KeyMark("response"), "response", parsed.error().message);
      profile.response = *parsed;
    }
    if (Status ok = profile.response.Check(); !ok.ok()) p.Fail(root.KeyMark("response"), "response", ok.error().message);
  }
  root.Finish();
  const Status ok = profile.Check();
  if (!ok.ok()) p.Fail(doc.Mark(), "profile", ok.error().message);
  return profile;
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

AxisCorrection CameraProfile::ApproachCorrection() const {
  AxisCorrection c = axes;
  c.pan_offset -= 0.5 * pan_backlash;
  c.tilt_offset -= 0.5 * tilt_backlash;
  return c;
}

double CameraProfile::ReadingSigma() const {
  return std::sqrt((repeatability_range * repeatability_range + readout_resolution * readout_resolution) / 12.0);
}

Status CameraProfile::Check() const {
  PS_RETURN_IF_ERROR(axes.Check());
  if (!(pan_backlash >= 0.0 && tilt_backlash >= 0.0 && pan_backlash < DegToRad(5) && tilt_backlash < DegToRad(5)))
    return MakeError(ErrorCode::kInvalidArgument, "camera profile: backlash must be in [0, 5) deg");
  if (!(repeatability_range >= 0.0 && readout_resolution >= 0.0) || !(ReadingSigma() > 0.0))
    return MakeError(ErrorCode::kInvalidArgument,
                     "camera profile: repeatability range and readout resolution must be >= 0 and not both 0");
  const auto latency_ok = [](const std::optional<double>& v) {
    return !v || (*v >= 0.0 && *v <= kMaxMotionStartLatencyS);
  };
  if (!latency_ok(motion_start_latency_s) || !latency_ok(motion_start_latency_median_s) ||
      (motion_start_latency_median_s && !motion_start_latency_s) ||
      (motion_start_latency_median_s && *motion_start_latency_median_s > *motion_start_latency_s)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "camera profile: motion start_latency_s must be in [0, " + Num(kMaxMotionStartLatencyS) +
                         "] s, and start_latency_median_s (if given) in [0, start_latency_s]");
  }
  return Status::Ok();
}

double MotionStartTimeout(const CameraProfile& profile, double unmeasured_s) {
  if (!profile.motion_start_latency_s) return unmeasured_s;
  return 2.0 * *profile.motion_start_latency_s + 0.25;
}

CameraProfile DefaultCameraProfile() {
  CameraProfile p;
  p.pan_backlash = DegToRad(0.04);
  p.tilt_backlash = 0.0;
  p.repeatability_range = DegToRad(0.02);
  p.readout_resolution = DegToRad(0.01);
  return p;
}

Result<CameraProfile> ParseCameraProfileYaml(const std::string& text, const std::string& source) {
  return ReadYamlDocument<CameraProfile>(text, source, ReadProfile);
}

Result<CameraProfile> LoadCameraProfile(const std::filesystem::path& path) {
  auto text = ReadFile(path);
  if (!text.ok()) return text.error();
  return ParseCameraProfileYaml(*text, path.string());
}

std::string ToCameraProfileYaml(const CameraProfile& p) {
  std::ostringstream out;
  out << "# plantshadow camera profile (docs/cameras.md); angles in degrees.\n";
  out << "model: \"" << p.model << "\"\n";
  const Intrinsics first = p.zoom.rows().front().intrinsics;
  out << "zoom:\n  width: " << first.width << "\n  height: " << first.height << "\n";
  if (p.zoom.is_table()) {
    out << "  table:\n";
    for (const auto& r : p.zoom.rows()) {
      const Intrinsics& k = r.intrinsics;
      out << "    - {zoom: " << Num(r.zoom) << ", fx: " << Num(k.fx) << ", fy: " << Num(k.fy) << ", cx: " << Num(k.cx)
          << ", cy: " << Num(k.cy) << ", k1: " << Num(k.k1) << ", k2: " << Num(k.k2) << "}\n";
    }
  } else {
    const Intrinsics last = p.zoom.rows().back().intrinsics;
    out << "  hfov_wide_deg: " << Num(RadToDeg(2 * std::atan(0.5 * first.width / first.fx))) << "\n"
        << "  hfov_tele_deg: " << Num(RadToDeg(2 * std::atan(0.5 * last.width / last.fx))) << "\n"
        << "  min_zoom: " << Num(p.zoom.MinZoom()) << "\n  max_zoom: " << Num(p.zoom.MaxZoom()) << "\n";
  }
  out << "axes:\n  tilt_slope: " << Num(p.axes.tilt_slope) << "\n  tilt_bias_deg: " << Num(RadToDeg(p.axes.tilt_bias))
      << "\n  tilt_offset_deg: " << Num(RadToDeg(p.axes.tilt_offset))
      << "\n  pan_offset_deg: " << Num(RadToDeg(p.axes.pan_offset))
      << "\n  tilt_axis_offset_deg: " << Num(RadToDeg(p.axes.tilt_axis_offset)) << "\n";
  out << "backlash:\n  pan_deg: " << Num(RadToDeg(p.pan_backlash)) << "\n  tilt_deg: " << Num(RadToDeg(p.tilt_backlash))
      << "\n";
  out << "repeatability:\n  range_at_approach_speed_deg: " << Num(RadToDeg(p.repeatability_range))
      << "\n  readout_resolution_deg: " << Num(RadToDeg(p.readout_resolution)) << "\n";
  if (p.motion_start_latency_s) {
    out << "motion:\n  start_latency_s: " << Num(*p.motion_start_latency_s) << "\n";
    if (p.motion_start_latency_median_s) out << "  start_latency_median_s: " << Num(*p.motion_start_latency_median_s) << "\n";
  }
  if (p.response.kind == CameraResponse::Kind::kTable) {
    out << "response:\n  table: [";
    for (size_t i = 0; i < p.response.table.size(); ++i) out << (i ? ", " : "") << Num(p.response.table[i]);
    out << "]\n";
  } else {
    out << "response: " << p.response.Describe() << "\n";
  }
  return out.str();
}

Status SaveCameraProfile(const std::filesystem::path& path, const CameraProfile& profile) {
  PS_RETURN_IF_ERROR(profile.Check());
  return WriteFileAtomically(path, ToCameraProfileYaml(profile));
}

}  // namespace plantshadow
