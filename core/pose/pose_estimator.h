// Rig pose from known landmarks (the floor-plane rectification paper, section II): the
// poses of the fisheye cameras are refined so that the landmarks' known 3D positions,
// projected through the calibrated fisheye models, land on their observed pixels.
//
// Conventions (spec, "Conventions"): a pose is world_from_camera,
//   X_world = R * X_cam + position,
// and a residual is predicted - observed, in pixels of the camera's image.
//
// Two modes:
//   joint        (the default) the rig's calibrated relation between its cameras
//                (camera_from_reference, taken from the rig's poses) is kept fixed and
//                one 6-DoF pose of the reference camera ("left", else the first camera)
//                is refined from all cameras' observations;
//   independent  every camera gets its own 6-DoF pose from its own observations
//                (each needs >= min_landmarks landmarks, not collinear).
// Joint is the default because heights hang on the left-right relation and a stereo
// calibration knows it far better than a dozen landmarks do (docs/quality.md, "Pose":
// measured on the synthetic floor scene).
// A camera without a pose in the rig (or every camera when use_prior is false) first
// gets an initial pose from its landmarks alone (initialPose, absolute_pose.h).
//
// A result is only returned when it is good (docs/quality.md, "Pose"):
//  - a pose that the landmarks do not determine is an InputError: the solver's
//    covariance at the solution, scaled to pixel_sigma_px of image noise, must stay
//    below max_position_sigma_m / max_orientation_sigma_deg;
//  - a fit that does not agree with the observations is a PoseRejected (an InputError
//    holding the result): every camera must keep at least min_landmarks inliers and its
//    rms over all its observations must stay within max_rms_px. In joint mode this is
//    how a rig whose left-right relation is off shows: one pose cannot fit both cameras.
// And a result says what it changed: the left-right relation the solve ends with is
// compared with the rig's (RelationChange); beyond the calibration's own uncertainty
// (relation_tolerance_*) it is a warning. In joint mode, where the relation is kept,
// independent solves are run beside the joint one to measure how far the landmarks
// would move it.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera/pose.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/util/error.h"

namespace fslab {

struct PoseOptions {
  // Keep the rig's left-right relation fixed and refine one pose for the rig.
  bool joint = true;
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
  // Fewest landmarks a solve needs (each camera's in independent mode, all cameras'
  // together in joint mode), and fewest inliers every camera must keep at the solution
  // (both modes), else the solve is rejected.
  int min_landmarks = 4;
  // Largest accepted rms (px) of a camera's residuals over all its observations, the
  // outliers included; above it the solve is rejected.
  double max_rms_px = 3.0;
  // What the rig's left-right relation is assumed to be good to (a stereo calibration:
  // the rig file carries no uncertainty of its own). A solve that ends with a relation
  // further from the rig's than this (either figure) warns ("relation_changed" in
  // independent mode, "relation_disagrees" in joint mode when the landmarks also
  // disagree beyond 3 sigma of the independent solves).
  double relation_tolerance_m = 0.001;
  double relation_tolerance_deg = 0.02;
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
  int outside_view = 0;                // observations that do not project at the solution
  double rms_px = 0.0;                 // over the inliers
  double rms_all_px = 0.0;             // over all observations that project, outliers too
  double position_sigma_m = 0.0;       // largest 1-sigma axis at pixel_sigma_px noise
  double orientation_sigma_deg = 0.0;  // same for the rotation angle
  bool from_initial_pose = false;      // started from initialPose(), not the rig's pose
};

// How far a solve moves one camera relative to the reference camera, against the
// relation of the rig's poses: camera_from_reference after versus before.
struct RelationChange {
  std::string camera, reference;
  double translation_m = 0.0;  // distance between the camera's positions in the reference frame
  double rotation_deg = 0.0;   // angle of the rotation between the two relations
  double baseline_m = 0.0;     // the rig's distance between the two cameras
  // 1 sigma of that change from the independent solves alone (their covariances, at the
  // noise their residuals show): a change well beyond it is not landmark noise.
  double translation_sigma_m = 0.0, rotation_sigma_deg = 0.0;
  // true: independent mode, the result holds the changed relation. false: joint mode,
  // the result keeps the rig's relation and this is what independent solves would do.
  bool applied = false;
};

// A result out of the ordinary that is still returned (docs/quality.md, "Pose"):
//   relation_changed    independent solves changed the relation beyond the tolerance
//   relation_disagrees  joint mode: the landmarks would move the relation beyond the
//                       tolerance and beyond 3 sigma of the independent solves
//   relation_unchecked  joint mode: a camera's landmarks alone do not determine its
//                       pose, so the relation could not be checked
struct PoseWarning {
  std::string code;     // stable, for scripts
  std::string message;  // what is out of the ordinary and what to do
};

struct PoseResult {
  bool joint = true;                        // the mode solved in (PoseOptions::joint)
  Rig rig;                                  // the input rig with refined poses
  std::vector<LandmarkResidual> residuals;  // every observation, every camera
  std::vector<CameraFit> cameras;           // one per rig camera (joint mode: the
                                            // sigmas are the rig pose's)
  double rms_px = 0.0;                      // over all inliers
  double rms_all_px = 0.0;                  // over all observations that project
  int iterations = 0;                       // Ceres iterations, summed over solves
  bool converged = false;                   // every final solve converged
  std::vector<RelationChange> relation_changes;  // one per non-reference camera, when
                                                 // both have poses to compare
  std::vector<PoseWarning> warnings;
};

// A solve whose fit the observations do not bear out (a camera with fewer than
// min_landmarks inliers, or its rms over all observations above max_rms_px). The
// message names each such camera, its inliers and rms, and what to do; result() is
// the rejected solve, for showing (never for use).
class PoseRejected : public InputError {
 public:
  PoseRejected(const std::string& message, PoseResult result)
      : InputError(message), result_(std::make_shared<const PoseResult>(std::move(result))) {}
  const PoseResult& result() const { return *result_; }

 private:
  std::shared_ptr<const PoseResult> result_;  // shared: exceptions are copied
};

// Refines the poses of `rig`'s cameras from `observations` (camera name -> landmark id
// -> pixel). `relation` is the rig whose poses give the calibrated left-right relation
// (kept in joint mode, compared with in both); null: `rig` itself. A tracker passes the
// rig it started from, so that frame after frame the relation is the calibration's.
// Throws InputError when the data cannot determine the poses: too few landmarks,
// collinear landmarks, an ill-conditioned fit, non-finite numbers, ids not in
// `landmarks`, cameras not in the rig; PoseRejected when the fit is not good. Messages
// name the camera.
PoseResult refineRigPose(const Rig& rig, const Landmarks& landmarks,
                         const ObservationSet& observations, const PoseOptions& options = {},
                         const Rig* relation = nullptr);

}  // namespace fslab
