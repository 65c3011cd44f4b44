// The least-squares problems of calibration (Ceres, Levenberg-Marquardt): one camera
// (its intrinsics and every board pose) or two cameras (both intrinsics, the left
// camera's board poses and right_from_left). Residual = projected - observed pixel;
// plain squared loss, so the optimum is that of cv::fisheye::calibrate / stereoCalibrate
// for the same model and data.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/calib/calibrate.h"
#include "core/camera/camera_model_impl.h"

namespace fslab {

using PoseVec = std::array<double, 6>;  // angle-axis (rad), translation (m)

// A camera's intrinsics are its model's parameter vector (modelParams in
// camera_model.h: [fx, fy, cx, cy, extra...]); polynomial's c1 is held at 1 while
// calibrating (fx carries the scale).

// The intrinsics of a model to calibrate. InputError for ocam, which is imported, never
// calibrated here.
std::vector<double> paramsFromModel(const CameraModel& model);

// Indices of intrinsics that a calibration keeps constant (polynomial's c1).
std::vector<int> constantParams(ModelType type);

// The model's formula (camera_detail::Model) on intrinsics k of n values, templated on
// the parameters as well as the point so that Ceres differentiates with respect to both.
// Unlike CameraModel::project, no field-of-view test is made (a calibration target's
// corners are in the view by construction): it fails only where the formula has no
// value (a denominator <= 0).
template <typename T>
inline bool projectWithParams(ModelType type, const T* k, int n, const T p[3], T px[2]) {
  using camera_detail::Assoc;
  return camera_detail::projectWithParams<Assoc::kSolver>(type, k, n, camera_detail::Limits::unbounded(),
                                                          p, px);
}

struct SolveSettings {
  std::string stage;
  int max_iterations = 200;
  double function_tolerance = 1e-15;
  std::function<void(const CalibProgress&)> progress;
  const std::atomic<bool>* cancel = nullptr;
};

// Returns the rms (px) at the solution. Throws Cancelled when settings.cancel is set.
// `obs[i]` belongs to `poses[i]`.
double solveMono(ModelType type, std::vector<double>* intrinsics, std::vector<PoseVec>* poses,
                 const std::vector<const BoardObservation*>& obs, const SolveSettings& settings,
                 bool fix_intrinsics = false);

// obs_left[i] / obs_right[i] (either may be null) belong to left_from_board[i].
double solveStereo(ModelType type, std::array<std::vector<double>, 2>* intrinsics,
                   std::vector<PoseVec>* left_from_board, PoseVec* right_from_left,
                   const std::vector<const BoardObservation*>& obs_left,
                   const std::vector<const BoardObservation*>& obs_right,
                   const SolveSettings& settings, bool fix_intrinsics = false);

// The covariance of the intrinsics at a solution, every other parameter (board poses,
// right_from_left, the other camera) marginalised: noise_px^2 (J^T J)^-1 restricted to
// the camera's intrinsics, with J the Jacobian of the residuals over all free
// parameters, noise_px^2 = sum of squared residuals / (residuals - free parameters).
struct IntrinsicsCovariance {
  std::vector<Eigen::MatrixXd> cameras;  // per camera; intrinsics' layout (above),
                                         // zero rows/columns for constant parameters
  double noise_px = 0.0;                 // sigma of one pixel coordinate
  int redundancy = 0;                    // residuals - free parameters
};

// The covariance at the given solution of solveMono's / solveStereo's problem (with the
// intrinsics free). InputError when J^T J is singular (a degenerate set of views).
IntrinsicsCovariance monoCovariance(ModelType type, const std::vector<double>& intrinsics,
                                    const std::vector<PoseVec>& poses,
                                    const std::vector<const BoardObservation*>& obs);
IntrinsicsCovariance stereoCovariance(ModelType type, const std::array<std::vector<double>, 2>& intrinsics,
                                      const std::vector<PoseVec>& left_from_board,
                                      const PoseVec& right_from_left,
                                      const std::vector<const BoardObservation*>& obs_left,
                                      const std::vector<const BoardObservation*>& obs_right);

// Per-corner residuals (projected - observed) of one observation; NaN where a corner does
// not project.
std::vector<Eigen::Vector2d> residuals(ModelType type, const std::vector<double>& intrinsics,
                                       const PoseVec& cam_from_board, const BoardObservation& obs);

// right_from_board = right_from_left * left_from_board, and the inverse.
PoseVec compose(const PoseVec& b_from_a, const PoseVec& a_from_c);
PoseVec inverse(const PoseVec& a_from_b);

}  // namespace fslab
