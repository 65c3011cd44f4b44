// The floor frame task (core/tasks/floor_frame.h) on the synthetic floor scene: heights
// against the scene's true heights, the pose tracked from the landmarks back to the true
// poses, a pose the landmarks do not bear out (thrown, or kept as the app keeps it), the
// mixed frame's fields, and `fslab-cli floor` writing what the task computes.
#include "core/tasks/floor_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/floor/floor_output.h"
#include "core/floor/height_raster.h"
#include "core/io/floor_params.h"
#include "core/io/mixed_frame.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/tasks/exports.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;

const Scene& floorScene() {
  static const Scene scene = builtinScene("floor");
  return scene;
}

// One render per test binary (a few seconds at 1536^2).
const RenderedScene& rendered() {
  static std::once_flag once;
  static RenderedScene r;
  std::call_once(once, [] { r = renderScene(floorScene()); });
  return r;
}

FloorFrame pairOf(const cv::Mat& left, const cv::Mat& right) {
  FloorFrame frame;
  frame.left = left;
  frame.right = right;
  return frame;
}

FloorParams paperParams() {
  FloorParams p;
  p.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  return p;
}

// The median and 90th percentile of |Y - true height| over the matched samples, and the
// matched share.
struct Errors {
  double median = INFINITY, p90 = INFINITY, matched = 0;
};
Errors errorsOf(const FloorResult& result) {
  std::vector<double> e;
  for (const FloorSample& s : result.samples) {
    if (s.valid) e.push_back(std::abs(s.point.y() - floorScene().heightAt(s.point.x(), s.point.z())));
  }
  Errors out;
  if (e.empty()) return out;
  std::sort(e.begin(), e.end());
  out.median = e[e.size() / 2];
  out.p90 = e[e.size() * 9 / 10];
  out.matched = double(e.size()) / result.samples.size();
  return out;
}

// The rig moved rigidly by 6 cm and 3 degrees: where a tracker starts.
Rig displaced(const Rig& truth) {
  Rig start = truth;
  const Eigen::Quaterniond delta(Eigen::AngleAxisd(3.0 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized()));
  const Eigen::Vector3d pivot = truth.left().pose->position;
  for (RigCamera& cam : start.cameras) {
    cam.pose->position = delta * (cam.pose->position - pivot) + pivot + Eigen::Vector3d(0.04, -0.03, 0.03);
    cam.pose->orientation = delta * cam.pose->orientation;
  }
  return start;
}

double positionError(const Rig& a, const Rig& b) {
  return std::max((a.left().pose->position - b.left().pose->position).norm(),
                  (a.right().pose->position - b.right().pose->position).norm());
}

TEST(FloorFrame, PairGivesTheTrueHeights) {
  const RenderedScene& r = rendered();
  FloorPipeline pipeline;
  const FloorFrameResult out =
      runFloorFrame(pipeline, nullptr, r.rig, pairOf(r.left, r.right), paperParams(), FloorFrameOptions{});
  const Errors e = errorsOf(out.floor);
  EXPECT_LE(e.median, 0.002);
  EXPECT_LE(e.p90, 0.006);
  EXPECT_GT(e.matched, 0.8);
  EXPECT_EQ(out.validSamples(), std::size_t(std::lround(e.matched * out.floor.samples.size())));
  EXPECT_NEAR(out.floor.rect->psize(), 0.00259, 0.00002);  // the CLI's psize on this scene
  EXPECT_FALSE(out.pose);
  EXPECT_EQ(positionError(out.rig, r.rig), 0.0);
  EXPECT_TRUE(out.floor_warnings.empty()) << out.floor_warnings.front().code;
}

// Section II: from 6 cm and 3 degrees off, the exact observations give the true poses,
// and the heights with them; the next frame starts where this one ended.
TEST(FloorFrame, TracksThePoseFromObservations) {
  const RenderedScene& r = rendered();
  const Rig start = displaced(r.rig);
  ASSERT_GT(positionError(start, r.rig), 0.04);
  PoseTracker tracker(start, r.landmarks);
  FloorPipeline pipeline;
  FloorFrame frame = pairOf(r.left, r.right);
  frame.index = 7;
  frame.observations = &r.observations.cameras;
  int pose_calls = 0;
  FloorFrameOptions options;
  options.on_pose = [&](const PoseResult&) { ++pose_calls; };
  const FloorFrameResult first = runFloorFrame(pipeline, &tracker, start, frame, paperParams(), options);
  ASSERT_TRUE(first.pose);
  EXPECT_EQ(pose_calls, 1);
  EXPECT_LT(first.pose->rms_px, 0.01);
  EXPECT_LT(positionError(first.rig, r.rig), 0.0005);
  EXPECT_LT(positionError(tracker.rig(), r.rig), 0.0005);
  EXPECT_FALSE(first.landmarks_detected);  // given, not detected
  const Errors e = errorsOf(first.floor);
  EXPECT_LE(e.median, 0.002);
  EXPECT_GT(e.matched, 0.8);
  for (const Warning& w : first.warnings()) EXPECT_EQ(w.frame, std::optional<long>(7)) << w.code;

  const FloorFrameResult second = runFloorFrame(pipeline, &tracker, first.rig, frame, paperParams(), options);
  EXPECT_LT(positionError(second.rig, first.rig), 1e-6) << "started from the first frame's poses";
  EXPECT_LE(errorsOf(second.floor).median, 0.002);
}

// Observations 4 px off in alternating directions: a fit at 0.5 px cannot hold them. The
// CLI's frame throws; the app's keeps the last poses and says why.
TEST(FloorFrame, RejectedPoseThrowsOrKeepsThePoses) {
  const RenderedScene& r = rendered();
  ObservationSet noisy = r.observations.cameras;
  int k = 0;
  for (auto& [camera, obs] : noisy)
    for (auto& [id, px] : obs) {
      px += Eigen::Vector2d(k % 2 ? 4.0 : -4.0, k % 3 ? 4.0 : -4.0);
      ++k;
    }
  DetectOptions detect;
  detect.pose.max_rms_px = 0.5;
  FloorFrame frame = pairOf(r.left, r.right);
  frame.observations = &noisy;
  FloorPipeline pipeline;
  {
    PoseTracker tracker(r.rig, r.landmarks, detect);
    EXPECT_THROW(runFloorFrame(pipeline, &tracker, r.rig, frame, paperParams(), {}), PoseRejected);
  }
  PoseTracker tracker(r.rig, r.landmarks, detect);
  FloorFrameOptions keep;
  keep.keep_poses_on_failure = true;
  const FloorFrameResult out = runFloorFrame(pipeline, &tracker, r.rig, frame, paperParams(), keep);
  EXPECT_FALSE(out.pose);
  EXPECT_FALSE(out.pose_error.empty());
  EXPECT_TRUE(out.pose_warnings.empty());
  EXPECT_EQ(positionError(out.rig, r.rig), 0.0) << "measured with the last (here: the start) poses";
  EXPECT_LE(errorsOf(out.floor).median, 0.002);
}

// One camera's mixed frame: the markers are found in the fields shown at full size, and
// the heights are the pair's at half the rows.
TEST(FloorFrame, MixedFieldsWithDetectedLandmarks) {
  const RenderedScene& r = rendered();
  const Fields fields = splitMixedFrame(makeMixedFrame(r.left, r.right), false);
  ASSERT_EQ(fields.left.rows, r.left.rows / 2);
  const Rig start = displaced(r.rig);
  PoseTracker tracker(start, r.landmarks);
  FloorPipeline pipeline;
  FloorFrame frame = pairOf(fields.left, fields.right);
  frame.fields = true;
  const FloorFrameResult out = runFloorFrame(pipeline, &tracker, start, frame, paperParams(), {});
  ASSERT_TRUE(out.pose);
  ASSERT_TRUE(out.landmarks_detected);
  EXPECT_GE(*out.landmarks_detected, 8u);
  EXPECT_LT(positionError(out.rig, r.rig), 0.005);
  const Errors e = errorsOf(out.floor);
  EXPECT_LE(e.median, 0.004);
  EXPECT_GT(e.matched, 0.4);
}

TEST(FloorFrame, ConfigureErrorNamesTheInputs) {
  const RenderedScene& r = rendered();
  FloorParams params = paperParams();
  params.target_area.center = Eigen::Vector3d(-0.4, 0.0, -30.0);  // neither camera sees it
  FloorPipeline pipeline;
  FloorFrameOptions options;
  options.configure_context = "far.json with rig.json: ";
  try {
    runFloorFrame(pipeline, nullptr, r.rig, pairOf(r.left, r.right), params, options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("far.json with rig.json: ", 0), 0u) << e.what();
  }
}

// `fslab-cli floor` on the same pair writes the files the task's result gives through
// the exports table, byte for byte.
TEST(FloorFrame, CliWritesTheTaskResult) {
  const RenderedScene& r = rendered();
  const fs::path dir = fs::temp_directory_path() / ("fslab_floor_frame_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeRenderedScene(dir / "scene", floorScene(), r);
  // The images as the CLI reads them back (PNG is lossless).
  const cv::Mat left = cv::imread((dir / "scene/left.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread((dir / "scene/right.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(cv::norm(left, r.left, cv::NORM_INF), 0.0);
  const std::string cmd = std::string(FSLAB_CLI) + " floor --rig " + (dir / "scene/rig.json").string() + " --left " +
                          (dir / "scene/left.png").string() + " --right " + (dir / "scene/right.png").string() +
                          " --out " + (dir / "cli-heights.csv").string() + " --grid-out " +
                          (dir / "cli-grid.csv").string() + " --disparity " + (dir / "cli-disparity.png").string() +
                          " --points-out " + (dir / "cli-points.ply").string() + " --raster " +
                          (dir / "cli-raster.png").string() + " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  FloorPipeline pipeline;
  FloorFrameOptions options;
  options.run.dense = true;  // --disparity
  options.run.grid = true;   // --grid-out
  const FloorFrameResult out =
      runFloorFrame(pipeline, nullptr, readRig(dir / "scene/rig.json"), pairOf(left, right), paperParams(), options);
  const FloorParams params = paperParams();
  const std::string heights = floorHeightsCsv(out.floor);
  const FloorExportSource source{out.floor, params, heights};
  for (const auto& [id, cli] : {std::pair<std::string, std::string>{"heights", "cli-heights.csv"},
                                {"grid", "cli-grid.csv"},
                                {"disparity", "cli-disparity.png"},
                                {"points", "cli-points.ply"},
                                {"raster", "cli-raster.png"}}) {
    const ExportSpec<FloorExportSource>& spec = exportSpec(floorExports(), id);
    spec.writeAt(source, dir / ("task-" + spec.file_name));
    EXPECT_EQ(readFile(dir / ("task-" + spec.file_name)), readFile(dir / cli)) << id;
  }
  // The raster's YAML names its own PNG; otherwise the same.
  const std::string task_yaml = readFile(dir / "task-raster.yaml"), cli_yaml = readFile(dir / "cli-raster.yaml");
  EXPECT_NE(task_yaml.find("image: \"task-raster.png\"\n"), std::string::npos);
  EXPECT_EQ(heightRasterYaml(heightRaster(*out.floor.grid, OutputFrame::kFslab), "cli-raster.png"), cli_yaml);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fslab
