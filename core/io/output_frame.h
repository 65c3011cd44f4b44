// The frame that exported coordinates are written in (docs/formats.md, "Conventions").
//
// fslab's world is right-handed with +Y up, the floor Y = 0, headings from +Z toward +X.
// ROS (REP 103) is right-handed with +z up: x forward, y left. Looking along fslab's
// heading 0 (+Z), up is +Y and left is +X (+Z x +Y = -X is right), so
//
//   x_ros = Z,  y_ros = X,  z_ros = Y
//
// the cyclic permutation of the axes (determinant +1: a proper rotation, 120 degrees
// about (1, 1, 1)), not a mirror. fslab's heading (from +Z toward +X) is then ROS's yaw
// (from +x toward +y, counter-clockwise seen from above).
#pragma once

#include <Eigen/Core>

namespace fslab {

enum class OutputFrame {
  kFslab,   // fslab's world: +Y up (the default)
  kRosZUp,  // fslab-cli's --z-up: x = Z, y = X, z = Y
};

// A point (or direction) of fslab's world in `frame`.
template <typename T>
Eigen::Matrix<T, 3, 1> inOutputFrame(OutputFrame frame, const Eigen::Matrix<T, 3, 1>& world) {
  if (frame == OutputFrame::kFslab) return world;
  return {world.z(), world.x(), world.y()};
}

}  // namespace fslab
