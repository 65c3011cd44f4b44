// What calibration finds in a fisheye image: the image circle (Yamaguchi's chapter, section 2.2 (3):
// the exposed region's centre and radius, the start for cx, cy and the field of view),
// and the corners of a checkerboard or ChArUco board, also strongly distorted and near the
// edge of a > 180 degree field, refined to sub-pixel and checked for consistency.
// Pixels: u right, v down, (0, 0) the centre of the top-left pixel (OpenCV's corners).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/calib/board.h"

namespace fslab {

struct ImageCircle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double arc_deg = 0.0;   // angular extent of the circle's edge that the image shows
  double rms_px = 0.0;    // of the edge points about the fitted circle
  int edge_points = 0;
};

struct ImageCircleOptions {
  int dark_threshold = 0;     // grey level below which a pixel is outside; 0 = automatic
  double min_arc_deg = 60.0;  // less visible edge than this: no circle
  int min_edge_points = 30;
};

// nullopt when the image shows too little of a dark border to place a circle (a lens
// whose circle covers the sensor).
std::optional<ImageCircle> detectImageCircle(const cv::Mat& image, const ImageCircleOptions& opt = {});

struct BoardDetectOptions {
  int min_charuco_corners = 6;
  // Checkerboard sub-pixel refinement: each corner's half window is this fraction of its
  // distance to the nearest corner, clamped to [2, subpix_max_half_window] px.
  double subpix_window_fraction = 1.0 / 3.0;
  int subpix_max_half_window = 11;
  // Rejection of bad checkerboard detections: neighbouring grid steps along a row or
  // column may differ in length by at most this factor and in direction by this angle;
  // every cell must keep the orientation of the board.
  double max_step_ratio = 1.8;
  double max_step_turn_deg = 35.0;
};

struct BoardDetection {
  bool found = false;
  std::string reason;               // why not, when !found
  std::vector<int> ids;             // board corner ids (see BoardSpec)
  std::vector<Eigen::Vector2d> pixels;
};

BoardDetection detectBoard(const cv::Mat& image, const BoardSpec& board, const BoardDetectOptions& opt = {});

// The reason a full checkerboard grid (ids 0..cols*rows-1 in order) is implausible, or ""
// if it is fine. Used by detectBoard; public for tests.
std::string checkGrid(const std::vector<Eigen::Vector2d>& pixels, int cols, int rows,
                      const BoardDetectOptions& opt);

}  // namespace fslab
