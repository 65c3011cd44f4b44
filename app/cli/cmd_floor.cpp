// fslab-cli floor: floor heights around the foothold (seed 000) for one stereo pair or
// every frame of a recording.
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "app/cli/command.h"
#include "app/cli/report.h"
#include "core/floor/floor_output.h"
#include "core/floor/floor_pipeline.h"
#include "core/io/floor_params.h"
#include "core/io/image_io.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/pose/pose_estimator.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab::cli {
namespace {

struct FloorArgs {
  std::string rig, left, right, recording, params, landmarks, observations;
  std::string rig_out, out, grid_out, report;
  std::string rectified_left, rectified_right, disparity;
};

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int runFloor(const FloorArgs& a) {
  if (!a.recording.empty()) throw InputError("--recording: not available in this build yet");
  if (a.left.empty() || a.right.empty()) throw InputError("give --left and --right (or --recording)");
  if (!a.observations.empty() && a.landmarks.empty())
    throw InputError("--observations needs --landmarks");

  Report report("floor");
  Rig rig = readRig(a.rig);
  report.addInput("rig", a.rig);
  rig.left();  // throws unless the rig is a stereo rig
  rig.right();
  FloorParams params;
  if (!a.params.empty()) {
    params = readFloorParams(a.params);
    report.addInput("params", a.params);
  } else {
    // The spec's example: seed 000's target area.
    params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  }
  params.check();

  const cv::Mat left_image = readImage(a.left);
  const cv::Mat right_image = readImage(a.right);
  report.addInput("left", a.left);
  report.addInput("right", a.right);

  // Section II: refine the approximate poses from the landmarks first.
  if (!a.landmarks.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    const Landmarks landmarks = readLandmarks(a.landmarks);
    report.addInput("landmarks", a.landmarks);
    if (a.observations.empty())
      throw InputError("--landmarks without --observations: marker detection is not available in this build yet");
    const Observations obs = readObservations(a.observations);
    report.addInput("observations", a.observations);
    PoseResult pose = refineRigPose(rig, landmarks, obs.cameras, PoseOptions{});
    rig = pose.rig;
    report.results()["pose_rms_px"] = pose.rms_px;
    report.addTiming("pose", msSince(t0));
  }

  FloorPipeline pipeline;
  pipeline.configure(rig.left(), rig.right(), params);
  FloorRunOptions run;
  run.dense = !a.disparity.empty();
  run.grid = !a.grid_out.empty();
  const FloorResult result = pipeline.process(left_image, right_image, run);
  const FloorRectification& rect = *result.rect;

  // Everything is computed: now write, each file atomically.
  std::string csv = floorCsvHeader(false);
  appendFloorCsvRows(&csv, result.samples);
  writeFileAtomic(a.out, csv);
  if (result.grid) writeFileAtomic(a.grid_out, heightGridCsv(*result.grid));
  if (!a.rectified_left.empty()) writePngAtomic(a.rectified_left, result.rect_left);
  if (!a.rectified_right.empty()) writePngAtomic(a.rectified_right, result.rect_right);
  if (!a.disparity.empty()) writePngAtomic(a.disparity, disparityImage(result.disparity, params.searchRangePx()));
  if (!a.rig_out.empty()) writeRig(a.rig_out, rig);

  size_t valid = 0;
  for (const FloorSample& s : result.samples) valid += s.valid;
  std::cerr << "floor: psize " << rect.psize() * 1000.0 << " mm, rectified " << rect.width() << "x"
            << rect.height() << " px, search +-" << params.searchRangePx() << " px, " << valid << "/"
            << result.samples.size() << " samples matched (" << result.valid_fraction * 100.0 << "%), "
            << result.timings.total_ms << " ms\n";

  report.setParameters(floorParamsToJson(params));
  report.setPoses(rig);
  report.addTiming("maps", result.timings.maps_ms);
  report.addTiming("rectify", result.timings.rectify_ms);
  report.addTiming("match", result.timings.match_ms);
  report.addTiming("heights", result.timings.heights_ms);
  report.addTiming("total", result.timings.total_ms);
  auto& r = report.results();
  r["psize"] = rect.psize();
  r["rectified_size"] = {rect.width(), rect.height()};
  r["search_range_px"] = params.searchRangePx();
  r["valid_fraction"] = result.valid_fraction;
  r["samples"] = result.samples.size();
  r["valid_samples"] = valid;
  report.write(a.report);
  return 0;
}

const bool registered = registerCommand(
    "floor", "Floor heights in the target area from a fisheye stereo pair (seed 000)",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<FloorArgs>();
      sub.add_option("--rig", a->rig, "rig file (fslab.rig.v1)")->required();
      sub.add_option("--left", a->left, "left fisheye image");
      sub.add_option("--right", a->right, "right fisheye image");
      sub.add_option("--recording", a->recording, "recording folder instead of --left/--right");
      sub.add_option("--params", a->params, "floor parameters (fslab.floor.v1)");
      sub.add_option("--landmarks", a->landmarks, "landmarks: refine the rig's poses first");
      sub.add_option("--observations", a->observations, "landmark observations (else detected)");
      sub.add_option("--rig-out", a->rig_out, "write the rig with the poses used");
      sub.add_option("--out", a->out, "heights CSV")->required();
      sub.add_option("--grid-out", a->grid_out, "world-grid height map CSV");
      sub.add_option("--report", a->report, "report JSON");
      sub.add_option("--rectified-left", a->rectified_left, "left rectified image PNG");
      sub.add_option("--rectified-right", a->rectified_right, "right rectified image PNG");
      sub.add_option("--disparity", a->disparity, "disparity image PNG (seed 000 Fig. 8(c))");
      return [a] { return runFloor(*a); };
    });

}  // namespace
}  // namespace fslab::cli
