// The virtual camera's image: a pinhole rendering of the Scene at the TRUE view,
// then the imaging chain of a real MJPEG camera.
//
// Contract.
//   x_in_view = view_from_plant * x_in_plant,  view_from_plant = (plant_from_camera * camera_from_view)^-1
//   pixel = (fx x/z + cx, fy y/z + cy)   (geometry/bearing.h: image x right, y down,
//                                         pixel centres at integers, cx = (W - 1) / 2)
// with camera_from_view the TRUE optical frame (mechanics.h), no lens distortion
// (intrinsics must have k1 = k2 = 0). Per pixel centre:
//   1. hall (floor, walls, ceiling) by ray casting, one depth per pixel (view z);
//   2. facility and column boxes rasterised as convex faces into that z-buffer
//      (exact per-face 1/z plane, back faces culled, clipped at z = 1 cm);
//   3. every tag facing the camera: each pixel of its bounding box is inverse-mapped
//      through the tag-plane homography; pixels whose footprint falls in one cell take
//      that cell's value, the others are supersampled n x n (RendererOptions), so edges
//      are anti-aliased and corners sub-pixel true. Depth-tested against the z-buffer
//      (tolerance 3 mm + 0.2 % of depth, so a mark lying on its facility's top wins).
//   4. imaging (RendererOptions::imaging), on the scene's LINEAR light (grey levels
//      0..255 = 0..1 of full scale): Gaussian defocus blur (sigma =
//      ImagingModel::defocus_blur_px, constant over zoom); the motion blur of
//      RenderView::motion_blur_px (a box along that vector, for a frame exposed
//      while the head moves); the lighting contrast c (light' = c light + (1 - c) 127.5);
//      exposure x a per-frame gain drawn uniformly from 1 +- exposure_variation,
//      clipped at full scale (over-exposure); the camera response (srgb, gamma or
//      linear; vision/camera_response.h) to 8 bits; sensor noise on the encoded
//      levels (sigma noise_sigma grey levels; an Irwin-Hall sum of four uniforms per
//      pixel, close to Gaussian); then JPEG at jpeg_quality (cv::imencode /
//      imdecode) as the MJPEG stream gives it. With response linear, contrast 1,
//      exposure 1 and no motion this is the earlier linear camera, bit for bit.
// The image is 8-bit grey (one channel; Frame allows it). Everything random is
// seeded by (seed, frame_index): the same pair gives the same image, bit for bit,
// whatever the thread count.
//
// Truth(view): for every tag facing the camera, in front of it, with a corner of the
// printed tag inside the image (or covering the image centre) and not wholly hidden, the quad's
// pixel corners in libapriltag's order — corner i is the tag-frame point
//   (-h,-h), (+h,-h), (+h,+h), (-h,+h),  h = QuadEdge / 2
// (bottom-left, bottom-right, top-right, top-left of the printed tag; libapriltag's
// H maps the ideal square (+-1, +-1), with the ideal y pointing down the printed
// tag, and p[i] = H(-1, 1), H(1, 1), H(1, -1), H(-1, -1)) — and the centre (the tag
// origin's projection), whether the whole printed tag is inside the image, and
// whether any of a 7 x 7 grid of points on it is hidden behind a box.
// Speed: a 1920 x 1080 paper-line frame costs about 30 ms of CPU over all threads
// (bench/sim_benchmark.cc; work buffers are kept per calling thread across frames).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "plantshadow/camera/sim/scene.h"
#include "plantshadow/core/error.h"
#include "plantshadow/geometry/bearing.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

// Also checks the new fields: response parses (vision/camera_response.h),
// exposure 0.05..20, contrast (0, 1], exposure_time_s 0..1, autofocus_time_s 0..10.
Status CheckImagingModel(const ImagingModel& imaging);

struct RendererOptions {
  int supersampling = 4;  // n x n subsamples for tag pixels that straddle cell edges
  bool imaging = true;    // blur, gain, noise and JPEG; false gives the ideal image
  Status Check() const;
};

struct RenderView {
  Rigid3d plant_from_camera;
  Eigen::Matrix3d camera_from_view = Eigen::Matrix3d::Identity();  // the TRUE optical frame
  Intrinsics intrinsics;
  std::uint64_t frame_index = 0;
  // Image motion during the exposure (pixels, start to end); zero for a still camera.
  Eigen::Vector2d motion_blur_px = Eigen::Vector2d::Zero();
};

struct TagTruth {
  int tag_id = -1;
  bool is_landmark = false;
  std::string owner;  // landmark or facility id
  std::array<Eigen::Vector2d, 4> corners;  // detected quad, libapriltag order (above)
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double min_edge_px = 0.0;     // shortest quad edge in pixels
  double distance_m = 0.0;      // camera centre to tag centre
  bool in_image = false;        // the whole printed tag lies inside [0, W-1] x [0, H-1]
  bool occluded = false;        // some of it is hidden behind a facility or column
  double visible_fraction = 0;  // of the 7 x 7 sample grid
  bool fully_visible = false;   // in_image && !occluded
};

class SceneRenderer {
 public:
  // Preconditions: CheckImagingModel(imaging) and options.Check() pass.
  SceneRenderer(Scene scene, const ImagingModel& imaging, unsigned seed, RendererOptions options = {});

  cv::Mat Render(const RenderView& view) const;  // CV_8UC1, intrinsics' width x height
  std::vector<TagTruth> Truth(const RenderView& view) const;

  const Scene& scene() const { return scene_; }
  const ImagingModel& imaging() const { return imaging_; }

 private:
  Scene scene_;
  ImagingModel imaging_;
  unsigned seed_;
  RendererOptions options_;
  std::vector<float> encode_lut_;  // linear 0..255 in kEncodeSteps per level -> encoded 0..255
};

}  // namespace plantshadow
