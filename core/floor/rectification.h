// Floor-plane rectification (the floor-plane rectification paper, section III).
//
// The rectified coordinate system lies on the base plane Y = 0 (section III.B, Fig. 2):
//  - origin Op = the target area's centre;
//  - x axis (ex): the line where the plane through LCp, RCp and Op meets Y = 0, oriented
//    from the right optical centre's side toward the left one's (spec);
//  - y axis (ey): perpendicular to ex on Y = 0, ey = ex x (0, 1, 0) (spec: +v = (+u) x Y);
//  - for each row y' the row's own x direction is the line where the plane through LCp,
//    RCp and Y'(y') = Op + y' psize ey meets Y = 0; rows fan out when the baseline is not
//    horizontal (condition 1: a floor point has the same row in both images), columns stay
//    parallel to ey;
//  - pixel (x', y') is where row y' meets the line parallel to ey through Op + x' psize ex.
// psize (Fig. 3, spec): the distance on Y = 0 between the central projections, from LCp
// and from RCp, of Op + height_resolution * (0, 1, 0) — so that one pixel of disparity is
// height_resolution at Op (condition 5). Square pixels (condition 4).
//
// Image pixel (u, v) (integer u, v at pixel centres) has x' = x0 + u, y' = y0 + v, where
// (x0, y0) is the corner of the target area's bounding box in (x', y') widened by
// patch_size // 2 pixels; width and height are the widened extents rounded up (spec).
//
// Both rectified images use the same floor point Q(u, v): the left image shows what the
// left camera sees along LCp -> Q(u, v), the right image what the right one sees along
// RCp -> Q(u, v) (section III.C). A point on the floor thus has zero disparity; a point at
// height h lands at u in the left and u + disparity in the right image.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/pose.h"
#include "core/io/floor_params.h"
#include "core/io/rig.h"

namespace fslab {

class FloorRectification {
 public:
  // Throws InputError if the geometry is degenerate (a camera on or below the base
  // plane, both centres on one vertical line, a zero height_resolution).
  FloorRectification(const Eigen::Vector3d& left_center, const Eigen::Vector3d& right_center,
                     const FloorParams& params);

  // The floor point (Y = 0) of rectified pixel (u, v); u, v may be fractional.
  Eigen::Vector3d floorPoint(double u, double v) const;
  // Row v as a line: floorPoint(u, v) = start + u * step (rows are straight lines on
  // Y = 0 with a uniform step, so maps are built with one multiply-add per pixel).
  void rowLine(double v, Eigen::Vector3d* start, Eigen::Vector3d* step) const;
  // Inverse of floorPoint for a point on Y = 0 (its Y is ignored).
  Eigen::Vector2d pixelOf(const Eigen::Vector3d& floor_point) const;
  // Whether a floor point lies in the target rectangle.
  bool inTargetArea(const Eigen::Vector3d& floor_point) const;

  double psize() const { return psize_m_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  const Eigen::Vector3d& ex() const { return ex_; }
  const Eigen::Vector3d& ey() const { return ey_; }
  const Eigen::Vector3d& leftCenter() const { return left_center_; }
  const Eigen::Vector3d& rightCenter() const { return right_center_; }
  const FloorParams& params() const { return params_; }

 private:
  // Row direction at y' (unit, on Y = 0, oriented like ex).
  Eigen::Vector3d rowDirection(double y_prime) const;

  FloorParams params_;
  Eigen::Vector3d left_center_, right_center_, baseline_;
  Eigen::Vector3d origin_, ex_, ey_;
  Eigen::Vector3d length_axis_, width_axis_;
  double psize_m_ = 0;
  double x0_ = 0, y0_ = 0;
  int width_ = 0, height_ = 0;
};

// Per-pixel sampling maps of both cameras for one rectification (section III.C): for
// each rectified pixel, where its floor point appears in each fisheye image, found by
// sending the ray through the camera model — no pinhole step, so floor seen beyond 90
// degrees off the optical axis is used. Built once per pose and parameter set.
struct RectificationMaps {
  cv::Mat left_map, right_map;  // CV_32FC2 fisheye pixel (u, v) per rectified pixel
  // CV_8UC1, 255 where the camera sees the floor point inside its image and unmasked
  cv::Mat left_valid, right_valid;
  cv::Mat in_target;            // CV_8UC1, 255 where the floor point is in the target area
  cv::Mat usable;               // left_valid & right_valid & in_target
};

// How the maps are built: the floor point is linear along a row and the fisheye models
// are smooth, so the projections are computed exactly on a grid of nodes every `step`
// pixels and interpolated bilinearly in between, where that is within `max_error` px of
// the exact projection at each cell's centre and edge midpoints; other cells (near the
// edge of a model's domain, where it bends fast) are projected pixel by pixel. step 1
// gives the exact maps. tests/core/floor/rectification_test.cpp compares every pixel with
// the exact maps on the built-in scenes' rigs.
struct MapGrid {
  int step = 6;             // px between exactly projected nodes
  double max_error = 0.02;  // px, the largest interpolation error a cell may show
};

// Throws InputError if a camera has no pose, or if neither camera sees any of the
// target area ("target area ... is outside both cameras' views").
RectificationMaps buildRectificationMaps(const FloorRectification& rect, const RigCamera& left,
                                         const RigCamera& right, const MapGrid& grid = {});
// The same into `out`, reusing its buffers where the size stays (a new map then costs no
// fresh memory — page faults are a good part of a map rebuild).
void buildRectificationMaps(const FloorRectification& rect, const RigCamera& left, const RigCamera& right,
                            RectificationMaps* out, const MapGrid& grid = {});

// Bilinear resampling of a fisheye image (CV_8UC1) through a map; pixels whose map
// entry is not valid are 0.
cv::Mat rectifyImage(const cv::Mat& fisheye, const cv::Mat& map, const cv::Mat& valid);

}  // namespace fslab
