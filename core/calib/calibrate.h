// Intrinsic and stereo calibration of fisheye cameras from views of a planar board.
//
// Frames: a view's board pose is cam_from_board (angle-axis, translation; board points
// in metres, z = 0 on the board); the stereo relation is right_from_left:
//   X_right = R X_left + T  (R, T as cv::fisheye::stereoCalibrate returns them).
// The calibrated rig's world frame is the left camera's frame (spec, "Command line").
//
// The cost is the sum of squared reprojection errors over every corner of every view (of
// both cameras in stereo), as cv::fisheye::calibrate and cv::fisheye::stereoCalibrate
// minimise it; `rms_px` is sqrt(sum / number of corners), the value OpenCV returns.
// Steps (docs/calibration.md): initial principal point (image circle or image centre)
// and focal length (a search over equidistant focal lengths, each view's pose from a
// homography between the board and the back-projected rays), an equidistant fit, the
// requested model (polynomial through a kannala_brandt fit), dropping outlier views, and
// for two cameras a joint solve of both cameras' intrinsics, every board pose and the
// stereo relation, started from the median of the per-view relative poses, with stereo
// outlier pairs split off (and then each camera's own intrinsics kept). Then each camera's projection uncertainty and cross-validation
// (uncertainty.h).
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/io/rig.h"

namespace fslab {

// One camera's view of the board: corresponding board points (m, board frame, z = 0)
// and pixels. Empty when the camera did not see the board in this view.
struct BoardObservation {
  std::vector<Eigen::Vector3d> board_points;
  std::vector<Eigen::Vector2d> pixels;
  std::vector<int> corner_ids;  // board corner ids (for reports); may be empty
  bool empty() const { return pixels.empty(); }
};

// One pose of the board, seen by one or two cameras at the same time.
struct CalibView {
  std::string name;                   // e.g. the image file or "image_3"
  std::array<BoardObservation, 2> cameras;  // [0] left (or the only camera), [1] right
};

struct CalibData {
  int num_cameras = 1;                      // 1 or 2
  // The cameras' names in the rig and the report: a single camera calibrated from right
  // images is "right".
  std::array<std::string, 2> camera_names{"left", "right"};
  std::array<Eigen::Vector2i, 2> image_size{Eigen::Vector2i(0, 0), Eigen::Vector2i(0, 0)};
  // Image circle centres where known (start for cx, cy); else the image centre is used.
  std::array<std::optional<Eigen::Vector2d>, 2> centre_guess;
  std::vector<CalibView> views;
};

struct CalibProgress {
  std::string stage;   // "init left", "fit left kannala_brandt", "stereo", ...
  int iteration = 0;   // solver iteration within the stage
  double rms_px = 0.0; // current rms of the stage (0 before the first iteration)
};

struct CalibOptions {
  ModelType model = ModelType::kKannalaBrandt;
  int polynomial_terms = 9;          // n of the polynomial model, 1..9 (c1 fixed at 1)
  int min_views = 3;                 // fewer usable views is an InputError
  int min_points_per_view = 6;       // views with fewer corners are not used
  // Board normals of all views within this angle of their mean: the focal length cannot
  // be told from the distance, an InputError ("tilt the board").
  double min_tilt_spread_deg = 5.0;
  // A view is an outlier when its rms exceeds outlier_factor x the median view rms and
  // outlier_min_px; outliers are dropped and the fit repeated (at most max_drop_rounds).
  bool drop_outliers = true;
  double outlier_factor = 3.0;
  double outlier_min_px = 1.0;
  int max_drop_rounds = 3;
  // Stereo outlier pairs (also dropped only with drop_outliers): a pair whose rms in the
  // stereo solve exceeds stereo_outlier_factor x the rms the two cameras' own fits give it,
  // and stereo_outlier_min_px, was not exposed at the same instant while the board moved
  // (at twice its own fits' rms, the relation's error is larger than the corners' noise).
  // It is not used for the stereo relation: its two views take part as single-camera views
  // with poses of their own, and the stereo solve is repeated (at most max_drop_rounds).
  double stereo_outlier_factor = 2.0;
  double stereo_outlier_min_px = 0.5;
  // Projection uncertainty and cross-validation (uncertainty.h) of the result.
  bool uncertainty = true;
  bool cross_validate = true;
  // Stereo: solve both cameras' intrinsics with the relation (as stereoCalibrate without
  // CALIB_FIX_INTRINSIC), or keep the single-camera results fixed.
  bool stereo_fix_intrinsics = false;
  // Stereo outlier pairs show that the cameras were not exposed at the same instant; the
  // pairs kept then carry the same error, only smaller, and a joint solve turns it into
  // intrinsics errors. With this on, once a pair is split off, the stereo solve keeps each
  // camera's own intrinsics (as stereo_fix_intrinsics) and solves the relation and the
  // board poses only; CalibResult::stereo_intrinsics_refined and a warning say so. On the
  // 46 ROS pairs a joint solve moves the intrinsics by up to 0.65 px (OpenCV's the same),
  // yet each camera's own fit predicts held-out views as well, within 0.0035 px
  // (docs/calibration.md, "Stereo intrinsics and the baseline").
  bool keep_intrinsics_if_unsynchronised = true;
  // Solver: Levenberg-Marquardt until the relative cost change is below this.
  int max_iterations = 200;
  double function_tolerance = 1e-15;
  // Called on the calling thread between solver iterations.
  std::function<void(const CalibProgress&)> progress;
  // Set to true (from any thread) to stop; calibrate() then throws fslab::Cancelled.
  const std::atomic<bool>* cancel = nullptr;

  void check() const;  // InputError naming the option
};

struct ViewResidual {
  std::string view;
  int camera = 0;            // 0 left, 1 right
  double rms_px = 0.0;       // against the final model (for two cameras the stereo one)
  double max_px = 0.0;
  double single_rms_px = 0.0;  // against the camera's single-camera fit
  bool dropped = false;      // outlier view, not used in the final fit
  // Stereo outlier pair: not used for the stereo relation (its views have poses of their
  // own); tied_rms_px is this camera's rms in the stereo solve that found it.
  bool stereo_outlier = false;
  double tied_rms_px = 0.0;
  std::vector<Eigen::Vector2d> residuals;  // projected - observed, per corner (px)
  std::vector<int> corner_ids;
};

// Projection uncertainty of a solved camera (uncertainty.h): the corners' noise, estimated
// from the residuals, propagated through the solve to the projection of a direction.
struct ProjectionUncertainty {
  double noise_px = 0.0;               // sigma of one corner coordinate
  Eigen::MatrixXd covariance;          // of the intrinsics (bundle.h: the model's parameter vector)
  double max_theta_seen_deg = 0.0;     // largest incidence angle of a corner used
  struct AtAngle {
    double theta_deg = 0.0;
    double sigma_px = 0.0;             // worst direction of the worst azimuth
  };
  std::vector<AtAngle> at_angles;      // 0, 30, 60, 90 deg (where projected) and max seen
  // sigma_px over the image: cell (i, j) covers the pixels [step_px j, step_px (j + 1)) x
  // [step_px i, step_px (i + 1)), its value at the pixel (step_px j + (step_px - 1) / 2, the
  // same for i); NaN where the pixel's ray is outside the model's field of view.
  int step_px = 0, cols = 0, rows = 0;
  std::vector<float> grid;             // rows x cols, row-major
};

// Cross-validation of one camera: its model solved on the even views (0, 2, ...) and on the
// odd views of those used, each evaluated on the other half with the board poses solved
// and the model fixed. A held-out rms far above the fit's rms means the model fits noise
// (too many parameters for the views) or the views disagree.
struct CrossValidation {
  int even_views = 0, odd_views = 0;
  double even_fit_rms_px = 0.0, odd_fit_rms_px = 0.0;  // each half's own fit
  double even_on_odd_rms_px = 0.0;                     // even model, odd views
  double odd_on_even_rms_px = 0.0;                     // odd model, even views
};

struct CameraCalibration {
  CameraModel model;          // max_fov_deg: what the image shows (maxThetaInImage)
  Eigen::Vector2i image_size{0, 0};
  // This model's rms over its views (for two cameras the stereo-refined model with the
  // stereo solve's poses); single_rms_px and single_model are the camera's own fit, as
  // cv::fisheye::calibrate returns it (equal to rms_px and model for one camera).
  double rms_px = 0.0;
  double single_rms_px = 0.0;
  CameraModel single_model;
  int views_used = 0;
  std::vector<std::array<double, 6>> board_poses;  // per used view: angle-axis, t
  std::optional<ProjectionUncertainty> uncertainty;   // with CalibOptions::uncertainty
  std::optional<CrossValidation> cross_validation;    // with CalibOptions::cross_validate
};

struct CalibResult {
  std::vector<CameraCalibration> cameras;   // 1 or 2; after stereo, the joint intrinsics
  // Stereo only: right_from_left, and the rms over both cameras' corners.
  std::optional<Eigen::Matrix3d> R;
  std::optional<Eigen::Vector3d> T;
  double stereo_rms_px = 0.0;
  // Stereo only: whether the stereo solve refined the intrinsics (false with
  // stereo_fix_intrinsics, or keep_intrinsics_if_unsynchronised and stereo outlier pairs).
  bool stereo_intrinsics_refined = false;
  std::vector<ViewResidual> views;          // every (view, camera) observation
  std::vector<std::string> dropped_views;   // names of outlier views
  std::vector<std::string> stereo_outliers; // names of stereo outlier pairs
  std::vector<std::string> warnings;        // e.g. a camera without an uncertainty estimate
  std::array<std::string, 2> camera_names{"left", "right"};  // CalibData's

  // Cameras camera_names[0] (pose = identity) and [1] (pose from R, T).
  Rig toRig() const;
};

CalibResult calibrate(const CalibData& data, const CalibOptions& options);

// The projection of a board corner with camera parameters and a board pose: used by the
// report and tests. Returns false where the model has no value.
bool projectBoardPoint(const CameraModel& model, const std::array<double, 6>& cam_from_board,
                       const Eigen::Vector3d& board_point, Eigen::Vector2d* pixel);

}  // namespace fslab
