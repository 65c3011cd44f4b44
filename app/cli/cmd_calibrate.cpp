// fslab-cli calibrate: intrinsic (and stereo) calibration from board images or from
// ready point files (spec, "Command line"); writes a rig (world = left camera frame) and
// a report with the rms as OpenCV reports it and per-view errors.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <optional>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/io/report.h"
#include "core/calib/calibrate.h"
#include "core/calib/views.h"
#include "core/io/rig.h"
#include "core/tasks/calibration.h"
#include "core/util/error.h"
#include "core/util/output_set.h"
#include "core/util/timing.h"

namespace fslab::cli {
namespace {

struct CalibrateArgs {
  std::string model, out, report, board, points_left, points_right, object_points, image_size;
  std::vector<std::string> images_left, images_right;
  int polynomial_terms = 9;
  bool keep_outliers = false;
  bool refine_stereo_intrinsics = false;
};

int runCalibrate(const CalibrateArgs& args) {
  const auto t_start = std::chrono::steady_clock::now();
  // One camera given by its right-hand option alone is the right camera, and named so.
  CalibrateArgs a = args;
  const bool right_only = (a.images_left.empty() && !a.images_right.empty()) ||
                          (a.points_left.empty() && !a.points_right.empty());
  if (right_only) {
    std::swap(a.images_left, a.images_right);
    std::swap(a.points_left, a.points_right);
  }
  const char* only_name = right_only ? "right" : "left";
  const bool from_images = !a.images_left.empty();
  const bool from_points = !a.points_left.empty();
  if (from_images == from_points) {
    throw InputError("give either --images-left (with --board) or --points-left (with --object-points "
                     "and --image-size); --images-right or --points-right alone calibrate the right camera");
  }
  CalibOptions opt;
  const auto type = modelTypeFromName(a.model);
  if (!type) throw InputError("--model: unknown camera model '" + a.model + "'");
  opt.model = *type;
  opt.polynomial_terms = a.polynomial_terms;
  opt.drop_outliers = !a.keep_outliers;
  opt.keep_intrinsics_if_unsynchronised = !a.refine_stereo_intrinsics;
  opt.check();
  // Every output is checked before anything is read, and all are written together at the end.
  std::vector<std::filesystem::path> inputs{a.points_left, a.points_right, a.object_points};
  for (const auto* list : {&a.images_left, &a.images_right}) inputs.insert(inputs.end(), list->begin(), list->end());
  OutputSet outputs({{"--out", a.out}, {"--report", a.report}}, inputs);

  // The views, and the report's inputs and parameters (core/tasks/calibration.h): images'
  // files are read for the report before the board is looked for in them; point files are
  // read first.
  auto t0 = std::chrono::steady_clock::now();
  CalibData data;
  std::optional<DetectionReport> detection;
  std::optional<Report> report;
  std::string stage;
  if (from_images) {
    if (a.board.empty()) throw InputError("--board is required with --images-left or --images-right");
    const BoardSpec board = BoardSpec::parse(a.board);
    const auto left = expandImageArgs(a.images_left);
    const auto right = a.images_right.empty() ? std::vector<std::filesystem::path>{}
                                              : expandImageArgs(a.images_right);
    report = calibrationImagesReport(left, right, only_name, board, opt);
    Progress detecting;
    CalibrationDetection d = detectCalibration(left, right, board, [&](int done, int total) {
      detecting.update("calibrate: detecting " + std::to_string(done) + "/" + std::to_string(total));
    }, only_name);
    detecting.finish();
    for (int c = 0; c < d.data.num_cameras; ++c) {
      int found = 0;
      for (const auto& im : d.report.cameras[c]) found += im.found;
      info() << "calibrate: " << (c == 0 ? only_name : "right") << ": board found in " << found << "/"
                << d.report.cameras[c].size() << " images\n";
    }
    data = std::move(d.data);
    detection = std::move(d.report);
    stage = "detect";
  } else {
    if (a.object_points.empty() || a.image_size.empty()) {
      throw InputError("--points-left needs --object-points and --image-size WxH");
    }
    const Eigen::Vector2i size = parseImageSize(a.image_size);
    CalibrationPoints points = loadCalibrationPoints(a.points_left, a.points_right, a.object_points, size, only_name);
    report = calibrationPointsReport(points, opt);
    data = std::move(points.data);
    stage = "read";
  }
  const double stage_ms = msSince(t0);

  std::string last_stage;
  Progress solving;
  opt.progress = [&](const CalibProgress& p) {
    if (p.stage != last_stage && !last_stage.empty()) solving.finish();
    last_stage = p.stage;
    std::ostringstream line;
    line << "calibrate: " << p.stage << ": iteration " << p.iteration << ", rms " << std::fixed << std::setprecision(4)
         << p.rms_px << " px";
    solving.update(line.str());
  };
  const CalibrationSolve solve = solveCalibration(data, opt);
  solving.finish();
  const CalibResult& result = solve.result;

  t0 = std::chrono::steady_clock::now();
  const Rig& rig = solve.rig;
  outputs.write("--out", [&](const std::filesystem::path& tmp) { writeRig(tmp, rig); });
  addCalibrationResults(&*report, data, detection ? &*detection : nullptr, stage, stage_ms, solve);
  report->addTiming("write", msSince(t0));
  report->addTiming("total", msSince(t_start));
  report->write(outputs, "--report");
  outputs.commit();

  info() << std::fixed << std::setprecision(4);
  for (size_t c = 0; c < result.cameras.size(); ++c) {
    const CameraCalibration& cc = result.cameras[c];
    const CameraModel& m = cc.model;
    info() << "calibrate: " << rig.cameras[c].name << " " << modelTypeName(m.type) << " fx " << m.fx
              << " fy " << m.fy << " cx " << m.cx << " cy " << m.cy << ", rms " << cc.rms_px << " px over "
              << cc.views_used << " views";
    if (result.R) info() << " (single-camera fit: rms " << cc.single_rms_px << " px)";
    info() << "\n";
    if (cc.uncertainty) {
      info() << "calibrate: " << rig.cameras[c].name << " projection sigma (noise " << cc.uncertainty->noise_px
                << " px):";
      for (const auto& at : cc.uncertainty->at_angles) {
        info() << " " << std::setprecision(0) << at.theta_deg << " deg " << std::setprecision(3) << at.sigma_px
                  << " px";
      }
      info() << std::setprecision(4) << "\n";
    }
    if (cc.cross_validation) {
      info() << "calibrate: " << rig.cameras[c].name << " cross-validation: held-out rms "
                << cc.cross_validation->even_on_odd_rms_px << " px (even views' model on the odd), "
                << cc.cross_validation->odd_on_even_rms_px << " px (odd on even)\n";
    }
  }
  if (result.R) info() << "calibrate: stereo rms " << result.stereo_rms_px << " px, baseline "
                          << result.T->norm() << " m\n";
  for (const auto& d : result.dropped_views) std::cerr << "calibrate: dropped outlier view " << d << "\n";
  for (const auto& w : result.warnings) std::cerr << "calibrate: warning: " << w << "\n";
  for (const auto& d : result.stereo_outliers) {
    std::cerr << "calibrate: stereo outlier pair " << d << " (not exposed at the same instant?): not used for the "
              << "stereo relation\n";
  }
  printReportDetail(*report, "calibrate: ");
  return 0;
}

const bool registered = registerCommand(
    "calibrate", "Calibrate fisheye cameras (intrinsics and stereo) from board images or point files",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<CalibrateArgs>();
      sub.add_option("--model", a->model, "camera model: equidistant, equisolid, stereographic, "
                     "orthographic, polynomial, kannala_brandt, double_sphere, eucm, mei")->required();
      sub.add_option("--out", a->out, "rig file to write (fslab.rig.v1)")->check(outputPath())->required();
      sub.add_option("--report", a->report, "report JSON")->check(outputPath());
      sub.add_option("--images-left", a->images_left, "left (or only) camera images: files or globs");
      sub.add_option("--images-right", a->images_right, "right camera images: files or globs (alone: the right "
                     "camera only)");
      sub.add_option("--board", a->board, "checkerboard:COLSxROWS:SQUARE_M or "
                     "charuco:COLSxROWS:SQUARE_M:MARKER_M:DICTIONARY");
      sub.add_option("--points-left", a->points_left, "left image points, OpenCV FileStorage image_0..N");
      sub.add_option("--points-right", a->points_right, "right image points");
      sub.add_option("--object-points", a->object_points, "board points, OpenCV FileStorage image_0..N");
      sub.add_option("--image-size", a->image_size, "image size WxH for point files");
      sub.add_option("--polynomial-terms", a->polynomial_terms, "terms of the polynomial model (1..9)")
          ->capture_default_str();
      sub.add_flag("--keep-outliers", a->keep_outliers, "do not drop outlier views nor stereo outlier pairs");
      sub.add_flag("--refine-stereo-intrinsics", a->refine_stereo_intrinsics,
                   "refine the intrinsics in the stereo solve even when stereo outlier pairs were split off "
                   "(by default each camera then keeps its own fit: docs/calibration.md, step 8)");
      return [a] { return runCalibrate(*a); };
    });

}  // namespace
}  // namespace fslab::cli
