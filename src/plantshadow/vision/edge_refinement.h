// RefineQuadEdges: sub-pixel corners of a detected tag quad from its four edges.
//
// For each edge p_k -> p_{k+1}, points are taken along the edge (half a cell
// away from the corners), and at each the grey-level profile across the edge
// is sampled with bilinear interpolation over +-r pixels (r = 0.4 cell, at most
// 2.5 px); the edge point is the centroid of |d profile / ds| (unbiased for a
// symmetric blur of a step). A total-least-squares line is fitted to the edge
// points of each edge; each corner is the intersection of its two lines.
// Two passes (the second along the refined lines).
//
// Why: libapriltag's refine_edges samples the image at integer pixels, which
// leaves errors up to about 0.3 px on edges near the pixel axes (measured in
// apriltag_detector_test against anti-aliased renderings). Pixel convention:
// integer pixel centres, as everywhere in plantshadow.
//
// With `to_linear` (256 values, the linear light of each code scaled to 0..255;
// CameraResponse::DecodeTable255) the profiles are sampled in linear light: blur
// mixes light linearly, so only there is a blurred step symmetric about the edge
// and the centroid unbiased (on gamma-encoded frames a dark quad's corners move
// outward: 0.7 px at 1 px blur; bench/vision_benchmark). The contrast test stays
// on the frame's own grey levels.
//
// Returns false (corners unchanged) when an edge has too few points with
// contrast (>= min_contrast grey levels) or two lines are near parallel.
// Preconditions: grey is CV_8UC1; cells_across > 0 (the quad's width in cells).
#pragma once

#include <array>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace plantshadow {

bool RefineQuadEdges(const cv::Mat& grey, int cells_across, std::array<Eigen::Vector2d, 4>& corners,
                     double min_contrast = 10.0, const std::array<float, 256>* to_linear = nullptr);

}  // namespace plantshadow
