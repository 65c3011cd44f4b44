// The dense point cloud of one stereo frame (Yamaguchi's chapter, section 3): each matched left
// rectified pixel on the sample grid becomes the midpoint of the closest points of its
// two rays (from the left and the right optical centre, in world coordinates), with the
// left camera's full-frame pixel it came from.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/objects/correction.h"

namespace fslab {

struct PointCloud {
  std::vector<Eigen::Vector3d> points;    // world, m
  std::vector<Eigen::Vector2f> image_uv;  // left camera, full-frame px
  std::vector<Eigen::Vector2f> rect_uv;   // left rectified px
  std::size_t size() const { return points.size(); }
};

// Midpoint of the closest points of two rays; nullopt for (nearly) parallel rays or a
// point behind either centre.
std::optional<Eigen::Vector3d> closestPointMidpoint(const Eigen::Vector3d& origin_a,
                                                    const Eigen::Vector3d& dir_a,
                                                    const Eigen::Vector3d& origin_b,
                                                    const Eigen::Vector3d& dir_b);

// disparity: CV_32FC1 (row_matcher.h convention), NaN where no match.
// Points nearer than min_range to either optical centre are left out.
PointCloud triangulate(const LonglatRectification& rect, const CorrectionMaps& left_maps,
                       const cv::Mat& disparity, int sample, double min_range = 0);

// Appends the matched pixels where `mask` (CV_8UC1) is set and that are not on the
// `sample` grid (those are in the cloud already).
void triangulateMasked(const LonglatRectification& rect, const CorrectionMaps& left_maps,
                       const cv::Mat& disparity, const cv::Mat& mask, int sample, double min_range,
                       PointCloud* cloud);

}  // namespace fslab
