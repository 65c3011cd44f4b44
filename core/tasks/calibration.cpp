#include "core/tasks/calibration.h"

#include <chrono>

#include "core/calib/report.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace fslab {
namespace fs = std::filesystem;

CalibrationDetection detectCalibration(const std::vector<fs::path>& left, const std::vector<fs::path>& right,
                                       const BoardSpec& board, const std::function<void(int, int)>& progress,
                                       const std::string& single_camera) {
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationDetection d;
  d.left = left;
  d.right = right;
  d.board = board;
  d.data = detectCalibData(left, right, board, {}, &d.report, progress);
  if (d.data.num_cameras == 1) d.data.camera_names[0] = single_camera;
  d.elapsed_ms = msSince(t0);
  return d;
}

void requireBoardInEveryCamera(const CalibrationDetection& d) {
  for (int c = 0; c < d.data.num_cameras; ++c) {
    const auto& images = d.report.cameras[c];
    bool any = false;
    for (const auto& im : images) any = any || im.found;
    if (any || images.empty()) continue;
    std::string why;
    for (size_t i = 0; i < images.size() && i < 3; ++i) {
      why += (i ? "; " : "") + fs::path(images[i].path).filename().string() + ": " + images[i].reason;
    }
    if (images.size() > 3) why += "; ...";
    throw InputError("board " + d.board.toString() + " not found in any " + (c ? "right" : "left") + " image (" +
                     why + ")");
  }
}

CalibrationPoints loadCalibrationPoints(const fs::path& left, const fs::path& right, const fs::path& object,
                                        const Eigen::Vector2i& image_size, const std::string& single_camera) {
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationPoints p;
  p.left = left;
  p.right = right;
  p.object = object;
  p.image_size = image_size;
  p.data = loadPointFiles(left, right, object, image_size);
  if (p.data.num_cameras == 1) p.data.camera_names[0] = single_camera;
  p.elapsed_ms = msSince(t0);
  return p;
}

CalibrationSolve solveCalibration(const CalibData& data, const CalibOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationSolve s;
  s.result = calibrate(data, options);
  s.options = options;
  s.options.progress = nullptr;
  s.options.cancel = nullptr;
  s.rig = s.result.toRig();
  s.elapsed_ms = msSince(t0);
  return s;
}

Report calibrationImagesReport(const std::vector<fs::path>& left, const std::vector<fs::path>& right,
                               const std::string& first_camera, const BoardSpec& board,
                               const CalibOptions& options) {
  Report report("calibrate");
  for (const fs::path& p : left) report.addInput(first_camera, p);
  for (const fs::path& p : right) report.addInput("right", p);
  report.setParameters(calibParametersJson(options, &board));
  return report;
}

Report calibrationPointsReport(const CalibrationPoints& points, const CalibOptions& options) {
  Report report("calibrate");
  nlohmann::json params = calibParametersJson(options, nullptr);
  params["image_size"] = {points.image_size.x(), points.image_size.y()};
  report.addInput("points_" + points.data.camera_names[0], points.left);
  report.addInput("points_right", points.right);
  report.addInput("object_points", points.object);
  report.setParameters(params);
  return report;
}

void addCalibrationResults(Report* report, const CalibData& data, const DetectionReport* detection,
                           const std::string& stage, double stage_ms, const CalibrationSolve& solve) {
  report->addTiming(stage, stage_ms);
  report->addTiming("calibrate", solve.elapsed_ms);
  report->setPoses(solve.rig);
  report->results() = calibResultsJson(data, solve.result, solve.rig, detection);
}

}  // namespace fslab
