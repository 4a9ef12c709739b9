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
// Returns false (corners unchanged) when an edge has too few points with
// contrast (>= min_contrast grey levels) or two lines are near parallel.
// Preconditions: grey is CV_8UC1; cells_across > 0 (the quad's width in cells).
#pragma once

#include <array>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace plantshadow {

bool RefineQuadEdges(const cv::Mat& grey, int cells_across, std::array<Eigen::Vector2d, 4>& corners,
                     double min_contrast = 10.0);

}  // namespace plantshadow
