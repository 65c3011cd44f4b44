// How far to trust a calibration: the projection uncertainty of a solved camera and a
// cross-validation of its model (docs/calibration.md, "How good is a calibration").
//
// Projection uncertainty: the corners' noise (sigma of one pixel coordinate, estimated from
// the solve's residuals) propagated linearly through the least-squares solve gives the
// covariance of the intrinsics with every board pose (and the stereo relation)
// marginalised (bundle.h, IntrinsicsCovariance); pushed through the projection of a
// direction fixed in the camera frame, d = dpixel/dintrinsics, it is the 2x2 covariance
// d C d^T of that direction's pixel. Its largest eigenvalue's root (the worst direction in
// the image, mrcal's "worstdirection-stdev") is the sigma reported. mrcal's own figure
// projects a point fixed in the frame of the boards rather than the camera's, so a change
// of the intrinsics that a small rotation of the camera would undo (cx against a yaw) is
// not counted there; ours counts it, and is the larger near the centre.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/calib/bundle.h"
#include "core/calib/calibrate.h"

namespace fslab {

// The 2x2 covariance (px^2) of the pixel of camera-frame direction `dir` under an
// intrinsics covariance `cov` (the model's parameter vector, bundle.h); false where the direction does not
// project.
bool projectionCovariance(const CameraModel& model, const Eigen::MatrixXd& cov, const Eigen::Vector3d& dir,
                          Eigen::Matrix2d* pixel_cov);

// sqrt of the largest eigenvalue of a 2x2 covariance.
double worstDirectionSigma(const Eigen::Matrix2d& pixel_cov);

// The uncertainty of `model` (image `size`) with intrinsics covariance `cov`: sigma at 0,
// 30, 60, 90 degrees and at `max_theta_seen_rad` (each the worst over 36 azimuths whose
// direction lands in the image; an angle with none is left out), and the grid over the
// image at a step that gives at most 64 cells along the longer side.
ProjectionUncertainty projectionUncertainty(const CameraModel& model, const Eigen::Vector2i& size,
                                            const Eigen::MatrixXd& cov, double noise_px,
                                            double max_theta_seen_rad);

// Cross-validation (CrossValidation in calibrate.h) of a camera solved as `intrinsics`
// and `poses` over `obs` (the views used): each half is solved starting from that solution,
// the held-out views' poses are solved with the half's model fixed. nullopt when a half
// has fewer than 3 views.
std::optional<CrossValidation> crossValidate(ModelType type, const std::vector<double>& intrinsics,
                                             const std::vector<PoseVec>& poses,
                                             const std::vector<const BoardObservation*>& obs,
                                             const SolveSettings& settings);

}  // namespace fslab
