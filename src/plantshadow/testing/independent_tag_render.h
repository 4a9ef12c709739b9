// Tests and benchmarks only: a tag renderer written apart from the project's
// (camera/sim/renderer.cc, vision/synthetic_tag.cc), to check the detector on
// images it did not render itself. It shares no code with them: the tag bitmap
// is libapriltag's own (apriltag_to_image), the geometry an exact pinhole.
//
// Model, per frame (one tag on a uniform background):
//   1. scene radiance in LINEAR light: a tag (libapriltag's bitmap, black ink
//      and white paper, with a one-cell paper margin) on a plane at
//      camera_from_tag; pixel = (f x / z + cx, f y / z + cy), pixel centres at
//      integers (pixel (0, 0) covers [-0.5, 0.5)^2). Each pixel is the mean of
//      n x n ray-plane intersections at its sub-pixel centres (coverage of the
//      cell polygons), so edges are placed to about 1 / (2 n) px;
//   2. optics in linear light: a Gaussian blur (sigma px), then a motion blur
//      (a box of length L px along a direction, the end taps weighted 1/2);
//   3. exposure: radiance x exposure, clipped to 1 (over-exposure clips whites);
//   4. sensor noise in linear light: sigma^2 = read^2 + shot^2 * value;
//   5. camera response: linear, gamma 1/2.2, or sRGB (IEC 61966-2-1 piecewise
//      curve), to 8 bits; then JPEG (cv::imencode / imdecode) at a quality.
// Truth: the detected quad's corners (width_at_border cells across) projected
// analytically, in libapriltag's order p[k] = H(a_k, b_k) with (a, b) =
// (-1, 1), (1, 1), (1, -1), (-1, -1) and b down the bitmap's rows.
#pragma once

#include <apriltag/apriltag.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace plantshadow::independent {

enum class Response { kLinear, kGamma22, kSrgb };

inline double EncodeResponse(Response r, double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  switch (r) {
    case Response::kLinear:
      return linear;
    case Response::kGamma22:
      return std::pow(linear, 1.0 / 2.2);
    case Response::kSrgb:
      return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
  }
  return linear;
}

inline double DecodeResponse(Response r, double encoded) {
  encoded = std::clamp(encoded, 0.0, 1.0);
  switch (r) {
    case Response::kLinear:
      return encoded;
    case Response::kGamma22:
      return std::pow(encoded, 2.2);
    case Response::kSrgb:
      return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
  }
  return encoded;
}

struct Pinhole {
  int width = 640;
  int height = 480;
  double f = 800.0;
  double cx = 319.5;
  double cy = 239.5;
};

struct Lighting {
  double background = 0.30;  // linear reflectances x illumination, before exposure
  double paper = 0.80;
  double ink = 0.04;
  double exposure = 1.0;  // > 1 / paper clips the white cells
};

struct Imaging {
  double blur_sigma_px = 0.0;
  double motion_px = 0.0;  // length of a linear motion blur
  double motion_angle = 0.0;
  double read_noise = 0.002;  // linear units (1 = full scale)
  double shot_noise = 0.006;  // sigma = shot_noise * sqrt(value)
  Response response = Response::kLinear;
  int jpeg_quality = 90;  // 0: no JPEG
  int supersampling = 12;
};

struct TagPose {
  Eigen::Matrix3d camera_from_tag_r = Eigen::Matrix3d::Identity();  // tag x right, y down the bitmap, z into it
  Eigen::Vector3d tag_centre_in_camera = Eigen::Vector3d(0, 0, 2);
  double cell_m = 0.01;  // edge of one cell
};

struct Rendered {
  cv::Mat image;                          // CV_8UC1
  std::array<Eigen::Vector2d, 4> corners;  // the detected quad, libapriltag's order
};

// The bitmap libapriltag itself draws of code `id` (0 black, 255 white).
inline cv::Mat LibapriltagBitmap(apriltag_family_t* family, int id) {
  image_u8_t* im = apriltag_to_image(family, id);
  cv::Mat out(im->height, im->width, CV_8UC1);
  for (int r = 0; r < im->height; ++r) {
    for (int c = 0; c < im->width; ++c) out.at<unsigned char>(r, c) = im->buf[r * im->stride + c];
  }
  // Debian's libapriltag 3.3 exports no image_u8_destroy; its image_u8_create
  // allocates the struct and the buffer with calloc.
  free(im->buf);  // NOLINT(cppcoreguidelines-no-malloc)
  free(im);       // NOLINT(cppcoreguidelines-no-malloc)
  return out;
}

inline Rendered RenderTag(apriltag_family_t* family, int id, const TagPose& pose, const Pinhole& cam,
                          const Lighting& light, const Imaging& imaging, std::uint64_t seed) {
  const cv::Mat bitmap = LibapriltagBitmap(family, id);
  const int n = bitmap.rows;
  const double half_tag = 0.5 * n * pose.cell_m;  // the bitmap's outer edge
  const double half_paper = half_tag + pose.cell_m;
  const Eigen::Matrix3d& r = pose.camera_from_tag_r;
  const Eigen::Vector3d& t = pose.tag_centre_in_camera;
  const Eigen::Vector3d normal = r.col(2);
  auto project = [&](double x, double y) {
    const Eigen::Vector3d p = r * Eigen::Vector3d(x, y, 0) + t;
    return Eigen::Vector2d(cam.f * p.x() / p.z() + cam.cx, cam.f * p.y() / p.z() + cam.cy);
  };
  Rendered out;
  const double hq = 0.5 * static_cast<int>(family->width_at_border) * pose.cell_m;
  const double a[4] = {-1, 1, 1, -1}, b[4] = {1, 1, -1, -1};
  for (int k = 0; k < 4; ++k) out.corners[static_cast<size_t>(k)] = project(a[k] * hq, b[k] * hq);

  cv::Mat1f radiance(cam.height, cam.width, static_cast<float>(light.background));
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d p = project(a[k] * half_paper, b[k] * half_paper);
    u0 = std::min(u0, p.x()), u1 = std::max(u1, p.x()), v0 = std::min(v0, p.y()), v1 = std::max(v1, p.y());
  }
  const int s = imaging.supersampling;
  for (int v = std::max(0, static_cast<int>(v0) - 1); v <= std::min(cam.height - 1, static_cast<int>(v1) + 1); ++v) {
    for (int u = std::max(0, static_cast<int>(u0) - 1); u <= std::min(cam.width - 1, static_cast<int>(u1) + 1); ++u) {
      double sum = 0.0;
      for (int j = 0; j < s; ++j) {
        for (int i = 0; i < s; ++i) {
          const double x = u - 0.5 + (i + 0.5) / s, y = v - 0.5 + (j + 0.5) / s;
          const Eigen::Vector3d ray((x - cam.cx) / cam.f, (y - cam.cy) / cam.f, 1.0);
          const double depth = normal.dot(t) / normal.dot(ray);
          const Eigen::Vector3d q = r.transpose() * (depth * ray - t);  // in the tag plane
          double value = light.background;
          if (std::abs(q.x()) < half_tag && std::abs(q.y()) < half_tag) {
            const int c = std::min(n - 1, static_cast<int>((q.x() + half_tag) / pose.cell_m));
            const int rr = std::min(n - 1, static_cast<int>((q.y() + half_tag) / pose.cell_m));
            value = bitmap.at<unsigned char>(rr, c) > 127 ? light.paper : light.ink;
          } else if (std::abs(q.x()) < half_paper && std::abs(q.y()) < half_paper) {
            value = light.paper;
          }
          sum += value;
        }
      }
      radiance(v, u) = static_cast<float>(sum / (s * s));
    }
  }
  if (imaging.blur_sigma_px > 0) {
    cv::GaussianBlur(radiance, radiance, cv::Size(0, 0), imaging.blur_sigma_px, imaging.blur_sigma_px,
                     cv::BORDER_REPLICATE);
  }
  if (imaging.motion_px > 0) {
    // A box of length L: taps at integer offsets -L/2..L/2, the two ends halved.
    const int half = static_cast<int>(std::ceil(0.5 * imaging.motion_px));
    cv::Mat1f kernel(2 * half + 1, 2 * half + 1, 0.0f);
    const double c = std::cos(imaging.motion_angle), sn = std::sin(imaging.motion_angle);
    const int taps = 8 * half;
    for (int k = 0; k <= taps; ++k) {
      const double d = (static_cast<double>(k) / taps - 0.5) * imaging.motion_px;
      const double w = (k == 0 || k == taps) ? 0.5 : 1.0;
      const double x = half + d * c, y = half + d * sn;
      // Bilinear splat of the tap into the kernel.
      const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
      const double fx = x - x0, fy = y - y0;
      for (int dy = 0; dy < 2; ++dy) {
        for (int dx = 0; dx < 2; ++dx) {
          const int xx = std::min(2 * half, x0 + dx), yy = std::min(2 * half, y0 + dy);
          kernel(yy, xx) += static_cast<float>(w * (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy));
        }
      }
    }
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(radiance, radiance, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  cv::Mat1b encoded(cam.height, cam.width);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const double value = std::min(1.0, radiance(v, u) * light.exposure);
      const double sigma = std::sqrt(imaging.read_noise * imaging.read_noise +
                                     imaging.shot_noise * imaging.shot_noise * std::max(0.0, value));
      const double noisy = value + sigma * unit(rng);
      encoded(v, u) = cv::saturate_cast<unsigned char>(std::lround(255.0 * EncodeResponse(imaging.response, noisy)));
    }
  }
  if (imaging.jpeg_quality > 0) {
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", encoded, jpeg, {cv::IMWRITE_JPEG_QUALITY, imaging.jpeg_quality});
    out.image = cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE);
  } else {
    out.image = encoded;
  }
  return out;
}

// A tag pose drawn for a benchmark: the quad about `quad_px` across, tilted up
// to `max_tilt` radians about a random in-plane axis, rolled freely, off-centre.
inline TagPose DrawPose(std::mt19937_64& rng, const Pinhole& cam, int width_at_border, double quad_px,
                        double max_tilt) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TagPose pose;
  pose.cell_m = 0.01;
  const double depth = cam.f * width_at_border * pose.cell_m / quad_px;
  const double axis_angle = M_PI * u(rng);
  const Eigen::Vector3d tilt_axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
  pose.camera_from_tag_r = (Eigen::AngleAxisd(max_tilt * std::abs(u(rng)), tilt_axis) *
                            Eigen::AngleAxisd(M_PI * u(rng), Eigen::Vector3d::UnitZ()))
                               .toRotationMatrix();
  pose.tag_centre_in_camera = Eigen::Vector3d(0.08 * depth * u(rng), 0.06 * depth * u(rng), depth);
  return pose;
}

}  // namespace plantshadow::independent
