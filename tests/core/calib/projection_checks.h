// Test helpers for the calibration file formats: a spread of directions over a model's
// field of view, and the worst pixel distance between two models (or a model and a peer's
// projection) over them. A direction one side projects and the other does not counts as
// a failure (the worst distance is then infinite).
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "core/calib/interop.h"
#include "core/camera/camera_model.h"
#include "core/io/rig.h"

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

// Worst pixel distance between the same camera of two rigs over points of the world: for
// each camera of `a`, its spread of directions at `distance` m (and at infinity when
// `distance` is 0) from its centre, projected through the camera of `a` and of `b` with
// the same index (poses and models). Infinite when the rigs differ in size or a camera
// has no pose.
inline double worstRigPixelDistance(const Rig& a, const Rig& b, double distance) {
  if (a.cameras.size() != b.cameras.size()) return std::numeric_limits<double>::infinity();
  auto camFromWorld = [](const RigCamera& c) {
    Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
    w.linear() = c.pose->orientation.toRotationMatrix();
    w.translation() = c.pose->position;
    return w.inverse();
  };
  double worst = 0.0;
  for (size_t i = 0; i < a.cameras.size(); ++i) {
    const RigCamera &ca = a.cameras[i], &cb = b.cameras[i];
    if (!ca.pose || !cb.pose) return std::numeric_limits<double>::infinity();
    const Eigen::Isometry3d a_from_w = camFromWorld(ca), b_from_a = camFromWorld(cb) * a_from_w.inverse();
    for (const Eigen::Vector3d& d : spreadOfDirections(ca.model)) {
      // In b's camera: a point at `distance` along d from a's centre, or the direction d.
      const Eigen::Vector3d in_b = distance > 0 ? Eigen::Vector3d(b_from_a * (distance * d))
                                                : Eigen::Vector3d(b_from_a.linear() * d);
      Eigen::Vector2d pa, pb;
      if (!ca.model.project(d, &pa) || !cb.model.project(in_b, &pb)) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, (pa - pb).norm());
    }
  }
  return worst;
}

// A clean-enough work folder of a test: <build>/tmp/<name>, made if missing.
inline std::filesystem::path testDir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(FSLAB_BINARY_DIR) / "tmp" / name;
  std::filesystem::create_directories(d);
  return d;
}

// A pixel distance for RecordProperty ("3.2e-11").
inline std::string pixelText(double px) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", px);
  return buf;
}

// A rig of `n` cameras ("left", "right", "cam2") of model `type` at 1280 x 800, the right
// camera 0.1 m toward +x and turned by a few degrees, with parameters of the size a
// fisheye calibration gives (the right camera's differ a little from the left's).
inline Rig formatTestRig(ModelType type, int n = 2) {
  Rig rig;
  for (int c = 0; c < n; ++c) {
    RigCamera cam;
    cam.name = c == 0 ? "left" : c == 1 ? "right" : "cam" + std::to_string(c);
    cam.width = 1280, cam.height = 800;
    CameraModel& m = cam.model;
    m.type = type;
    m.fx = 421.7 + 1.3 * c, m.fy = 422.9 - 0.7 * c, m.cx = 641.3 - 2.1 * c, m.cy = 398.2 + 1.7 * c;
    switch (type) {
      case ModelType::kKannalaBrandt:
        m.coeffs = {-0.0123 + 0.001 * c, 0.0045, -0.0011, 0.00023};
        break;
      case ModelType::kMei:
        m.coeffs = {-0.31, 0.09 + 0.01 * c, 0.0012, -0.0007};
        m.fx *= 0.8, m.fy *= 0.8;
        break;
      case ModelType::kDoubleSphere:
        m.xi = -0.18 + 0.01 * c, m.alpha = 0.59;
        m.fx *= 0.6, m.fy *= 0.6;
        break;
      case ModelType::kEucm:
        m.alpha = 0.61, m.beta = 1.04 + 0.02 * c;
        m.fx *= 0.6, m.fy *= 0.6;
        break;
      case ModelType::kEquidistant:
      case ModelType::kEquisolid:
      case ModelType::kStereographic:
      case ModelType::kOrthographic:
      case ModelType::kPolynomial:
      case ModelType::kOcam:
        break;
    }
    setFovFromImage(&m, cam.width, cam.height);
    Pose pose;
    pose.position = Eigen::Vector3d(0.1 * c, 0.002 * c, -0.001 * c);
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.04 * c, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()));
    cam.pose = pose;
    rig.cameras.push_back(cam);
  }
  return rig;
}

// formatTestRig's mei with xi = 0: a pinhole with radial-tangential distortion (OpenCV's
// k1, k2, p1, p2), the focal length of a normal lens.
inline Rig pinholeTestRig(int n = 2) {
  Rig rig = formatTestRig(ModelType::kMei, n);
  for (RigCamera& c : rig.cameras) {
    c.model.xi = 0.0;
    c.model.fx = 600, c.model.fy = 601;
    setFovFromImage(&c.model, c.width, c.height);
  }
  return rig;
}

}  // namespace fslab::testing
