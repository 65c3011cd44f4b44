// Synthetic board views for calibration tests: board poses spread over a fisheye field
// (board centres up to `max_theta_deg` off the axis, tilted up to +-40 degrees), corners
// projected with a ground-truth model.
#pragma once

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <ceres/rotation.h>

#include "core/calib/calibrate.h"

namespace fslab::testing {

inline std::array<double, 6> boardPose(const Eigen::Vector3d& centre, const Eigen::Matrix3d& R,
                                       const Eigen::Vector3d& board_centre) {
  std::array<double, 6> p;
  ceres::RotationMatrixToAngleAxis(R.data(), p.data());
  const Eigen::Vector3d t = centre - R * board_centre;
  p[3] = t.x(), p[4] = t.y(), p[5] = t.z();
  return p;
}

// cam_from_board poses; the board (cols x rows corners, square_m) faces the camera, tilted.
inline std::vector<std::array<double, 6>> boardPoses(int n, int cols, int rows, double square_m,
                                                     double max_theta_deg, unsigned seed,
                                                     double max_tilt_deg = 40.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d board_centre(0.5 * (cols - 1) * square_m, 0.5 * (rows - 1) * square_m, 0.0);
  std::vector<std::array<double, 6>> out;
  for (int i = 0; i < n; ++i) {
    const double theta = max_theta_deg * M_PI / 180.0 * std::sqrt(u(rng));
    const double phi = 2.0 * M_PI * u(rng);
    const Eigen::Vector3d dir(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    const double dist = 0.35 + 0.5 * u(rng);
    // Board +z points away from the camera (along the viewing direction), then tilted.
    Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir).toRotationMatrix();
    const double tilt = max_tilt_deg * M_PI / 180.0 * (2.0 * u(rng) - 1.0);
    const double axis_angle = 2.0 * M_PI * u(rng);
    const Eigen::Vector3d axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
    R = R * Eigen::AngleAxisd(tilt, axis).toRotationMatrix() *
        Eigen::AngleAxisd(2.0 * M_PI * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.push_back(boardPose(dist * dir, R, board_centre));
  }
  return out;
}

// Views whose corners all project inside the image; pixel noise sigma_px.
inline CalibData syntheticData(const CameraModel& truth, const Eigen::Vector2i& size, int num_views,
                               double max_theta_deg, double sigma_px, unsigned seed) {
  const int cols = 8, rows = 6;
  const double square = 0.04;
  CalibData d;
  d.num_cameras = 1;
  d.image_size = {size, size};
  std::mt19937 rng(seed + 1);
  std::normal_distribution<double> noise(0.0, sigma_px);
  for (const auto& pose : boardPoses(4 * num_views, cols, rows, square, max_theta_deg, seed)) {
    CalibView v;
    v.name = "view_" + std::to_string(d.views.size());
    bool ok = true;
    for (int k = 0; k < cols * rows && ok; ++k) {
      const Eigen::Vector3d X((k % cols) * square, (k / cols) * square, 0.0);
      double p[3];
      ceres::AngleAxisRotatePoint(pose.data(), X.data(), p);
      const Eigen::Vector3d Xc(p[0] + pose[3], p[1] + pose[4], p[2] + pose[5]);
      Eigen::Vector2d px;
      ok = truth.project(Xc, &px) && px.x() >= 0 && px.y() >= 0 && px.x() <= size.x() - 1 &&
           px.y() <= size.y() - 1;
      if (sigma_px > 0) px += Eigen::Vector2d(noise(rng), noise(rng));
      v.cameras[0].board_points.push_back(X);
      v.cameras[0].pixels.push_back(px);
    }
    if (ok) d.views.push_back(v);
    if (static_cast<int>(d.views.size()) == num_views) break;
  }
  return d;
}

}  // namespace fslab::testing
