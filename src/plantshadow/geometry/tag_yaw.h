// Marker yaw from the tag's homography (paper section 3.6, Eq. 13-19), and the
// general form that holds at any tilt and image position.
//
// Homography (Eq. 13-15): pixel ~ H (x_T, y_T, 1) for the tag's corners, with
// (x_T, y_T) in metres in the tag frame T (plant/plant.h: +x right, +y up of
// the printed tag, +z out of the printed face toward the reader; the face is
// z_T = 0). EstimateHomography is the DLT over >= 4 correspondences with
// Hartley normalisation of both point sets; the 2n x 9 system is solved by SVD
// and H scaled to h22 = 1 (the paper's normalisation; unit Frobenius norm if
// |h22| is tiny).
//
// libapriltag (checked against libapriltag 3.3.0 on a rendered tag): det->H maps
// the ideal square (+-1, +-1) to pixels with ideal +y pointing DOWN the printed
// tag (ideal (-1,-1) is the printed top-left corner); det->p[0..3] are the
// printed bottom-left, bottom-right, top-right, top-left corners, i.e. ideal
// (-1,+1), (+1,+1), (+1,-1), (-1,-1) and, in T, (-h,-h), (h,-h), (h,h), (-h,h)
// with h = quad edge / 2 (counter-clockwise in T and on the screen). So
//   H_T = det->H * diag(1/h, -1/h, 1)             (TagHomographyFromApriltag).
//
// Decomposition (Eq. 16-17): H_T = s K [r1 r2 t] with X_V = R X_T + t
// (view_from_marker). M = K^-1 H_T; s = (|m1| + |m2|) / 2 (the paper: the mean
// of the two column norms); the sign of M is chosen so that t_z > 0 (tag in
// front); R = the nearest rotation (polar decomposition by SVD, det +1) to
// [m1/s, m2/s, m1/s x m2/s]; t = m3 / s. Pixels must be distortion-free
// (MarkerYawFromCorners removes k1, k2 first).
//
// Yaw (the angle of the marker's +x axis in the plant's xy plane):
//   general:  R_PM = R_PC * camera_from_view(pan, tilt) * R_VM,  yaw = atan2(R_PM10, R_PM00)
//   paper:    gamma_cm = pan + pi/2 + atan2(R_VM10, R_VM00)      (Eq. 18)
//             gamma_pm = gamma_pc + sigma * gamma_cm             (Eq. 19)
//   with gamma_pc = atan2(R_PC10, R_PC00), sigma = +1 when C's z points up in
//   the plant and -1 when it points down (a ceiling camera: R_PC ~ Rz Rx(pi)
//   turns angles about C's z into minus angles about the plant's z; the paper's
//   Eq. 19 is the sigma = +1 case). The +pi/2 is our view frame's Rz(pi/2)
//   (bearing.h: image x is the direction of increasing pan); the paper's V has
//   image x along C's x at pan 0.
// Where the paper's form holds: when the marker plane is parallel to the image
// plane and C's z is parallel to the plant's z, i.e. a face-up marker seen at
// tilt -90 deg with a plumb pan axis; then it is exact wherever the tag is in
// the image. Away from tilt -90 deg the image plane is inclined to the marker
// by the polar angle theta (about the image x axis, the tilt axis) and
// atan2(R10, R00) is the angle of the marker's x axis projected into that
// inclined plane, tan(measured) = cos(theta) tan(true), relative to the image x
// axis. For a centred tag the error is zero for marker x along or across the
// image x axis and peaks between them at asin(tan^2(theta / 2)) ~ theta^2 / 4:
// 0.44 deg at theta = 10 deg, 4.1 deg at 30 deg, 9.9 deg at 45 deg. Off the
// image centre the marker is inclined to the image plane in both directions and
// the error changes again; a pan axis out of plumb adds its own. The general
// form is exact for any tilt, image position and camera attitude.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "plantshadow/core/error.h"
#include "plantshadow/geometry/bearing.h"
#include "plantshadow/geometry/rigid3.h"

namespace plantshadow {

// The four corners in T, in libapriltag's det->p order (see header).
std::array<Eigen::Vector2d, 4> ApriltagCornersInTag(double quad_edge);
// libapriltag's det->H (ideal square) -> H_T (tag frame, metres).
Eigen::Matrix3d TagHomographyFromApriltag(const Eigen::Matrix3d& apriltag_h, double quad_edge);

// DLT (Eq. 13-15). Errors: sizes differ or < 4, non-finite values, three
// collinear points (names the corners, 0-based) or all points collinear.
Result<Eigen::Matrix3d> EstimateHomography(const std::vector<Eigen::Vector2d>& x_in_tag,
                                           const std::vector<Eigen::Vector2d>& pixels);

struct TagViewPose {
  Rigid3d view_from_marker;        // R, t of Eq. 17 (metres if x_in_tag was in metres)
  double scale = 0.0;              // s of Eq. 16
  double column_norm_ratio = 1.0;  // |m1| / |m2|; 1 for a perfect homography
};

// Eq. 16-17 with the polar decomposition. Errors: non-finite or singular H.
Result<TagViewPose> DecomposeTagHomography(const Eigen::Matrix3d& h_tag, const Intrinsics& k);

// Eq. 18-19 in our frames (see header).
double PaperMarkerYawInPlant(const Eigen::Matrix3d& plant_from_camera_rotation, const PanTilt& pan_tilt,
                             const Eigen::Matrix3d& view_from_marker);
// The general form: yaw of R_PC * camera_from_view * R_VM.
double MarkerYawInPlant(const Eigen::Matrix3d& plant_from_camera_rotation, const PanTilt& pan_tilt,
                        const Eigen::Matrix3d& view_from_marker);

struct MarkerYaw {
  double yaw = 0.0;        // general form, radians in (-pi, pi]
  double paper_yaw = 0.0;  // Eq. 18-19, radians in (-pi, pi]
  double marker_tilt = 0.0;  // angle between the marker's +z and the plant's +z, radians
  Eigen::Matrix3d plant_from_marker_rotation = Eigen::Matrix3d::Identity();
  TagViewPose view;          // the full view_from_marker pose from the homography
  Eigen::Matrix3d homography = Eigen::Matrix3d::Identity();  // H_T, distortion-free pixels
};

// The whole chain from corners: x_in_tag[i] (T, metres) seen at pixels[i]
// (raw, distortion removed with `k`) at the true `pan_tilt`.
Result<MarkerYaw> MarkerYawFromCorners(const std::vector<Eigen::Vector2d>& x_in_tag,
                                       const std::vector<Eigen::Vector2d>& pixels, const Intrinsics& k,
                                       const PanTilt& pan_tilt, const Eigen::Matrix3d& plant_from_camera_rotation);

}  // namespace plantshadow
