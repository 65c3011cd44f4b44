// A recording's poses from outside (a motion capture system, a robot's odometry):
// POSES.csv (docs/formats.md, "Poses — CSV"), read by `fslab-cli map --poses`.
//
// Header `index,px,py,pz,qw,qx,qy,qz`, one row per recording frame index (frames.csv's
// `index`): the left camera's world_from_camera (core/camera/pose.h) at that frame,
// position in metres, the quaternion [w, x, y, z]. Rows may come in any order and may
// name frames the recording does not hold; an index twice is refused.
//
// A quaternion whose norm is within kPoseQuaternionTolerance of 1 is normalised (a file
// written with 6 decimals is off by ~1e-6); one further off is refused: it is not a
// rotation, and normalising it would hide a broken writer or a column swap.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "core/camera/pose.h"

namespace fslab {

inline constexpr double kPoseQuaternionTolerance = 1e-3;

// Frame index -> the left camera's world_from_camera.
using PoseTrack = std::map<long, Pose>;

// Throws InputError naming the file and line: a wrong header, a row with another number of
// fields, an index that is not an integer in 0..limits::kMaxFrameIndex or appears twice, a
// number that is not finite, a quaternion too far from unit length.
PoseTrack readPoses(const std::filesystem::path& path);

// The file's text, 9 decimals (nm; quaternions ~1e-9), rows in index order.
std::string posesCsv(const PoseTrack& poses);

}  // namespace fslab
