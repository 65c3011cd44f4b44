#include "core/pose/absolute_pose.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>

#include "core/util/error.h"

namespace fslab {
namespace {

// Rays of a triple may lie at most this far from the triple's mean ray for the virtual
// pinhole camera to see them well (x/z, y/z stay moderate).
constexpr double kMaxOffAxisDeg = 70.0;

// virtual_from_cam: a rotation taking `axis` (unit) to +z.
Eigen::Matrix3d rotationToZ(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(axis, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

struct Hypothesis {
  Pose world_from_cam;
  int inliers = 0;
  double cost = 0.0;  // MSAC: sum of min(error, threshold)
};

void score(const RigCamera& camera, const std::vector<PointObservation>& obs,
           double threshold_px, Hypothesis* h) {
  h->inliers = 0;
  h->cost = 0.0;
  for (const PointObservation& o : obs) {
    Eigen::Vector2d px;
    double err = threshold_px;
    if (camera.model.project(h->world_from_cam.camFromWorld(o.point_in_world), &px)) {
      err = std::min(threshold_px, (px - o.pixel).norm());
    }
    if (err < threshold_px) ++h->inliers;
    h->cost += err;
  }
}

bool better(const Hypothesis& a, const Hypothesis& b) {
  return a.inliers != b.inliers ? a.inliers > b.inliers : a.cost < b.cost;
}

// Solves P3P for one triple; appends world_from_cam candidates.
void solveTriple(const std::vector<Eigen::Vector3d>& bearings,
                 const std::vector<PointObservation>& obs, const int idx[3],
                 std::vector<Pose>* candidates) {
  const Eigen::Vector3d mean = (bearings[idx[0]] + bearings[idx[1]] + bearings[idx[2]]).normalized();
  if (!mean.allFinite()) return;
  const double min_cos = std::cos(kMaxOffAxisDeg * M_PI / 180.0);
  for (int k = 0; k < 3; ++k) {
    if (bearings[idx[k]].dot(mean) < min_cos) return;
  }
  const Eigen::Matrix3d virt_from_cam = rotationToZ(mean);
  std::vector<cv::Point3d> object_points;
  std::vector<cv::Point2d> image_points;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& X = obs[idx[k]].point_in_world;
    const Eigen::Vector3d v = virt_from_cam * bearings[idx[k]];
    object_points.emplace_back(X.x(), X.y(), X.z());
    image_points.emplace_back(v.x() / v.z(), v.y() / v.z());
  }
  std::vector<cv::Mat> rvecs, tvecs;
  int n = 0;
  try {
    n = cv::solveP3P(object_points, image_points, cv::Mat::eye(3, 3, CV_64F), cv::noArray(),
                     rvecs, tvecs, cv::SOLVEPNP_AP3P);
  } catch (const cv::Exception&) {
    return;  // a degenerate triple (e.g. collinear points) has no solution
  }
  for (int s = 0; s < n; ++s) {
    cv::Mat R_cv;
    cv::Rodrigues(rvecs[s], R_cv);
    Eigen::Matrix3d virt_from_world;
    Eigen::Vector3d t;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) virt_from_world(r, c) = R_cv.at<double>(r, c);
      t(r) = tvecs[s].at<double>(r);
    }
    const Eigen::Matrix3d cam_from_world = virt_from_cam.transpose() * virt_from_world;
    const Eigen::Vector3d cam_t = virt_from_cam.transpose() * t;
    if (!cam_from_world.allFinite() || !cam_t.allFinite()) continue;
    Pose pose;
    pose.orientation = Eigen::Quaterniond(cam_from_world.transpose()).normalized();
    pose.position = -(cam_from_world.transpose() * cam_t);
    candidates->push_back(pose);
  }
}

}  // namespace

Pose initialPose(const RigCamera& camera, const std::vector<PointObservation>& observations,
                 const PoseOptions& options) {
  options.check();
  const std::string who = "camera '" + camera.name + "'";
  const int n = static_cast<int>(observations.size());
  if (n < options.min_landmarks) {
    throw InputError(who + ": " + std::to_string(n) + " landmarks observed; a pose without a " +
                     "starting pose needs at least " + std::to_string(options.min_landmarks));
  }
  // Bearings of the observed pixels; a pixel outside the model's domain cannot take
  // part in a hypothesis (it is still scored).
  std::vector<Eigen::Vector3d> bearings(n);
  std::vector<int> usable;
  for (int i = 0; i < n; ++i) {
    if (camera.model.unproject(observations[i].pixel, &bearings[i])) {
      bearings[i].normalize();
      usable.push_back(i);
    }
  }
  const int m = static_cast<int>(usable.size());
  std::vector<std::array<int, 3>> triples;
  const long all = static_cast<long>(m) * (m - 1) * (m - 2) / 6;
  if (all <= options.ransac_max_hypotheses) {
    for (int a = 0; a < m; ++a)
      for (int b = a + 1; b < m; ++b)
        for (int c = b + 1; c < m; ++c) triples.push_back({usable[a], usable[b], usable[c]});
  } else {
    std::mt19937 rng(1);  // fixed seed: the same input gives the same pose
    std::uniform_int_distribution<int> pick(0, m - 1);
    while (static_cast<int>(triples.size()) < options.ransac_max_hypotheses) {
      int a = pick(rng), b = pick(rng), c = pick(rng);
      if (a == b || b == c || a == c) continue;
      triples.push_back({usable[a], usable[b], usable[c]});
    }
  }

  Hypothesis best;
  bool found = false;
  std::vector<Pose> candidates;
  for (const auto& triple : triples) {
    candidates.clear();
    solveTriple(bearings, observations, triple.data(), &candidates);
    for (const Pose& pose : candidates) {
      Hypothesis h;
      h.world_from_cam = pose;
      score(camera, observations, options.ransac_threshold_px, &h);
      if (!found || better(h, best)) {
        best = h;
        found = true;
      }
    }
  }
  if (!found || best.inliers < options.min_landmarks) {
    throw InputError(who + ": no pose agrees with the landmarks (best: " +
                     std::to_string(found ? best.inliers : 0) + " of " + std::to_string(n) +
                     " within " + std::to_string(options.ransac_threshold_px) +
                     " px; need " + std::to_string(options.min_landmarks) +
                     "); check the observations or give a starting pose");
  }
  return best.world_from_cam;
}

}  // namespace fslab
