// The reprojection residual of one landmark in one camera, for Ceres autodiff (the
// floor-plane rectification paper, section II: "the 2D distance between the predicted
// position and detected one").
//
// Parameters: the reference camera's world_from_reference pose as an Eigen-ordered
// quaternion [x, y, z, w] (ceres::EigenQuaternionManifold) and its position. The
// observing camera sits at a fixed camera_from_reference transform from it (identity in
// independent mode; the rig's calibrated relation in joint mode):
//   point_in_ref = R^T (X_world - position),  point_in_cam = R_cr point_in_ref + t_cr,
//   residual     = project(point_in_cam) - observed      (px).
#pragma once

#include <ceres/ceres.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/camera/camera_model.h"
#include "core/camera/camera_model_impl.h"

namespace fslab {

class ReprojectionCost {
 public:
  ReprojectionCost(const CameraModel& model, const Eigen::Vector3d& point_in_world,
                   const Eigen::Vector2d& observed, const Eigen::Quaterniond& cam_from_ref_q,
                   const Eigen::Vector3d& cam_from_ref_t)
      : model_(model),
        limits_(camera_detail::computeLimits(model)),
        point_in_world_(point_in_world),
        observed_(observed),
        cam_from_ref_q_(cam_from_ref_q),
        cam_from_ref_t_(cam_from_ref_t) {}

  template <typename T>
  bool operator()(const T* world_from_ref_q, const T* world_from_ref_p, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(world_from_ref_q);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(world_from_ref_p);
    const Eigen::Matrix<T, 3, 1> point_in_ref =
        q.conjugate() * (point_in_world_.cast<T>() - p);
    const Eigen::Matrix<T, 3, 1> point_in_cam =
        cam_from_ref_q_.cast<T>() * point_in_ref + cam_from_ref_t_.cast<T>();
    T pixel[2];
    if (!projectT(model_, limits_, point_in_cam.data(), pixel)) return false;
    residual[0] = pixel[0] - T(observed_.x());
    residual[1] = pixel[1] - T(observed_.y());
    return true;
  }

  static ceres::CostFunction* create(const CameraModel& model,
                                     const Eigen::Vector3d& point_in_world,
                                     const Eigen::Vector2d& observed,
                                     const Eigen::Quaterniond& cam_from_ref_q,
                                     const Eigen::Vector3d& cam_from_ref_t) {
    return new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 4, 3>(new ReprojectionCost(
        model, point_in_world, observed, cam_from_ref_q, cam_from_ref_t));
  }

 private:
  CameraModel model_;
  camera_detail::Limits limits_;  // the model's per-call constants, computed once
  Eigen::Vector3d point_in_world_;
  Eigen::Vector2d observed_;
  Eigen::Quaterniond cam_from_ref_q_;
  Eigen::Vector3d cam_from_ref_t_;
};

}  // namespace fslab
