#include "ui/calibration_jobs.h"

#include <atomic>
#include <chrono>
#include <ctime>

#include <QCoreApplication>

#include "core/calib/report.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/sha256.h"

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
  // The envelope of app/cli/report.h's Report, with the app's version.
  nlohmann::json doc;
  doc["format"] = "fslab.report.v1";
  doc["subcommand"] = "calibrate";
  doc["software"] = {{"name", "fslab"}, {"version", QCoreApplication::applicationVersion().toStdString()}};
  const std::time_t now = std::time(nullptr);
  char created[32];
  std::strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  doc["created"] = created;
  nlohmann::json inputs = nlohmann::json::array();
  for (int c = 0; c < 2; ++c) {
    for (const fs::path& p : c ? detection.right : detection.left) {
      inputs.push_back({{"role", c ? "right" : "left"}, {"path", p.string()}, {"sha256", sha256File(p)}});
    }
  }
  doc["inputs"] = inputs;
  doc["parameters"] = calib::calibParametersJson(solve.options, &detection.board);
  nlohmann::json poses = nlohmann::json::object();
  for (const RigCamera& cam : solve.rig.cameras) {
    if (!cam.pose) continue;
    const auto& q = cam.pose->orientation;
    poses[cam.name] = {{"position", {cam.pose->position.x(), cam.pose->position.y(), cam.pose->position.z()}},
                       {"orientation", {q.w(), q.x(), q.y(), q.z()}}};
  }
  doc["poses"] = poses;
  doc["timings_ms"] = {{"detect", detection.elapsed_ms}, {"calibrate", solve.elapsed_ms}};
  doc["results"] = calib::calibResultsJson(detection.data, solve.result, solve.rig, &detection.report);
  writeFileAtomic(report_path, doc.dump(2) + "\n");
}

}  // namespace fslab::ui
