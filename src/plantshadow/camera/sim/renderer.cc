#include "plantshadow/camera/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/LU>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "plantshadow/vision/camera_response.h"

namespace plantshadow {

namespace {

constexpr double kNearZ = 0.01;     // metres: clip plane of the rasteriser
constexpr float kTagBlack = 22.0f;  // grey levels of the printed tag under full light
constexpr float kTagWhite = 218.0f;
// Steps per linear grey level of the encoding table (its error < 0.02 grey levels).
constexpr int kEncodeSteps = 16;
// Below this length (pixels) a motion blur is left out.
constexpr double kMinMotionBlurPx = 0.05;

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint32_t HashCell(std::int64_t a, std::int64_t b, std::uint32_t salt) {
  return static_cast<std::uint32_t>(
      SplitMix64(static_cast<std::uint64_t>(a) * 73856093ull ^ static_cast<std::uint64_t>(b) * 19349663ull ^ salt) &
      0xffffffffu);
}

// Light on a surface with plant-frame normal n: tops brightest, sides by direction.
float Light(const Eigen::Vector3d& n) {
  return static_cast<float>(0.68 + 0.32 * std::abs(n.z()) + 0.07 * n.x() - 0.04 * n.y());
}

struct ViewGeometry {
  Eigen::Matrix3d view_from_plant_r;
  Eigen::Vector3d centre;  // camera centre in the plant
  Eigen::Vector3d d0, du, dv;  // plant-frame ray of pixel (u, v): d0 + u du + v dv (view z = 1)
  double fx, fy, cx, cy;
  int width, height;
};

ViewGeometry MakeView(const RenderView& view) {
  const Intrinsics& k = view.intrinsics;
  PS_CHECK(k.Check().ok(), "render view: invalid intrinsics");
  PS_CHECK(k.k1 == 0.0 && k.k2 == 0.0, "the renderer draws an undistorted pinhole image");
  ViewGeometry g;
  const Eigen::Matrix3d plant_from_view = view.plant_from_camera.RotationMatrix() * view.camera_from_view;
  g.view_from_plant_r = plant_from_view.transpose();
  g.centre = view.plant_from_camera.translation;
  g.du = plant_from_view.col(0) / k.fx;
  g.dv = plant_from_view.col(1) / k.fy;
  g.d0 = plant_from_view.col(2) - k.cx * g.du - k.cy * g.dv;
  g.fx = k.fx;
  g.fy = k.fy;
  g.cx = k.cx;
  g.cy = k.cy;
  g.width = k.width;
  g.height = k.height;
  return g;
}

// One box face, clipped and projected.
struct RasterFace {
  std::vector<Eigen::Vector2d> polygon;  // pixels, convex
  Eigen::Vector3d plane_n;               // in view, with inv_z = (n . (xn, yn, 1)) / plane_d
  double plane_d = 0.0;
  float shade = 0.0f;
  double v_min = 0.0, v_max = 0.0;
};

// A tag prepared for drawing.
struct RasterTag {
  const SceneTag* tag = nullptr;
  Eigen::Matrix3d pixel_to_tag;  // homography pixel -> tag plane (metres)
  Eigen::Vector3d plane_n;       // in view
  double plane_d = 0.0;
  double half_sheet = 0.0;  // metres: half of the sheet (tag plus one-cell margin)
  float black = 0.0f, white = 0.0f;
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // pixel bounding box, inclusive
};

std::vector<Eigen::Vector3d> ClipNear(const std::vector<Eigen::Vector3d>& poly) {
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % n];
    const bool a_in = a.z() >= kNearZ;
    const bool b_in = b.z() >= kNearZ;
    if (a_in) out.push_back(a);
    if (a_in != b_in) {
      const double s = (kNearZ - a.z()) / (b.z() - a.z());
      out.push_back(a + s * (b - a));
    }
  }
  return out;
}

std::vector<RasterFace> PrepareFaces(const Scene& scene, const ViewGeometry& g) {
  std::vector<RasterFace> faces;
  static constexpr int kFaceAxis[6] = {0, 0, 1, 1, 2, 2};
  static constexpr double kFaceSign[6] = {1, -1, 1, -1, 1, -1};
  for (const SceneBox& box : scene.boxes) {
    const Eigen::Matrix3d r = box.plant_from_box.RotationMatrix();
    const Eigen::Vector3d& t = box.plant_from_box.translation;
    for (int f = 0; f < 6; ++f) {
      const int a = kFaceAxis[f];
      const int b = (a + 1) % 3;
      const int c = (a + 2) % 3;
      Eigen::Vector3d n_box = Eigen::Vector3d::Zero();
      n_box[a] = kFaceSign[f];
      const Eigen::Vector3d n_plant = r * n_box;
      const Eigen::Vector3d face_centre = t + r * (n_box * box.half_size[a]);
      if (n_plant.dot(g.centre - face_centre) <= 0.0) continue;  // back face
      std::vector<Eigen::Vector3d> poly;
      static constexpr double kCorner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& s : kCorner) {
        Eigen::Vector3d x_box = n_box * box.half_size[a];
        x_box[b] = s[0] * box.half_size[b];
        x_box[c] = s[1] * box.half_size[c];
        poly.push_back(g.view_from_plant_r * (t + r * x_box - g.centre));
      }
      poly = ClipNear(poly);
      if (poly.size() < 3) continue;
      RasterFace face;
      face.plane_n = g.view_from_plant_r * n_plant;
      face.plane_d = face.plane_n.dot(poly[0]);
      if (std::abs(face.plane_d) < 1e-12) continue;  // seen edge-on
      face.v_min = std::numeric_limits<double>::infinity();
      face.v_max = -face.v_min;
      for (const Eigen::Vector3d& x : poly) {
        const Eigen::Vector2d p(g.fx * x.x() / x.z() + g.cx, g.fy * x.y() / x.z() + g.cy);
        face.polygon.push_back(p);
        face.v_min = std::min(face.v_min, p.y());
        face.v_max = std::max(face.v_max, p.y());
      }
      if (face.v_max < 0.0 || face.v_min > g.height - 1) continue;
      face.shade = box.albedo * Light(n_plant);
      faces.push_back(std::move(face));
    }
  }
  return faces;
}

std::vector<RasterTag> PrepareTags(const Scene& scene, const ViewGeometry& g) {
  std::vector<RasterTag> tags;
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  k(0, 0) = g.fx;
  k(1, 1) = g.fy;
  k(0, 2) = g.cx;
  k(1, 2) = g.cy;
  for (const SceneTag& tag : scene.tags) {
    const Eigen::Matrix3d view_from_tag_r = g.view_from_plant_r * tag.plant_from_tag.RotationMatrix();
    const Eigen::Vector3d t = g.view_from_plant_r * (tag.plant_from_tag.translation - g.centre);
    const Eigen::Vector3d n = view_from_tag_r.col(2);
    if (n.dot(-t) <= 0.0) continue;  // seen from behind or edge-on
    RasterTag rt;
    rt.tag = &tag;
    rt.half_sheet = 0.5 * tag.outer_edge + tag.cell;
    bool in_front = true;
    double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, v_lo = u_lo, v_hi = -u_lo;
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) {
        const Eigen::Vector3d x =
            view_from_tag_r * Eigen::Vector3d(sx * rt.half_sheet, sy * rt.half_sheet, 0.0) + t;
        if (x.z() < kNearZ) in_front = false;
        const double u = g.fx * x.x() / x.z() + g.cx;
        const double v = g.fy * x.y() / x.z() + g.cy;
        u_lo = std::min(u_lo, u);
        u_hi = std::max(u_hi, u);
        v_lo = std::min(v_lo, v);
        v_hi = std::max(v_hi, v);
      }
    }
    if (!in_front) continue;
    rt.u0 = static_cast<int>(std::max(0.0, std::floor(u_lo)));
    rt.u1 = static_cast<int>(std::min(static_cast<double>(g.width - 1), std::ceil(u_hi)));
    rt.v0 = static_cast<int>(std::max(0.0, std::floor(v_lo)));
    rt.v1 = static_cast<int>(std::min(static_cast<double>(g.height - 1), std::ceil(v_hi)));
    if (rt.u0 > rt.u1 || rt.v0 > rt.v1) continue;
    Eigen::Matrix3d tag_to_pixel;
    tag_to_pixel.col(0) = k * view_from_tag_r.col(0);
    tag_to_pixel.col(1) = k * view_from_tag_r.col(1);
    tag_to_pixel.col(2) = k * t;
    rt.pixel_to_tag = tag_to_pixel.inverse();
    rt.plane_n = n;
    rt.plane_d = n.dot(t);
    const float light = Light(tag.plant_from_tag.RotationMatrix().col(2));
    rt.black = kTagBlack * light;
    rt.white = kTagWhite * light;
    tags.push_back(rt);
  }
  return tags;
}

// Ray casting of the hall box from inside: per axis, the ray's rate of approach
// to the wall it heads for, s_i = d_i / (wall_i - c_i) > 0; the first wall hit is
// the largest s_i, at depth t = 1 / s (view z, since d has view z = 1).
struct HallCaster {
  double c[3];
  double inv_hi[3];  // 1 / (hi_i - c_i)
  double inv_lo[3];  // 1 / (0 - c_i)
  const Hall* hall;
  explicit HallCaster(const Hall& h, const Eigen::Vector3d& centre) : hall(&h) {
    const double hi[3] = {h.length, h.width, h.height};
    for (int i = 0; i < 3; ++i) {
      c[i] = centre[i];
      inv_hi[i] = 1.0 / (hi[i] - c[i]);
      inv_lo[i] = 1.0 / (0.0 - c[i]);
    }
  }
};

// Texture of a hall surface: axis 0/1 walls, 2 floor/ceiling; `high` the far wall.
float HallTexture(int axis, bool high, double px, double py, double pz) {
  if (axis == 2) {
    if (!high) {  // floor: 1 m slabs
      const std::uint32_t h =
          HashCell(static_cast<std::int64_t>(std::floor(px)), static_cast<std::int64_t>(std::floor(py)), 11u);
      return 92.0f + static_cast<float>(h % 41u);
    }
    const std::uint32_t h = HashCell(static_cast<std::int64_t>(std::floor(px * 0.5)),
                                     static_cast<std::int64_t>(std::floor(py * 0.5)), 13u);
    return 196.0f + static_cast<float>(h % 17u);
  }
  // Walls: 2 m x 1 m panels.
  const double along = axis == 0 ? py : px;
  const std::uint32_t h =
      HashCell(static_cast<std::int64_t>(std::floor(along * 0.5)) + (high ? 100000 : 0) + axis * 200000,
               static_cast<std::int64_t>(std::floor(pz)), 17u);
  return 148.0f + static_cast<float>(h % 43u);
}

void DrawHallRow(const Hall& hall, const ViewGeometry& g, int v, float* shade, float* depth) {
  const HallCaster hc(hall, g.centre);
  const Eigen::Vector3d row = g.d0 + static_cast<double>(v) * g.dv;
  const double du[3] = {g.du.x(), g.du.y(), g.du.z()};
  // Cache of the last texture cell: neighbouring pixels mostly share it.
  std::int64_t last_key[3] = {std::numeric_limits<std::int64_t>::min(), 0, 0};
  float last_value = 0.0f;
  for (int u = 0; u < g.width; ++u) {
    const double x = static_cast<double>(u);
    const double d[3] = {row.x() + x * du[0], row.y() + x * du[1], row.z() + x * du[2]};
    double best = 0.0;
    int axis = 2;
    bool high = false;
    for (int i = 0; i < 3; ++i) {
      const bool up = d[i] > 0.0;
      const double si = d[i] * (up ? hc.inv_hi[i] : hc.inv_lo[i]);
      if (si > best) best = si, axis = i, high = up;
    }
    const double t = 1.0 / best;
    depth[u] = static_cast<float>(t);
    const double px = hc.c[0] + t * d[0];
    const double py = hc.c[1] + t * d[1];
    const double pz = hc.c[2] + t * d[2];
    // The texture cell: 1 m on the floor and walls' height, 2 m elsewhere.
    const std::int64_t k0 = axis * 2 + (high ? 1 : 0);
    const std::int64_t k1 = static_cast<std::int64_t>(std::floor(axis == 0 ? py : px));
    const std::int64_t k2 = static_cast<std::int64_t>(std::floor(axis == 2 ? py : pz));
    if (k0 != last_key[0] || k1 != last_key[1] || k2 != last_key[2]) {
      last_value = HallTexture(axis, high, px, py, pz);
      last_key[0] = k0;
      last_key[1] = k1;
      last_key[2] = k2;
    }
    shade[u] = last_value;
  }
}

void DrawFaceRow(const RasterFace& face, const ViewGeometry& g, int v, float* shade, float* depth) {
  const double y = static_cast<double>(v);
  if (y < face.v_min || y > face.v_max) return;
  double x_lo = std::numeric_limits<double>::infinity();
  double x_hi = -x_lo;
  const std::size_t n = face.polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = face.polygon[i];
    const Eigen::Vector2d& b = face.polygon[(i + 1) % n];
    if ((a.y() <= y && y < b.y()) || (b.y() <= y && y < a.y())) {
      const double x = a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
    }
  }
  if (!(x_lo <= x_hi)) return;
  const int u0 = static_cast<int>(std::max(0.0, std::ceil(x_lo)));
  const int u1 = static_cast<int>(std::min(static_cast<double>(g.width), std::ceil(x_hi))) - 1;
  const double yn = (y - g.cy) / g.fy;
  const double base = face.plane_n.y() * yn + face.plane_n.z();
  const double slope = face.plane_n.x() / g.fx;
  for (int u = u0; u <= u1; ++u) {
    const double inv_z = (base + slope * (static_cast<double>(u) - g.cx)) / face.plane_d;
    if (!(inv_z > 0.0)) continue;
    const float z = static_cast<float>(1.0 / inv_z);
    if (z < depth[u]) {
      depth[u] = z;
      shade[u] = face.shade;
    }
  }
}

// Value of a sheet point (x, y) in the tag frame: -1 outside the sheet, else the grey.
struct TagSampler {
  const RasterTag& rt;
  // Cell code of a tag-plane point: -1 outside the sheet, else row * stride + col.
  int Code(double x, double y) const {
    const double hs = rt.half_sheet;
    if (!(x >= -hs && x < hs && y > -hs && y <= hs)) return -1;
    const int stride = rt.tag->total_width + 2;
    const int col = std::min(stride - 1, static_cast<int>((x + hs) / rt.tag->cell));
    const int row = std::min(stride - 1, static_cast<int>((hs - y) / rt.tag->cell));
    return row * stride + col;
  }
  float Value(int code, float background) const {
    if (code < 0) return background;
    const int stride = rt.tag->total_width + 2;
    const int row = code / stride - 1;
    const int col = code % stride - 1;
    if (row < 0 || col < 0 || row >= rt.tag->total_width || col >= rt.tag->total_width) return rt.white;
    return rt.tag->bitmap.at<unsigned char>(row, col) > 127 ? rt.white : rt.black;
  }
  Eigen::Vector2d Map(double u, double v) const {
    const Eigen::Vector3d h = rt.pixel_to_tag * Eigen::Vector3d(u, v, 1.0);
    return h.head<2>() / h.z();
  }
};

void DrawTagRow(const RasterTag& rt, const ViewGeometry& g, int v, int n_sub, float* shade, const float* depth) {
  if (v < rt.v0 || v > rt.v1) return;
  const TagSampler sampler{rt};
  const double hs = rt.half_sheet;
  const double y = static_cast<double>(v);
  const double yn = (y - g.cy) / g.fy;
  for (int u = rt.u0; u <= rt.u1; ++u) {
    const double x = static_cast<double>(u);
    const double inv_z = (rt.plane_n.x() * (x - g.cx) / g.fx + rt.plane_n.y() * yn + rt.plane_n.z()) / rt.plane_d;
    if (!(inv_z > 0.0)) continue;
    const double z = 1.0 / inv_z;
    if (z > depth[u] * 1.002 + 0.003) continue;  // hidden behind something nearer
    int codes[4];
    Eigen::Vector2d corners[4];
    int k = 0;
    for (const double dy : {-0.5, 0.5}) {
      for (const double dx : {-0.5, 0.5}) {
        corners[k] = sampler.Map(x + dx, y + dy);
        codes[k] = sampler.Code(corners[k].x(), corners[k].y());
        ++k;
      }
    }
    const float background = shade[u];
    if (codes[0] >= 0 && codes[0] == codes[1] && codes[0] == codes[2] && codes[0] == codes[3]) {
      shade[u] = sampler.Value(codes[0], background);
      continue;
    }
    // The pixel's footprint is convex: all corners beyond one sheet edge -> outside.
    bool outside = false;
    for (int axis = 0; axis < 2 && !outside; ++axis) {
      bool all_lo = true, all_hi = true;
      for (const auto& c : corners) {
        all_lo = all_lo && c[axis] < -hs;
        all_hi = all_hi && c[axis] > hs;
      }
      outside = all_lo || all_hi;
    }
    if (outside) continue;
    float sum = 0.0f;
    for (int j = 0; j < n_sub; ++j) {
      const double vs = y - 0.5 + (j + 0.5) / n_sub;
      for (int i = 0; i < n_sub; ++i) {
        const double us = x - 0.5 + (i + 0.5) / n_sub;
        const Eigen::Vector2d p = sampler.Map(us, vs);
        sum += sampler.Value(sampler.Code(p.x(), p.y()), background);
      }
    }
    shade[u] = sum / static_cast<float>(n_sub * n_sub);
  }
}

// A box blur along `motion` (pixels, start to end of the exposure): the kernel is
// the segment sampled finely, each sample splatted bilinearly, normalised.
void ApplyMotionBlur(cv::Mat1f& image, const Eigen::Vector2d& motion) {
  const int half = static_cast<int>(std::ceil(0.5 * std::max(std::abs(motion.x()), std::abs(motion.y())))) + 1;
  cv::Mat1f kernel(2 * half + 1, 2 * half + 1, 0.0f);
  const int samples = std::max(8, static_cast<int>(std::ceil(16.0 * motion.norm())));
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector2d p = Eigen::Vector2d::Constant(half) + ((i + 0.5) / samples - 0.5) * motion;
    const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
    const double fx = p.x() - x0, fy = p.y() - y0;
    kernel(y0, x0) += static_cast<float>((1 - fx) * (1 - fy));
    kernel(y0, x0 + 1) += static_cast<float>(fx * (1 - fy));
    kernel(y0 + 1, x0) += static_cast<float>((1 - fx) * fy);
    kernel(y0 + 1, x0 + 1) += static_cast<float>(fx * fy);
  }
  kernel /= static_cast<float>(cv::sum(kernel)[0]);
  cv::filter2D(image, image, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
}

}  // namespace

Status CheckImagingModel(const ImagingModel& m) {
  auto bad = [](const std::string& field, const std::string& expected) {
    return MakeError(ErrorCode::kInvalidArgument, "simulation.imaging." + field + ": expected " + expected);
  };
  if (m.width < 16 || m.width > 8192 || m.height < 16 || m.height > 8192) {
    return bad("width/height", "16..8192 pixels");
  }
  if (!(m.hfov_wide_deg > 0.0 && m.hfov_wide_deg < 170.0)) return bad("hfov_wide_deg", "0 < hfov < 170 degrees");
  if (!(m.hfov_tele_deg > 0.0 && m.hfov_tele_deg <= m.hfov_wide_deg)) {
    return bad("hfov_tele_deg", "0 < hfov_tele <= hfov_wide degrees");
  }
  if (!(m.defocus_blur_px >= 0.0 && m.defocus_blur_px <= 20.0)) return bad("defocus_blur_px", "0..20 pixels");
  if (!(m.noise_sigma >= 0.0 && m.noise_sigma <= 50.0)) return bad("noise_sigma", "0..50 grey levels");
  if (!(m.exposure_variation >= 0.0 && m.exposure_variation < 0.5)) return bad("exposure_variation", "0 <= e < 0.5");
  if (m.jpeg_quality < 1 || m.jpeg_quality > 100) return bad("jpeg_quality", "1..100");
  if (Result<CameraResponse> r = ParseCameraResponse(m.response); !r.ok()) return bad("response", r.error().message);
  if (!(m.exposure >= 0.05 && m.exposure <= 20.0)) return bad("exposure", "0.05..20 (a gain on the scene's light)");
  if (!(m.contrast > 0.0 && m.contrast <= 1.0)) return bad("contrast", "0 < contrast <= 1");
  if (!(m.exposure_time_s >= 0.0 && m.exposure_time_s <= 1.0)) return bad("exposure_time_s", "0..1 seconds");
  if (!(m.autofocus_time_s >= 0.0 && m.autofocus_time_s <= 10.0)) return bad("autofocus_time_s", "0..10 seconds");
  return Status::Ok();
}

Status RendererOptions::Check() const {
  if (supersampling < 1 || supersampling > 16) {
    return MakeError(ErrorCode::kInvalidArgument, "renderer: supersampling must be 1..16 per axis");
  }
  return Status::Ok();
}

namespace {

// The sensor's part of the imaging chain on the blurred linear light: the
// frame's exposure gain (seeded by frame_key), the lighting contrast, clipping
// at full scale and the camera response (encode_lut; empty: linear), then
// sensor noise on the encoded value, to 8 bits.
void Expose(const cv::Mat1f& blurred, const ImagingModel& imaging, const std::vector<float>& encode_lut,
            std::uint64_t frame_key, cv::Mat1b& out) {
  std::mt19937_64 frame_rng(frame_key);
  std::uniform_real_distribution<double> gain_dist(1.0 - imaging.exposure_variation, 1.0 + imaging.exposure_variation);
  const float gain = static_cast<float>(gain_dist(frame_rng) * imaging.exposure);
  const auto contrast = static_cast<float>(imaging.contrast);
  const auto veil = static_cast<float>((1.0 - imaging.contrast) * 127.5);
  const bool encode = !encode_lut.empty();
  const float* lut = encode_lut.data();
  const auto lut_last = static_cast<float>(encode_lut.size() > 0 ? encode_lut.size() - 2 : 0);
  // Irwin-Hall: the sum of four U(0, 1) (here four 16-bit uniforms of one
  // 64-bit draw) has mean 2 and variance 1/3.
  const float noise_scale = static_cast<float>(imaging.noise_sigma * std::sqrt(3.0)) / 65536.0f;
  cv::parallel_for_(
      cv::Range(0, blurred.rows),
      [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
          std::uint64_t state = SplitMix64(frame_key ^ (static_cast<std::uint64_t>(v) * 0x9e3779b97f4a7c15ull));
          const float* in = blurred.ptr<float>(v);
          unsigned char* o = out.ptr<unsigned char>(v);
          for (int u = 0; u < blurred.cols; ++u) {
            state = SplitMix64(state);
            const float sum = static_cast<float>(state & 0xffffu) + static_cast<float>((state >> 16) & 0xffffu) +
                              static_cast<float>((state >> 32) & 0xffffu) + static_cast<float>(state >> 48);
            const float noise = (sum - 2.0f * 65536.0f) * noise_scale;
            float light = gain * (contrast * in[u] + veil);
            if (encode) {
              // Clipped at full scale, then the response (linear interpolation in the table).
              const float x = std::clamp(light * kEncodeSteps, 0.0f, lut_last);
              const auto i = static_cast<std::size_t>(x);
              light = lut[i] + (x - static_cast<float>(i)) * (lut[i + 1] - lut[i]);
            }
            o[u] = cv::saturate_cast<unsigned char>(light + noise);
          }
        }
      },
      16);
}

// No corner of the tag's outer square in the image: it is in the frame only if
// it covers the image centre (a tag larger than the view). Edge-crossing cases
// without a corner inside are left out (rare: a thin sliver at the border).
bool CoversImageCentre(const Eigen::Vector2d (&outer)[4], int width, int height) {
  const Eigen::Vector2d c(0.5 * (width - 1), 0.5 * (height - 1));
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d e = outer[(i + 1) % 4] - outer[i];
    const Eigen::Vector2d w = c - outer[i];
    const int s_i = e.x() * w.y() - e.y() * w.x() > 0.0 ? 1 : -1;
    if (sign == 0) sign = s_i;
    if (s_i != sign) return false;
  }
  return true;
}

// How many points of a grid x grid lattice over the tag's outer square no box hides from
// the camera centre (a point counts as hidden by a box 3 mm or more before it).
int VisibleGridPoints(const SceneTag& tag, const Eigen::Vector3d& camera_centre, const std::vector<SceneBox>& boxes,
                      int grid) {
  const double ho = 0.5 * tag.outer_edge;
  int visible = 0;
  for (int j = 0; j < grid; ++j) {
    for (int i = 0; i < grid; ++i) {
      const Eigen::Vector3d x_in_tag((2.0 * i / (grid - 1) - 1.0) * ho, (2.0 * j / (grid - 1) - 1.0) * ho, 0.0);
      const Eigen::Vector3d d = tag.plant_from_tag * x_in_tag - camera_centre;
      const double t_tag = 1.0 - 0.003 / d.norm();
      bool blocked = false;
      for (const SceneBox& box : boxes) {
        if (IntersectBox(box, camera_centre, d) < t_tag) {
          blocked = true;
          break;
        }
      }
      if (!blocked) ++visible;
    }
  }
  return visible;
}

}  // namespace

SceneRenderer::SceneRenderer(Scene scene, const ImagingModel& imaging, unsigned seed, RendererOptions options)
    : scene_(std::move(scene)), imaging_(imaging), seed_(seed), options_(options) {
  PS_CHECK(CheckImagingModel(imaging_).ok(), "imaging model must pass CheckImagingModel()");
  PS_CHECK(options_.Check().ok(), "renderer options must pass Check()");
  const CameraResponse response = ParseCameraResponse(imaging_.response).value();
  if (response.kind != CameraResponse::Kind::kLinear) {
    encode_lut_.resize(255 * kEncodeSteps + 2);
    for (size_t i = 0; i < encode_lut_.size(); ++i) {
      encode_lut_[i] = static_cast<float>(255.0 * response.Encode(static_cast<double>(i) / (255.0 * kEncodeSteps)));
    }
  }
}

cv::Mat SceneRenderer::Render(const RenderView& view) const {
  const ViewGeometry g = MakeView(view);
  const std::vector<RasterFace> faces = PrepareFaces(scene_, g);
  const std::vector<RasterTag> tags = PrepareTags(scene_, g);
  // Work buffers kept per thread across frames: fresh 8 MB buffers every frame
  // cost more in page faults than the drawing (measured with perf).
  // (References, since the parallel workers must see this thread's buffers.)
  thread_local cv::Mat1f tl_shade;
  thread_local cv::Mat1f tl_depth;
  thread_local cv::Mat1f tl_blurred;
  thread_local cv::Mat1b tl_out;
  cv::Mat1f& shade = tl_shade;
  cv::Mat1f& depth = tl_depth;
  cv::Mat1f& blurred = tl_blurred;
  cv::Mat1b& out = tl_out;
  shade.create(g.height, g.width);
  depth.create(g.height, g.width);
  out.create(g.height, g.width);
  const int n_sub = options_.supersampling;
  cv::parallel_for_(
      cv::Range(0, g.height),
      [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
          float* s = shade.ptr<float>(v);
          float* d = depth.ptr<float>(v);
          DrawHallRow(scene_.hall, g, v, s, d);
          for (const RasterFace& f : faces) DrawFaceRow(f, g, v, s, d);
          for (const RasterTag& t : tags) DrawTagRow(t, g, v, n_sub, s, d);
        }
      },
      16);

  if (!options_.imaging) {
    cv::Mat ideal;
    shade.convertTo(ideal, CV_8U);
    return ideal;
  }
  if (imaging_.defocus_blur_px > 0.0) {
    cv::GaussianBlur(shade, blurred, cv::Size(0, 0), imaging_.defocus_blur_px, imaging_.defocus_blur_px,
                     cv::BORDER_REFLECT);
  } else {
    shade.copyTo(blurred);
  }
  if (view.motion_blur_px.norm() >= kMinMotionBlurPx) ApplyMotionBlur(blurred, view.motion_blur_px);
  const std::uint64_t frame_key = SplitMix64(SplitMix64(seed_) ^ SplitMix64(view.frame_index + 0x51ull));
  Expose(blurred, imaging_, encode_lut_, frame_key, out);
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", out, jpeg, {cv::IMWRITE_JPEG_QUALITY, imaging_.jpeg_quality});
  return cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE);
}

std::vector<TagTruth> SceneRenderer::Truth(const RenderView& view) const {
  const ViewGeometry g = MakeView(view);
  std::vector<TagTruth> truths;
  for (const SceneTag& tag : scene_.tags) {
    const Eigen::Matrix3d plant_from_tag_r = tag.plant_from_tag.RotationMatrix();
    const Eigen::Vector3d& tag_centre = tag.plant_from_tag.translation;
    if (plant_from_tag_r.col(2).dot(g.centre - tag_centre) <= 0.0) continue;  // seen from behind
    auto project = [&](const Eigen::Vector3d& x_in_tag, Eigen::Vector2d* pixel) {
      const Eigen::Vector3d x = g.view_from_plant_r * (tag.plant_from_tag * x_in_tag - g.centre);
      if (x.z() < kNearZ) return false;
      *pixel = {g.fx * x.x() / x.z() + g.cx, g.fy * x.y() / x.z() + g.cy};
      return true;
    };
    TagTruth truth;
    truth.tag_id = tag.tag_id;
    truth.is_landmark = tag.is_landmark;
    truth.owner = tag.owner;
    truth.distance_m = (tag_centre - g.centre).norm();
    bool ok = project(Eigen::Vector3d::Zero(), &truth.centre);
    const auto quad = tag.QuadCornersInTag();
    for (int i = 0; i < 4; ++i) ok = ok && project(quad[i], &truth.corners[i]);
    bool in_image = ok;
    bool touches_image = false;
    const double ho = 0.5 * tag.outer_edge;
    static constexpr double kCycle[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    Eigen::Vector2d outer[4];
    for (int i = 0; i < 4; ++i) {
      ok = ok && project(Eigen::Vector3d(kCycle[i][0] * ho, kCycle[i][1] * ho, 0.0), &outer[i]);
      const Eigen::Vector2d& p = outer[i];
      const bool inside = ok && p.x() >= 0.0 && p.x() <= g.width - 1 && p.y() >= 0.0 && p.y() <= g.height - 1;
      in_image = in_image && inside;
      touches_image = touches_image || inside;
    }
    if (!ok) continue;
    if (!touches_image && !CoversImageCentre(outer, g.width, g.height)) continue;
    truth.min_edge_px = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 4; ++i) {
      truth.min_edge_px = std::min(truth.min_edge_px, (truth.corners[(i + 1) % 4] - truth.corners[i]).norm());
    }
    constexpr int kGrid = 7;
    const int visible = VisibleGridPoints(tag, g.centre, scene_.boxes, kGrid);
    truth.visible_fraction = static_cast<double>(visible) / (kGrid * kGrid);
    if (visible == 0) continue;
    truth.occluded = visible < kGrid * kGrid;
    truth.in_image = in_image;
    truth.fully_visible = in_image && !truth.occluded;
    truths.push_back(std::move(truth));
  }
  return truths;
}

}  // namespace plantshadow
