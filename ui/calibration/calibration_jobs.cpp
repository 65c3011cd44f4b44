#include "ui/calibration/calibration_jobs.h"

#include <atomic>

namespace fslab::ui {
namespace fs = std::filesystem;

void CalibrationStatus::set(const QString& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  text_ = text;
}

QString CalibrationStatus::get() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return text_;
}

CalibrationDetection detectCalibration(const std::vector<fs::path>& left, const std::vector<fs::path>& right,
                                       const BoardSpec& board, const JobContext& ctx) {
  const auto progress = ctx.progressCallback();  // throws Cancelled on request
  CalibrationDetection d = fslab::detectCalibration(left, right, board,
                                                    [&](int done, int total) { progress(double(done) / total); });
  requireBoardInEveryCamera(d);
  return d;
}

CalibrationSolve solveCalibration(const CalibrationDetection& detection, CalibOptions options,
                                  const JobContext& ctx, CalibrationStatus* status) {
  // The solver checks its own flag between iterations; it is raised from the job's cancel
  // request here rather than by throwing through Ceres.
  std::atomic<bool> cancel{false};
  options.cancel = &cancel;
  options.progress = [&](const CalibProgress& p) {
    if (ctx.cancelRequested()) cancel.store(true);
    if (status) {
      status->set(QString::fromStdString(p.stage) +
                  QStringLiteral(": iteration %1, rms %2 px").arg(p.iteration).arg(p.rms_px, 0, 'f', 4));
    }
  };
  ctx.throwIfCancelled();
  return fslab::solveCalibration(detection.data, options);
}

void saveCalibration(const CalibrationDetection& detection, const CalibrationSolve& solve,
                     const fs::path& rig_path, const fs::path& report_path) {
  writeRig(rig_path, solve.rig);
  if (report_path.empty()) return;
  // The report `fslab-cli calibrate` writes for the same images.
  Report report = calibrationImagesReport(detection.left, detection.right, detection.data.camera_names[0],
                                          detection.board, solve.options);
  addCalibrationResults(&report, detection.data, &detection.report, "detect", detection.elapsed_ms, solve);
  report.write(report_path);
}

}  // namespace fslab::ui
