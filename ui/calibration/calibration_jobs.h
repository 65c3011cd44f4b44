// The calibration page's work, without widgets: board detection over the chosen images
// and the solve, each run on a JobController worker, and the files they leave — the rig
// and the report `fslab-cli calibrate --out --report` writes, through the same task
// (core/tasks/calibration.h).
#pragma once

#include <filesystem>
#include <functional>
#include <mutex>
#include <vector>

#include <QString>

#include "core/calib/board.h"
#include "core/calib/calibrate.h"
#include "core/calib/views.h"
#include "core/io/rig.h"
#include "core/tasks/calibration.h"
#include "ui/common/job_controller.h"

namespace fslab::ui {

// The solve's latest progress, written by the worker and read by the GUI on a timer
// (style.md 7: the producer writes under a lock, the GUI coalesces).
class CalibrationStatus {
 public:
  void set(const QString& text);
  QString get() const;

 private:
  mutable std::mutex mutex_;
  QString text_;
};

// Detects the board in every image (progress: the fraction of images done). Throws
// InputError naming the file for an unreadable image, and naming the board and the
// images' reasons when a camera shows the board in no image; fslab::Cancelled on cancel.
CalibrationDetection detectCalibration(const std::vector<std::filesystem::path>& left,
                                       const std::vector<std::filesystem::path>& right,
                                       const BoardSpec& board, const JobContext& ctx);

// calibrate() on the detection with `options` (its callbacks are replaced): each solver
// iteration's stage and rms go to `status`; a cancel request stops the solver at its next
// iteration (fslab::Cancelled).
CalibrationSolve solveCalibration(const CalibrationDetection& detection, CalibOptions options,
                                  const JobContext& ctx, CalibrationStatus* status);

// Writes the rig (atomic) and, when `report_path` is not empty, the report document of
// `fslab-cli calibrate` (fslab.report.v1 with the same parameters and results).
void saveCalibration(const CalibrationDetection& detection, const CalibrationSolve& solve,
                     const std::filesystem::path& rig_path, const std::filesystem::path& report_path);

}  // namespace fslab::ui
