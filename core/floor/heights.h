// Floor heights from disparities (seed 000, section IV.B) and the world-grid height map.
//
// For left rectified pixel p = (u, v) with disparity d, the left camera's ray runs from
// LCp toward the floor point of p, the right camera's from RCp toward the floor point of
// p' = (u + d, v); the measured point is the midpoint of the two rays' closest points,
// and its Y is the floor height. height_approx = d * height_resolution is the paper's
// approximation (Fig. 11).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/floor/rectification.h"

namespace fslab {

struct FloorSample {
  int u = 0, v = 0;        // left rectified pixel, multiples of `sample`
  bool valid = false;      // the bidirectional match passed
  double disparity = 0;    // px
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // world, m; point.y() is the height
  double height_approx = 0;                         // disparity * height_resolution
};

// Midpoint of the closest points of two rays (origin, direction). Returns nullopt for
// (nearly) parallel rays.
std::optional<Eigen::Vector3d> intersectRays(const Eigen::Vector3d& origin_a, const Eigen::Vector3d& dir_a,
                                             const Eigen::Vector3d& origin_b, const Eigen::Vector3d& dir_b);

// The measured point of left pixel (u, v) with disparity d (section IV.B).
std::optional<Eigen::Vector3d> triangulateFloorPixel(const FloorRectification& rect, double u, double v,
                                                      double disparity);

// One sample per pixel of the `sample` grid whose floor point is usable (in the target
// area, seen by both cameras, unmasked), in row-major order. `disparity` is CV_32FC1 with
// NaN where no match.
std::vector<FloorSample> collectSamples(const FloorRectification& rect, const cv::Mat& usable,
                                        const cv::Mat& disparity, int sample);

// The world-grid height map (spec `--grid-out`): cells of `cell` metres over the target
// area, aligned with its width (first index) and length axes.
struct HeightCell {
  Eigen::Vector2d center_xz = Eigen::Vector2d::Zero();
  int count = 0;
  double mean = 0, min = 0, max = 0, std = 0;
};
struct HeightGrid {
  double cell = 0;
  int cols = 0, rows = 0;           // along width, along length
  std::vector<HeightCell> cells;    // rows * cols, row-major; count 0 = empty
};

// Accumulates every matched pixel of `disparity` (usable pixels only) into the grid.
HeightGrid buildHeightGrid(const FloorRectification& rect, const cv::Mat& usable,
                           const cv::Mat& disparity, double cell);

}  // namespace fslab
