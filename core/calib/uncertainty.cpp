#include "core/calib/uncertainty.h"

#include <cmath>
#include <limits>

#include <ceres/jet.h>
#include <Eigen/Eigenvalues>

#include "core/calib/bundle.h"

namespace fslab {
namespace {

constexpr int kMaxParams = 13;  // mei and the 9-term polynomial
using Jet = ceres::Jet<double, kMaxParams>;

// The pixel of `dir` and its Jacobian with respect to the parameter vector (2 x n).
bool projectWithJacobian(ModelType type, const std::vector<double>& params, const Eigen::Vector3d& dir,
                         Eigen::MatrixXd* d_pixel_d_params) {
  const int n = static_cast<int>(params.size());
  std::vector<Jet> k(n);
  for (int i = 0; i < n; ++i) k[i] = Jet(params[i], i);
  const Jet p[3] = {Jet(dir.x()), Jet(dir.y()), Jet(dir.z())};
  Jet px[2];
  if (!projectWithParams(type, k.data(), n, p, px)) return false;
  d_pixel_d_params->resize(2, n);
  for (int r = 0; r < 2; ++r) {
    for (int i = 0; i < n; ++i) (*d_pixel_d_params)(r, i) = px[r].v[i];
  }
  return std::isfinite(px[0].a) && std::isfinite(px[1].a);
}

Eigen::Vector3d direction(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

bool inImage(const Eigen::Vector2d& px, const Eigen::Vector2i& size) {
  return px.x() >= -0.5 && px.y() >= -0.5 && px.x() <= size.x() - 0.5 && px.y() <= size.y() - 0.5;
}

}  // namespace

bool projectionCovariance(const CameraModel& model, const Eigen::MatrixXd& cov, const Eigen::Vector3d& dir,
                          Eigen::Matrix2d* pixel_cov) {
  Eigen::Vector2d px;
  if (!model.project(dir, &px)) return false;
  Eigen::MatrixXd J;
  if (!projectWithJacobian(model.type, paramsFromModel(model), dir, &J)) return false;
  *pixel_cov = J * cov * J.transpose();
  return pixel_cov->allFinite();
}

double worstDirectionSigma(const Eigen::Matrix2d& c) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (c + c.transpose()));
  return std::sqrt(std::max(0.0, es.eigenvalues()(1)));
}

ProjectionUncertainty projectionUncertainty(const CameraModel& model, const Eigen::Vector2i& size,
                                            const Eigen::MatrixXd& cov, double noise_px,
                                            double max_theta_seen_rad) {
  ProjectionUncertainty u;
  u.noise_px = noise_px;
  u.covariance = cov;
  u.max_theta_seen_deg = max_theta_seen_rad * 180.0 / M_PI;
  for (double deg : {0.0, 30.0, 60.0, 90.0, u.max_theta_seen_deg}) {
    const double theta = deg * M_PI / 180.0;
    double worst = -1.0;
    for (int a = 0; a < 36; ++a) {
      const Eigen::Vector3d dir = direction(theta, 2.0 * M_PI * a / 36);
      Eigen::Vector2d px;
      Eigen::Matrix2d c;
      if (!model.project(dir, &px) || !inImage(px, size) || !projectionCovariance(model, cov, dir, &c)) continue;
      worst = std::max(worst, worstDirectionSigma(c));
    }
    if (worst >= 0.0) u.at_angles.push_back({deg, worst});
  }

  u.step_px = std::max(1, (std::max(size.x(), size.y()) + 63) / 64);
  u.cols = (size.x() + u.step_px - 1) / u.step_px;
  u.rows = (size.y() + u.step_px - 1) / u.step_px;
  u.grid.assign(static_cast<size_t>(u.cols) * u.rows, std::numeric_limits<float>::quiet_NaN());
  for (int i = 0; i < u.rows; ++i) {
    for (int j = 0; j < u.cols; ++j) {
      const Eigen::Vector2d px(u.step_px * j + 0.5 * (u.step_px - 1), u.step_px * i + 0.5 * (u.step_px - 1));
      Eigen::Vector3d ray;
      Eigen::Matrix2d c;
      if (model.unproject(px, &ray) && projectionCovariance(model, cov, ray, &c)) {
        u.grid[static_cast<size_t>(i) * u.cols + j] = static_cast<float>(worstDirectionSigma(c));
      }
    }
  }
  return u;
}

std::optional<CrossValidation> crossValidate(ModelType type, const std::vector<double>& intrinsics,
                                             const std::vector<PoseVec>& poses,
                                             const std::vector<const BoardObservation*>& obs,
                                             const SolveSettings& settings) {
  std::array<std::vector<const BoardObservation*>, 2> half_obs;
  std::array<std::vector<PoseVec>, 2> half_poses;
  for (size_t i = 0; i < obs.size(); ++i) half_obs[i % 2].push_back(obs[i]), half_poses[i % 2].push_back(poses[i]);
  if (half_obs[0].size() < 3 || half_obs[1].size() < 3) return std::nullopt;
  CrossValidation cv;
  cv.even_views = static_cast<int>(half_obs[0].size());
  cv.odd_views = static_cast<int>(half_obs[1].size());
  for (int h = 0; h < 2; ++h) {
    std::vector<double> intr = intrinsics;
    std::vector<PoseVec> fit_poses = half_poses[h];
    const double fit_rms = solveMono(type, &intr, &fit_poses, half_obs[h], settings);
    std::vector<PoseVec> held_poses = half_poses[1 - h];
    const double held_rms = solveMono(type, &intr, &held_poses, half_obs[1 - h], settings, /*fix_intrinsics=*/true);
    (h == 0 ? cv.even_fit_rms_px : cv.odd_fit_rms_px) = fit_rms;
    (h == 0 ? cv.even_on_odd_rms_px : cv.odd_on_even_rms_px) = held_rms;
  }
  return cv;
}

}  // namespace fslab
