// Camera poses. Convention (spec, "Conventions"): a pose is world_from_camera;
// `position` is the optical centre in world coordinates and `orientation` the unit
// quaternion rotating camera-frame vectors into the world frame:
//   X_world = orientation * X_cam + position.
// World: right-handed, +Y up, base plane Y = 0. Camera (OpenCV): +x right, +y down,
// +z along the optical axis. In files the quaternion is written [w, x, y, z].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fslab {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  Eigen::Vector3d worldFromCam(const Eigen::Vector3d& point_in_cam) const {
    return orientation * point_in_cam + position;
  }
  Eigen::Vector3d camFromWorld(const Eigen::Vector3d& point_in_world) const {
    return orientation.conjugate() * (point_in_world - position);
  }
  // Directions (no translation).
  Eigen::Vector3d rayToWorld(const Eigen::Vector3d& ray_in_cam) const {
    return orientation * ray_in_cam;
  }
  Eigen::Vector3d rayToCam(const Eigen::Vector3d& ray_in_world) const {
    return orientation.conjugate() * ray_in_world;
  }
};

}  // namespace fslab
