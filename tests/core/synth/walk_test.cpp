// The built-in walk (core/synth/walk.h): the motion the issue asks for (>= 2 m forward,
// pitch and roll +-3 degrees, height +-2 cm, 30 fps, 60+ frames), and the folder it writes
// read back by the readers `fslab-cli map` uses (a small render: 3 frames of 64 px).
#include "core/synth/walk.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/io/poses.h"
#include "core/io/recording.h"
#include "core/io/rig.h"
#include "core/util/error.h"
#include "tests/support/files.h"

namespace fslab {
namespace {

TEST(Walk, MovesAsABiped) {
  const WalkOptions o;
  EXPECT_GE(o.frames, 60);
  EXPECT_EQ(o.fps, 30);
  double max_pitch = 0, max_roll = 0, min_y = 1, max_y = -1;
  for (long k = 0; k < o.frames; ++k) {
    const Pose p = walkRigPose(o, k);
    const Eigen::Vector3d forward = p.orientation * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d right = p.orientation * Eigen::Vector3d::UnitX();
    max_pitch = std::max(max_pitch, std::abs(std::asin(forward.y())) * 180 / M_PI);
    max_roll = std::max(max_roll, std::abs(std::asin(right.y())) * 180 / M_PI);
    min_y = std::min(min_y, p.position.y());
    max_y = std::max(max_y, p.position.y());
  }
  EXPECT_NEAR(max_pitch, 3.0, 0.05);
  EXPECT_NEAR(max_roll, 3.0, 0.1);
  EXPECT_NEAR(max_y - min_y, 0.04, 0.002);  // +-2 cm
  EXPECT_GE(walkRigPose(o, o.frames - 1).position.z() - walkRigPose(o, 0).position.z(), 2.0);
  // The left camera's pose is the rig's times the rig file's.
  const Scene s = walkScene(o);
  const Pose left = walkLeftPose(s, o, 17), rig = walkRigPose(o, 17);
  const Eigen::Vector3d in_left(0.1, -0.2, 1.5);
  EXPECT_LT((left.worldFromCam(in_left) - rig.worldFromCam(s.rig.left().pose->worldFromCam(in_left))).norm(), 1e-12);
}

TEST(Walk, WritesARecordingWithItsTruth) {
  WalkOptions o;
  o.frames = 3;
  o.image_size = 64;
  const auto dir = testing::freshTempDir("walk-test") / "walk";
  writeWalkRecording(dir, o);
  const Recording rec = readRecording(dir);
  ASSERT_EQ(rec.frames.size(), 3u);
  EXPECT_FALSE(rec.mixed);
  EXPECT_EQ(rec.frames[2].t_left_ns - rec.frames[0].t_left_ns, 66666667);
  const PoseTrack poses = readPoses(dir / "poses.csv");
  ASSERT_EQ(poses.size(), 3u);
  const Scene s = walkScene(o);
  for (const auto& [k, p] : poses) {
    EXPECT_LT((p.position - walkLeftPose(s, o, k).position).norm(), 1e-8);
    EXPECT_LT(p.orientation.angularDistance(walkLeftPose(s, o, k).orientation), 1e-8);
  }
  const Rig rig = readRig(dir / "rig.json");
  EXPECT_EQ(rig.left().width, 64);
  EXPECT_LT((rig.left().pose->position - Eigen::Vector3d(0.06, 0.6, 0)).norm(), 1e-12);
  EXPECT_EQ(readFloorParams(dir / "floor.json").target_area.length, walkFloorParams().target_area.length);
  EXPECT_THROW(walkScene(WalkOptions{0}), InputError);
}

}  // namespace
}  // namespace fslab
