#include "core/calib/init.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>
#include <ceres/rotation.h>

#include "core/util/error.h"

namespace fslab {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return HUGE_VAL;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

double viewRms(const std::vector<double>& intr, const PoseVec& pose, const BoardObservation& o) {
  double sum = 0.0;
  for (const Eigen::Vector2d& r : residuals(ModelType::kEquidistant, intr, pose, o)) {
    if (!r.allFinite()) return HUGE_VAL;
    sum += r.squaredNorm();
  }
  return std::sqrt(sum / o.pixels.size());
}

Eigen::Vector3d equidistantRay(const Eigen::Vector2d& px, double f, const Eigen::Vector2d& c) {
  const Eigen::Vector2d m = (px - c) / f;
  const double theta = m.norm();
  if (theta == 0.0) return Eigen::Vector3d(0, 0, 1);
  const Eigen::Vector2d xy = std::sin(theta) / theta * m;
  return Eigen::Vector3d(xy.x(), xy.y(), std::cos(theta));
}

}  // namespace

std::optional<PoseVec> poseFromRays(const std::vector<Eigen::Vector3d>& board_points,
                                    const std::vector<Eigen::Vector3d>& rays) {
  const int n = static_cast<int>(board_points.size());
  if (n < 4) return std::nullopt;
  // Normalise the board points (centroid 0, mean distance sqrt(2)) for conditioning.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : board_points) mean += p.head<2>();
  mean /= n;
  double dist = 0.0;
  for (const auto& p : board_points) dist += (p.head<2>() - mean).norm();
  if (!(dist > 0.0)) return std::nullopt;
  const double s = std::sqrt(2.0) * n / dist;
  Eigen::Matrix3d N;
  N << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;

  Eigen::MatrixXd A(3 * n, 9);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d p = N * Eigen::Vector3d(board_points[k].x(), board_points[k].y(), 1.0);
    const Eigen::Vector3d& d = rays[k];
    // Rows of d x (H p) = 0 with h = [row0 row1 row2] of H.
    A.row(3 * k) << Eigen::RowVector3d::Zero(), -d.z() * p.transpose(), d.y() * p.transpose();
    A.row(3 * k + 1) << d.z() * p.transpose(), Eigen::RowVector3d::Zero(), -d.x() * p.transpose();
    A.row(3 * k + 2) << -d.y() * p.transpose(), d.x() * p.transpose(), Eigen::RowVector3d::Zero();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd h = svd.matrixV().col(8);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  H = H * N;
  const double norm = 0.5 * (H.col(0).norm() + H.col(1).norm());
  if (!(norm > 0.0)) return std::nullopt;
  double lambda = 1.0 / norm;
  double front = 0.0;  // the board must lie along the rays, not opposite them
  for (int k = 0; k < n; ++k) {
    front += rays[k].dot(H * Eigen::Vector3d(board_points[k].x(), board_points[k].y(), 1.0));
  }
  if (front < 0.0) lambda = -lambda;
  Eigen::Matrix3d R;
  R.col(0) = lambda * H.col(0);
  R.col(1) = lambda * H.col(1);
  R.col(2) = R.col(0).cross(R.col(1));
  Eigen::JacobiSVD<Eigen::Matrix3d> rs(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R = rs.matrixU() * rs.matrixV().transpose();
  if (R.determinant() < 0.0) return std::nullopt;
  const Eigen::Vector3d t = lambda * H.col(2);
  PoseVec pose;
  ceres::RotationMatrixToAngleAxis(R.data(), pose.data());
  pose[3] = t.x(), pose[4] = t.y(), pose[5] = t.z();
  if (!std::isfinite(pose[0] + pose[1] + pose[2] + pose[3] + pose[4] + pose[5])) return std::nullopt;
  return pose;
}

EquidistantStart initEquidistant(const std::vector<const BoardObservation*>& obs,
                                 const Eigen::Vector2i& size, const Eigen::Vector2d& centre) {
  const double base = std::max(size.x(), size.y()) / M_PI;
  EquidistantStart best;
  best.median_view_rms_px = HUGE_VAL;
  for (int k = -8; k <= 12; ++k) {
    const double f = base * std::pow(2.0, k / 4.0);
    const std::vector<double> intr = {f, f, centre.x(), centre.y()};
    std::vector<PoseVec> poses(obs.size());
    std::vector<double> rms(obs.size(), HUGE_VAL);
    for (size_t v = 0; v < obs.size(); ++v) {
      std::vector<Eigen::Vector3d> rays;
      for (const auto& px : obs[v]->pixels) rays.push_back(equidistantRay(px, f, centre));
      if (auto pose = poseFromRays(obs[v]->board_points, rays)) {
        poses[v] = *pose;
        rms[v] = viewRms(intr, *pose, *obs[v]);
      }
    }
    const double score = median(rms);
    if (score < best.median_view_rms_px) {
      best.intrinsics = intr;
      best.poses = poses;
      best.median_view_rms_px = score;
    }
  }
  if (!std::isfinite(best.median_view_rms_px)) {
    throw InputError("calibration: no focal length gives a board pose for most views "
                     "(are the board points planar, with z = 0?)");
  }
  // Views without a pose at the chosen f get one from a neighbour's orientation at the
  // board's centroid depth: the joint solve pulls them in.
  for (size_t v = 0; v < obs.size(); ++v) {
    if (std::isfinite(viewRms(best.intrinsics, best.poses[v], *obs[v]))) continue;
    best.poses[v] = {0, 0, 0, 0, 0, 1.0};
  }
  // Refine each view's pose at the chosen intrinsics.
  SolveSettings s;
  s.stage = "init";
  s.max_iterations = 30;
  s.function_tolerance = 1e-10;
  std::vector<double> intr = best.intrinsics;
  solveMono(ModelType::kEquidistant, &intr, &best.poses, obs, s, /*fix_intrinsics=*/true);
  return best;
}

Eigen::Vector3d boardNormal(const PoseVec& pose) {
  double R[9];
  ceres::AngleAxisToRotationMatrix(pose.data(), R);
  return Eigen::Map<const Eigen::Matrix3d>(R).col(2);
}

}  // namespace fslab
