// Test helpers for the calibration file formats: a spread of directions over a model's
// field of view, and the worst pixel distance between two models (or a model and a peer's
// projection) over them. A direction one side projects and the other does not counts as
// a failure (the worst distance is then infinite).
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "core/camera/camera_model.h"

namespace fslab::testing {

// Unit directions at incidence angles up to `fraction` of the model's largest theta
// (and of `max_theta` when given), 24 azimuths a ring, 12 rings, plus the axis.
inline std::vector<Eigen::Vector3d> spreadOfDirections(const CameraModel& m, double fraction = 0.98,
                                                       double max_theta = M_PI) {
  const double top = std::min(m.maxTheta(), max_theta) * fraction;
  std::vector<Eigen::Vector3d> d = {Eigen::Vector3d(0, 0, 1)};
  for (int ring = 1; ring <= 12; ++ring) {
    const double theta = top * ring / 12.0;
    for (int k = 0; k < 24; ++k) {
      const double phi = 2.0 * M_PI * (k + 0.5 * (ring % 2)) / 24.0;
      d.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  }
  return d;
}

// Worst |a(d) - b(d)| over `dirs`; `b` returns false where it does not project.
inline double worstPixelDistance(const CameraModel& a,
                                 const std::function<bool(const Eigen::Vector3d&, Eigen::Vector2d*)>& b,
                                 const std::vector<Eigen::Vector3d>& dirs) {
  double worst = 0.0;
  for (const Eigen::Vector3d& d : dirs) {
    Eigen::Vector2d pa, pb;
    if (!a.project(d, &pa)) return std::numeric_limits<double>::infinity();
    if (!b(d, &pb)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, (pa - pb).norm());
  }
  return worst;
}

inline double worstPixelDistance(const CameraModel& a, const CameraModel& b, const std::vector<Eigen::Vector3d>& dirs) {
  return worstPixelDistance(a, [&](const Eigen::Vector3d& d, Eigen::Vector2d* p) { return b.project(d, p); }, dirs);
}

}  // namespace fslab::testing
