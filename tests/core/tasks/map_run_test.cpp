// The fused floor map over the built-in walk (core/synth/walk.h) against its truth, the
// goal of the fused map (docs/algorithms.md, "Fused floor map"): 66 frames at 640 px of a
// rig walking 2.2 m over a step and a ramp with +-3 degree pitch and roll and +-2 cm bob,
// each frame moved by its truth pose (POSES.csv), fused:
// - p90 of |height - truth| over the cells seen >= 5 times <= 1 mm, better than any
//   single frame's own p90 (that frame's cells alone);
// - >= 95 % of the walked corridor covered by such cells: the corridor is the cells
//   inside the target area (moved by the truth poses) and seen by both cameras in at
//   least 5 frames, where a reliable height is possible at all.
// Cells within 2 cm of a vertical face (the step's two, the ramp's end) are left out of
// the error: a cell across a face has no one true height.
// And the CLI writes, byte for byte, the CSV the task computes.
#include "core/tasks/map_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sys/wait.h>
#include <set>

#include <gtest/gtest.h>

#include "core/io/poses.h"
#include "core/io/recording.h"
#include "core/synth/raycast.h"
#include "core/synth/renderer.h"
#include "core/util/error.h"
#include "core/synth/walk.h"
#include "tests/support/files.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;

double p90(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(0.9 * (v.size() - 1))];
}

bool nearFace(double z) {
  for (double face : {1.6, 2.2, 3.1})
    if (std::abs(z - face) < 0.02) return true;
  return false;
}

class WalkMap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::freshTempDir("map-run-test") / "walk");
    writeWalkRecording(*dir_, options_);
  }
  static void TearDownTestSuite() { delete dir_; }
  static inline WalkOptions options_;
  static inline fs::path* dir_ = nullptr;
};

TEST_F(WalkMap, FusedHeightsMeetTheGoal) {
  const Scene world = walkScene(options_);
  const Rig rig = readRig(*dir_ / "rig.json");
  const FloorParams params = readFloorParams(*dir_ / "floor.json");
  const PoseTrack poses = readPoses(*dir_ / "poses.csv");
  const Recording rec = readRecording(*dir_);
  ASSERT_EQ(rec.frames.size(), std::size_t(options_.frames));
  // The walk: >= 2 m forward at 30 fps, 60+ frames.
  EXPECT_GE(poses.rbegin()->second.position.z() - poses.begin()->second.position.z(), 2.0);

  MapRunOptions options;
  MapRun run(rig, params, options);
  double best_frame_p90 = 1e9;
  double ms = 0;
  for (const RecordingFrame& f : rec.frames) {
    const FloorFrame frame = readFloorFrame(rig, f.left, f.right, {}, false, f.index);
    const MapRunFrame r = run.addFrame(frame, &poses.at(f.index));
    ms += r.floor_ms + r.fuse_ms;
    EXPECT_GT(r.valid_fraction, 0.7) << "frame " << f.index;  // 0.77..0.9 measured
    if (f.index % 10 == 0) {
      // Every 10th frame alone: the same task fusing that one frame (min_count 1).
      MapRunOptions one = options;
      one.map.min_count = 1;
      MapRun alone(rig, params, one);
      alone.addFrame(frame, &poses.at(f.index));
      std::vector<double> errors;
      for (const MapCell& c : alone.map().cells())
        if (!nearFace(c.center_xz.y()))
          errors.push_back(std::abs(c.height - world.heightAt(c.center_xz.x(), c.center_xz.y())));
      best_frame_p90 = std::min(best_frame_p90, p90(errors));
    }
  }
  std::vector<double> errors;
  std::set<std::pair<int, int>> reliable;
  for (const MapCell& c : run.map().cells()) {
    if (!c.reliable) continue;
    reliable.insert({c.ix, c.iz});
    if (!nearFace(c.center_xz.y()))
      errors.push_back(std::abs(c.height - world.heightAt(c.center_xz.x(), c.center_xz.y())));
  }
  // The corridor: cells whose centre is inside the moved target area and seen by both
  // cameras (no surface nearer on the ray: a cell just behind the step's or the ramp's
  // drop is hidden from a rig that looks forward) in >= 5 frames.
  const double cell = options.map.cell;
  const TargetArea& ta = params.target_area;
  const SceneRaycaster raycaster(world);
  std::map<std::pair<int, int>, int> inside;
  for (int ix = -30; ix < 30; ++ix)
    for (int iz = 0; iz < 200; ++iz) inside[{ix, iz}] = 0;
  for (const auto& [k, left] : poses) {
    const Pose rig_pose = walkRigPose(options_, k);
    const Eigen::Vector3d right_position = rig_pose.worldFromCam(rig.right().pose->position);
    for (auto& [key, n] : inside) {
      const double x = (key.first + 0.5) * cell, z = (key.second + 0.5) * cell;
      const Eigen::Vector3d local = rig_pose.camFromWorld(Eigen::Vector3d(x, 0, z)) - ta.center;
      if (!(std::abs(local.x()) <= ta.width / 2 && std::abs(local.z()) <= ta.length / 2)) continue;
      const Eigen::Vector3d point(x, world.heightAt(x, z), z);
      bool visible = true;
      for (const Eigen::Vector3d& origin : {left.position, right_position}) {
        SurfaceHit hit;
        const double distance = (point - origin).norm();
        if (raycaster.cast(origin, (point - origin) / distance, &hit) && hit.t < distance - 0.005) visible = false;
      }
      n += visible;
    }
  }
  std::size_t corridor = 0, covered = 0;
  for (const auto& [key, n] : inside) {
    if (n < options.map.min_count) continue;
    ++corridor;
    covered += reliable.count(key);
  }
  const double fused_p90 = p90(errors);
  const double coverage = double(covered) / double(corridor);
  std::printf("walk: %zu cells, %zu reliable; fused p90 %.3f mm over %zu cells (best single frame of every 10th: "
              "%.3f mm); corridor %zu cells, covered %.1f %%; %.1f ms/frame (floor + fuse)\n",
              run.map().size(), reliable.size(), fused_p90 * 1e3, errors.size(), best_frame_p90 * 1e3, corridor,
              100 * coverage, ms / rec.frames.size());
  // The CLI writes what the task computed, and a raster of the reliable cells.
  const fs::path out = dir_->parent_path();
  const std::string d = dir_->string();
  const std::string cmd = std::string(FSLAB_CLI) + " map --rig " + d + "/rig.json --recording " + d + " --poses " + d +
                          "/poses.csv --params " + d + "/floor.json --cell 0.02 --out " + (out / "map.csv").string() +
                          " --raster " + (out / "map.png").string() + " --report " + (out / "map.json").string() +
                          " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_EQ(testing::slurp(out / "map.csv"), heightMapCsv(run.map().cells()));
  EXPECT_TRUE(fs::exists(out / "map.yaml"));
  EXPECT_LE(fused_p90, 0.001);
  EXPECT_LT(fused_p90, best_frame_p90);
  EXPECT_GE(coverage, 0.95);
}

TEST_F(WalkMap, TheCliRefusesWhatItCannotUse) {
  const std::string d = dir_->string(), out = (dir_->parent_path() / "refused.csv").string();
  const std::string base = std::string(FSLAB_CLI) + " map --rig " + d + "/rig.json --recording " + d +
                           " --params " + d + "/floor.json --out " + out;
  auto rc = [](const std::string& cmd) {
    const int status = std::system((cmd + " 2>/dev/null").c_str());
    return WEXITSTATUS(status);
  };
  const std::string poses = " --poses " + d + "/poses.csv";
  EXPECT_EQ(rc(base + " --cell 0.02"), 2);  // neither --poses nor --landmarks
  EXPECT_EQ(rc(base + " --cell 0.02" + poses + " --landmarks " + d + "/poses.csv"), 2);
  EXPECT_EQ(rc(base + poses), 2);  // --cell is required
  EXPECT_EQ(rc(base + poses + " --cell 0"), 2);
  // A frame without a pose: refused before any frame is measured.
  const std::string text = testing::slurp(*dir_ / "poses.csv");
  const fs::path partial = dir_->parent_path() / "partial.csv";
  std::ofstream(partial) << text.substr(0, text.rfind('\n', text.size() - 2) + 1);
  EXPECT_EQ(rc(base + " --cell 0.02 --poses " + partial.string()), 2);
  EXPECT_FALSE(fs::exists(out));
}

// With --landmarks: the poses tracked from the floor scene's markers (section II) give the
// map the truth poses give, within the pose's error. Two frames of the one pair: the
// target area is the world's (the rig file's poses are the truth), so both maps lie where
// the floor is.
TEST(MapRun, TrackedPosesGiveTheMapTheTruthGives) {
  const Scene scene = builtinScene("floor");
  const RenderedScene r = renderScene(scene);
  FloorFrame frame;
  frame.left = r.left;
  frame.right = r.right;
  FloorParams params;
  params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  MapRunOptions options;
  options.map.min_count = 2;
  PoseTracker tracker(r.rig, r.landmarks);
  MapRun tracked(r.rig, params, options, &tracker), given(r.rig, params, options);
  for (long k = 0; k < 2; ++k) {
    frame.index = k;
    const MapRunFrame t = tracked.addFrame(frame);
    ASSERT_TRUE(t.pose);
    EXPECT_LT(t.pose->rms_px, 1.0);
    EXPECT_LT((t.world_from_left.position - r.rig.left().pose->position).norm(), 0.005);
    given.addFrame(frame, &*r.rig.left().pose);
  }
  std::map<std::pair<int, int>, double> truth_map;
  for (const MapCell& c : given.map().cells()) truth_map[{c.ix, c.iz}] = c.height;
  std::vector<double> differences;
  for (const MapCell& c : tracked.map().cells())
    if (truth_map.count({c.ix, c.iz})) differences.push_back(std::abs(c.height - truth_map.at({c.ix, c.iz})));
  ASSERT_GT(differences.size(), 900u);
  EXPECT_LT(p90(differences), 0.0015);  // 0.69 mm measured
  EXPECT_THROW(given.addFrame(frame), InputError);  // no pose and no tracker
}

}  // namespace
}  // namespace fslab
