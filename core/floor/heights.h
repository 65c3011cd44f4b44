// Floor heights from disparities (the floor-plane rectification paper, section IV.B) and the world-grid height map.
//
// For left rectified pixel p = (u, v) with disparity d, the left camera's ray runs from
// LCp toward the floor point of p, the right camera's from RCp toward the floor point of
// p' = (u + d, v); the measured point is the midpoint of the two rays' closest points,
// and its Y is the floor height. height_approx = d * height_resolution is the paper's
// approximation (Fig. 11).
//
// Uncertainty (docs/algorithms.md, "Height uncertainty"): the matcher's sigma of the
// disparity assumes independent pixels; the rectified images are resampled from the
// fisheye images (bilinearly), and where a fisheye pixel covers more than one rectified
// pixel their noise is shared. For a map whose fisheye pixels per rectified pixel are
// a = |det J| (J the map's Jacobian), a patch of n rectified pixels holds about n a
// independent noise values, and bilinear weights leave each rectified pixel 4/9 of a
// fisheye pixel's noise variance on average: the disparity's variance grows by
// max(1, (9/4) / a), averaged over the two cameras. The height's sigma is then
// |dY/dd| sigma_d, dY/dd by a central difference (+-0.5 px) through the same two rays.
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
  double sigma = 0;                                 // m, 1 sigma of point.y() (top of file)
};

// Midpoint of the closest points of two rays (origin, direction). Returns nullopt for
// (nearly) parallel rays.
std::optional<Eigen::Vector3d> intersectRays(const Eigen::Vector3d& origin_a, const Eigen::Vector3d& dir_a,
                                             const Eigen::Vector3d& origin_b, const Eigen::Vector3d& dir_b);

// The measured point of left pixel (u, v) with disparity d (section IV.B).
std::optional<Eigen::Vector3d> triangulateFloorPixel(const FloorRectification& rect, double u, double v,
                                                      double disparity);

// How much the resampling's shared noise widens the disparity's variance at rectified
// pixel (u, v) (top of this file): max(1, (9/4) / |det J|), the mean of the two maps'.
double noiseCorrelation(const RectificationMaps& maps, int u, int v);

// The widening that heightSigma applies to the noise part of a disparity's variance:
// noiseCorrelation for the parabola and integer disparities, kRefinedCorrelationShare
// times it for the refined fit (subpixel.h). That share is measured, not derived: on the
// noisy synthetic floor scenes (heights_test) the refined fit's errors are smaller than
// its fully widened sigma, by more near the rig (where the rectified pixels average
// fisheye pixels and the residual holds the two cameras' different resampling of the
// texture, which moves no shift) and by less far away (where one fisheye pixel covers
// many rectified pixels and noiseCorrelation takes the gradient as constant across
// them, which a texture a few fisheye pixels wide is not). 0.6 keeps every 0.5 m band
// of distance within 90-100 % and the rms sigma within 1.5x of the rms error.
constexpr double kRefinedCorrelationShare = 0.6;
double noiseWidening(const FloorParams& params, const RectificationMaps& maps, int u, int v);

// The height's sigma (m) of a pixel with disparity d and the matcher's sigma_d (px, its
// two parts: DisparitySigma): the noise part widened by noiseWidening.
double heightSigma(const FloorRectification& rect, const RectificationMaps& maps, int u, int v, double disparity,
                   const cv::Vec2f& sigma_d);

// One sample per pixel of the `sample` grid whose floor point is usable (in the target
// area, seen by both cameras, unmasked), in row-major order. `disparity` is CV_32FC1 with
// NaN where no match; `sigma_d` the matcher's sigma (matcher.h) at least on the sample grid.
std::vector<FloorSample> collectSamples(const FloorRectification& rect, const RectificationMaps& maps,
                                        const cv::Mat& disparity, const cv::Mat& sigma_d, int sample);

// The world-grid height map (spec `--grid-out`): cells of `cell` metres over the target
// area, aligned with its width (first index) and length axes. A cell's sigma is that of
// its mean: the root mean square of its pixels' sigmas. Its pixels' patches overlap (a
// 2 cm cell is ~8 px, a patch 31 px), so their errors are nearly the same error and the
// mean is known no better than one pixel: averaging does not shrink it.
struct HeightCell {
  Eigen::Vector2d center_xz = Eigen::Vector2d::Zero();
  int count = 0;
  double mean = 0, min = 0, max = 0, std = 0;
  double sigma = 0;  // m
};
struct HeightGrid {
  double cell = 0;
  int cols = 0, rows = 0;           // along width, along length
  std::vector<HeightCell> cells;    // rows * cols, row-major; count 0 = empty
  // The width axis (X, Z), unit: what gridFrame (profile.h) cannot derive from a single
  // cell's centre. Zero: not known (a grid made by hand).
  Eigen::Vector2d width_axis = Eigen::Vector2d::Zero();
};

// Accumulates every matched pixel of `disparity` (usable pixels only) into the grid;
// `sigma_d` holds the matcher's sigma at every matched pixel.
HeightGrid buildHeightGrid(const FloorRectification& rect, const RectificationMaps& maps,
                           const cv::Mat& disparity, const cv::Mat& sigma_d, double cell);

}  // namespace fslab
