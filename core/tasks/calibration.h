// Calibration (detect, solve, report), as `fslab-cli calibrate` and the app's calibration
// page both run it: the board detected in each camera's images, or the views read from
// point files; calibrate on them; the rig and the report (fslab.report.v1 with
// the options, the fits, per-view errors and the detection), so that both write the same
// document for the same input (core/calib/report.h gives its parameters and results).
//
//   CalibrationDetection d = detectCalibration(left, right, board, progress);
//   CalibrationSolve s = solveCalibration(d.data, options);
//   Report report = calibrationImagesReport(d.left, d.right, d.data.camera_names[0], board, s.options);
//   addCalibrationResults(&report, d.data, &d.report, "detect", d.elapsed_ms, s);
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/calib/board.h"
#include "core/calib/calibrate.h"
#include "core/calib/views.h"
#include "core/io/report.h"
#include "core/io/rig.h"

namespace fslab {

// The board found in the images: CalibData for the solve plus what was found where.
struct CalibrationDetection {
  std::vector<std::filesystem::path> left, right;  // right empty: one camera
  BoardSpec board;
  CalibData data;
  DetectionReport report;
  double elapsed_ms = 0.0;
};

// Detects the board in every image; `progress(done, total)` after each (it may throw
// fslab::Cancelled to stop). One camera is named `single_camera` ("right" when only the
// right camera's images are given). Throws InputError naming the file for an unreadable
// image.
CalibrationDetection detectCalibration(const std::vector<std::filesystem::path>& left,
                                       const std::vector<std::filesystem::path>& right,
                                       const BoardSpec& board,
                                       const std::function<void(int, int)>& progress = {},
                                       const std::string& single_camera = "left");

// InputError "board ... not found in any left image (a.png: reason; ...)" when a camera
// shows the board in none of its images (the app checks this before it offers a solve).
void requireBoardInEveryCamera(const CalibrationDetection& detection);

// The views of point files (loadPointFiles): the left (or only) camera's image
// points, the right's (may be empty), the board's points and the image size.
struct CalibrationPoints {
  std::filesystem::path left, right, object;
  Eigen::Vector2i image_size{0, 0};
  CalibData data;
  double elapsed_ms = 0.0;
};
CalibrationPoints loadCalibrationPoints(const std::filesystem::path& left, const std::filesystem::path& right,
                                        const std::filesystem::path& object, const Eigen::Vector2i& image_size,
                                        const std::string& single_camera = "left");

struct CalibrationSolve {
  CalibOptions options;  // as used, without the callbacks
  CalibResult result;
  Rig rig;  // result.toRig()
  double elapsed_ms = 0.0;
};

// calibrate on the views with `options`, whose progress and cancel are used while
// it runs (and left out of the returned options).
CalibrationSolve solveCalibration(const CalibData& data, const CalibOptions& options);

// The report's start: its inputs (each image, role: its camera; read for their SHA-256,
// so a missing file is named before anything is detected) and the parameters.
// `first_camera` is data.camera_names[0]: the left images' role.
Report calibrationImagesReport(const std::vector<std::filesystem::path>& left,
                               const std::vector<std::filesystem::path>& right, const std::string& first_camera,
                               const BoardSpec& board, const CalibOptions& options);
// The same for point files (roles points_<camera>, points_right, object_points; the
// parameters with the image size).
Report calibrationPointsReport(const CalibrationPoints& points, const CalibOptions& options);

// The rest: `stage`'s time ("detect" or "read") and the solve's ("calibrate"), the rig's
// poses and the results. `detection` is given for views from images.
void addCalibrationResults(Report* report, const CalibData& data, const DetectionReport* detection,
                           const std::string& stage, double stage_ms, const CalibrationSolve& solve);

}  // namespace fslab
