// Calibration input from images or from point files: the step between the files a user
// has and calibrate()'s CalibData, shared by the CLI and the GUI.
#pragma once

#include <array>
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/calib/board.h"
#include "core/calib/calibrate.h"
#include "core/calib/detect.h"

namespace fslab {

struct ImageReport {
  std::string path;
  bool found = false;
  std::string reason;   // why not found
  int corners = 0;
};

struct DetectionReport {
  std::array<std::vector<ImageReport>, 2> cameras;
  std::array<std::optional<ImageCircle>, 2> circles;  // from the first image of each camera
  std::array<bool, 2> circle_used{false, false};      // accepted as the principal point start
  std::vector<std::string> right_reordered;           // views whose right grid was reversed
};

// Image files of a camera: each argument is a file or a glob pattern (*, ?, [...]);
// sorted by name. Throws InputError for a pattern that matches nothing.
std::vector<std::filesystem::path> expandImageArgs(const std::vector<std::string>& args);

// Detects the board in every image (left[i] and right[i] are one view when both are
// given; their counts must match). The first image of each camera also gives the image
// circle; its centre starts the principal point when it lies near the image centre.
// `progress(done, total)` after each image; `cancel` stops with fslab::Cancelled.
CalibData detectCalibData(const std::vector<std::filesystem::path>& left,
                          const std::vector<std::filesystem::path>& right, const BoardSpec& board,
                          const BoardDetectOptions& options, DetectionReport* report,
                          const std::function<void(int, int)>& progress = {},
                          const std::atomic<bool>* cancel = nullptr);

// From point files (point_files.h): left (and right) image points, object points (one
// node per view, or a single node for all views) and the image size.
CalibData loadPointFiles(const std::filesystem::path& left, const std::filesystem::path& right,
                         const std::filesystem::path& object, const Eigen::Vector2i& image_size);

// "1280x800" -> (1280, 800); InputError otherwise.
Eigen::Vector2i parseImageSize(const std::string& text);

}  // namespace fslab
