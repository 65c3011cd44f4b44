#include "ui/calibration/calibration_jobs.h"

#include <atomic>
#include <chrono>

#include "core/calib/report.h"
#include "core/io/report.h"
#include "core/util/error.h"

namespace fslab::ui {
namespace fs = std::filesystem;
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// "The board ... was not found in any left image (a.png: reason; b.png: reason; ...)".
void requireBoardSomewhere(const calib::DetectionReport& report, int num_cameras,
                           const calib::BoardSpec& board) {
  for (int c = 0; c < num_cameras; ++c) {
    const auto& images = report.cameras[c];
    bool any = false;
    for (const auto& im : images) any = any || im.found;
    if (any || images.empty()) continue;
    std::string why;
    for (size_t i = 0; i < images.size() && i < 3; ++i) {
      why += (i ? "; " : "") + fs::path(images[i].path).filename().string() + ": " + images[i].reason;
    }
    if (images.size() > 3) why += "; ...";
    throw InputError("board " + board.toString() + " not found in any " + (c ? "right" : "left") +
                     " image (" + why + ")");
  }
}

}  // namespace

void CalibrationStatus::set(const QString& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  text_ = text;
}

QString CalibrationStatus::get() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return text_;
}

CalibrationDetection detectCalibration(const std::vector<fs::path>& left, const std::vector<fs::path>& right,
                                       const calib::BoardSpec& board, const JobContext& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationDetection d;
  d.left = left;
  d.right = right;
  d.board = board;
  const auto progress = ctx.progressCallback();  // throws Cancelled on request
  d.data = calib::detectCalibData(left, right, board, {}, &d.report,
                                  [&](int done, int total) { progress(double(done) / total); });
  requireBoardSomewhere(d.report, d.data.num_cameras, board);
  d.elapsed_ms = msSince(t0);
  return d;
}

CalibrationSolve solveCalibration(const CalibrationDetection& detection, calib::CalibOptions options,
                                  const JobContext& ctx, CalibrationStatus* status) {
  const auto t0 = std::chrono::steady_clock::now();
  options.progress = nullptr;
  options.cancel = nullptr;
  CalibrationSolve s;
  s.options = options;
  // The solver checks its own flag between iterations; it is raised from the job's cancel
  // request here rather than by throwing through Ceres.
  std::atomic<bool> cancel{false};
  options.cancel = &cancel;
  options.progress = [&](const calib::CalibProgress& p) {
    if (ctx.cancelRequested()) cancel.store(true);
    if (status) {
      status->set(QString::fromStdString(p.stage) +
                  QStringLiteral(": iteration %1, rms %2 px").arg(p.iteration).arg(p.rms_px, 0, 'f', 4));
    }
  };
  ctx.throwIfCancelled();
  s.result = calib::calibrate(detection.data, options);
  s.rig = s.result.toRig();
  s.elapsed_ms = msSince(t0);
  return s;
}

void saveCalibration(const CalibrationDetection& detection, const CalibrationSolve& solve,
                     const fs::path& rig_path, const fs::path& report_path) {
  writeRig(rig_path, solve.rig);
  if (report_path.empty()) return;
  // The report `fslab-cli calibrate` writes for the same images.
  Report report("calibrate");
  for (const fs::path& p : detection.left) report.addInput("left", p);
  for (const fs::path& p : detection.right) report.addInput("right", p);
  report.setParameters(calib::calibParametersJson(solve.options, &detection.board));
  report.setPoses(solve.rig);
  report.addTiming("detect", detection.elapsed_ms);
  report.addTiming("calibrate", solve.elapsed_ms);
  report.results() = calib::calibResultsJson(detection.data, solve.result, solve.rig, &detection.report);
  report.write(report_path);
}

}  // namespace fslab::ui
