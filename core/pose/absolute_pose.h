// A camera's pose from known landmarks alone, with no prior (the start for
// refineRigPose when the rig has no pose): RANSAC over landmark triples, each solved by
// P3P on the triple's bearing rays.
//
// Fisheye rays may point more than 90 degrees off the optical axis, where a pinhole
// normalisation (x/z, y/z) does not exist. Each triple is therefore solved in a virtual
// pinhole camera turned toward the triple's mean ray (triples spread wider than
// 2 * kMaxOffAxisDeg are skipped), and the solution is turned back into the real
// camera's frame. Hypotheses are scored by pixel distance through the camera's model.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera/pose.h"
#include "core/io/rig.h"
#include "core/pose/pose_estimator.h"

namespace fslab {

// A landmark's known world position and where one camera sees it.
struct PointObservation {
  std::string landmark_id;
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

// world_from_camera of `camera` from its observations (unrefined: the best RANSAC
// hypothesis). Throws InputError naming the camera when fewer than
// options.min_landmarks observations agree on any hypothesis.
Pose initialPose(const RigCamera& camera, const std::vector<PointObservation>& observations,
                 const PoseOptions& options = {});

}  // namespace fslab
