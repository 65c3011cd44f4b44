// Rig pose from known landmarks (seed 000, section II): the poses of the fisheye
// cameras are refined so that the landmarks' known 3D positions, projected through the
// calibrated fisheye models, land on their observed pixels.
//
// Conventions (spec, "Conventions"): a pose is world_from_camera,
//   X_world = R * X_cam + position,
// and a residual is predicted - observed, in pixels of the camera's image.
//
// Two modes:
//   independent  every camera gets its own 6-DoF pose from its own observations
//                (each needs >= min_landmarks landmarks, not collinear);
//   joint        the rig's calibrated relation between its cameras (camera_from_reference,
//                taken from the input rig's poses) is kept fixed and one 6-DoF pose of the
//                reference camera ("left", else the first camera) is refined from all
//                cameras' observations.
// A camera without a pose in the rig (or every camera when use_prior is false) first
// gets an initial pose from its landmarks alone (initialPose, absolute_pose.h).
//
// A pose that the landmarks do not determine is an error, never a silent answer: the
// solver's covariance at the solution, scaled to pixel_sigma_px of image noise, must
// stay below max_position_sigma_m / max_orientation_sigma_deg.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera/pose.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"

namespace fslab {

struct PoseOptions {
  // Keep the rig's left-right relation fixed and refine one pose for the rig.
  bool joint = false;
  // Start from the rig's poses (the approximate pose of section II). false: ignore
  // them and start every camera from initialPose().
  bool use_prior = true;
  // Huber loss scale (px): residuals above it count linearly, not quadratically.
  double huber_px = 1.0;
  // A residual above this (px) at the solution flags the observation as an outlier;
  // outliers are dropped and the pose is solved again.
  double outlier_px = 3.0;
  // Rounds of "solve, flag outliers, solve again on the inliers".
  int max_outlier_rounds = 4;
  // Ceres iterations per solve.
  int max_iterations = 100;
  // Fewest inlier landmarks a camera needs (independent mode) or the rig needs over
  // all its cameras (joint mode).
  int min_landmarks = 4;
  // Conditioning check: image noise assumed (px) when turning the solver's covariance
  // into position / orientation uncertainties, and the largest accepted ones.
  double pixel_sigma_px = 1.0;
  double max_position_sigma_m = 0.05;
  double max_orientation_sigma_deg = 1.0;
  // RANSAC on landmark triples for initialPose: hypotheses tried at most, and the pixel
  // distance within which a landmark supports a hypothesis.
  int ransac_max_hypotheses = 2000;
  double ransac_threshold_px = 15.0;

  // Throws InputError naming the option, e.g. "pose options: huber_px: must be > 0".
  void check() const;
};

// One observation's fit at the solution.
struct LandmarkResidual {
  std::string camera;
  std::string landmark_id;
  Eigen::Vector2d observed = Eigen::Vector2d::Zero();
  Eigen::Vector2d predicted = Eigen::Vector2d::Zero();   // valid when `projects`
  Eigen::Vector2d residual = Eigen::Vector2d::Zero();    // predicted - observed, px
  double norm_px = 0.0;
  bool projects = true;  // false: the landmark is outside the camera's field of view
  bool outlier = false;  // not used in the final solve
};

struct CameraFit {
  std::string camera;
  int observations = 0;
  int inliers = 0;
  double rms_px = 0.0;                 // over the inliers
  double position_sigma_m = 0.0;       // largest 1-sigma axis at pixel_sigma_px noise
  double orientation_sigma_deg = 0.0;  // same for the rotation angle
  bool from_initial_pose = false;      // started from initialPose(), not the rig's pose
};

struct PoseResult {
  Rig rig;                                  // the input rig with refined poses
  std::vector<LandmarkResidual> residuals;  // every observation, every camera
  std::vector<CameraFit> cameras;           // one per rig camera (joint mode: the
                                            // sigmas are the rig pose's)
  double rms_px = 0.0;                      // over all inliers
  int iterations = 0;                       // Ceres iterations, summed over solves
  bool converged = false;                   // every final solve converged
};

// Refines the poses of `rig`'s cameras from `observations` (camera name -> landmark id
// -> pixel). Throws InputError when the data cannot determine the poses: too few
// landmarks, collinear landmarks, an ill-conditioned fit, non-finite numbers, ids not
// in `landmarks`, cameras not in the rig. Messages name the camera.
PoseResult refineRigPose(const Rig& rig, const Landmarks& landmarks,
                         const ObservationSet& observations, const PoseOptions& options = {});

}  // namespace fslab
