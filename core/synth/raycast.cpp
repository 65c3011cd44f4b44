#include "core/synth/raycast.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/aruco.hpp>

namespace fslab {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinT = 1e-9;

// Light from above, a little to the side, so that the faces of a box differ.
const Eigen::Vector3d kLight = Eigen::Vector3d(0.3, 1.0, 0.2).normalized();

// Ray against a bounding sphere: false when the ray cannot reach it before t_max.
inline bool mayHit(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& o,
                   const Eigen::Vector3d& d, double t_max) {
  const Eigen::Vector3d oc = c - o;
  const double tca = oc.dot(d);
  const double d2 = oc.squaredNorm() - tca * tca;
  if (d2 > r * r) return false;
  return tca + r > 0 && tca - r < t_max;
}

// The 6 x 6 cells (4 x 4 bits and the one-cell black border) of a DICT_4X4_50 marker.
std::array<unsigned char, 36> markerBits(int id) {
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  cv::Mat img;
  cv::aruco::drawMarker(dict, id, 6, img, 1);
  std::array<unsigned char, 36> bits{};
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) bits[static_cast<std::size_t>(r * 6 + c)] = img.at<unsigned char>(r, c) > 127;
  }
  return bits;
}

}  // namespace

SceneRaycaster::SceneRaycaster(const Scene& scene)
    : scene_(scene),
      texture_(scene.texture_scale, scene.seed),
      rig_parts_(rigParts(scene)) {
  auto addPrism = [&](double x, double z, double yaw_deg, double half_bound,
                      std::vector<std::array<double, 4>> planes, double height, SurfaceKind kind,
                      int index) {
    const double yaw = yaw_deg * kPi / 180.0;
    for (auto& p : planes) {  // unit normals, so that hits carry unit normals
      const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      for (double& v : p) v /= n;
    }
    prisms_.push_back({x, z, std::sin(yaw), std::cos(yaw), std::move(planes),
                       Eigen::Vector3d(x, height / 2, z),
                       std::sqrt(half_bound * half_bound + height * height / 4), kind, index});
  };
  for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
    const Box& b = scene.boxes[i];
    const double hl = b.length / 2, hw = b.width / 2;
    addPrism(b.x, b.z, b.yaw_deg, std::hypot(hl, hw),
             {{1, 0, 0, hl}, {-1, 0, 0, hl}, {0, 0, 1, hw}, {0, 0, -1, hw}, {0, 1, 0, b.height},
              {0, -1, 0, 0}},
             b.height, SurfaceKind::kBox, static_cast<int>(i));
  }
  for (std::size_t i = 0; i < scene.ramps.size(); ++i) {
    const Ramp& r = scene.ramps[i];
    const double hl = r.length / 2, hw = r.width / 2;
    // Top: y <= h (s + L/2) / L  <=>  -(h/L) s + y <= h/2.
    addPrism(r.x, r.z, r.yaw_deg, std::hypot(hl, hw),
             {{1, 0, 0, hl}, {0, 0, 1, hw}, {0, 0, -1, hw}, {0, -1, 0, 0},
              {-r.height / r.length, 1, 0, r.height / 2}},
             r.height, SurfaceKind::kRamp, static_cast<int>(i));
  }
  for (const MarkerBoard& m : scene.markers) {
    Board b;
    b.center = m.center;
    b.normal = m.normal.normalized();
    // Marker "up" is world up projected on the board; a board lying flat uses +Z.
    Eigen::Vector3d up = Eigen::Vector3d::UnitY();
    if (std::abs(b.normal.dot(up)) > 0.9) up = Eigen::Vector3d::UnitZ();
    up = (up - up.dot(b.normal) * b.normal).normalized();
    // Seen from the front (looking along -normal) image right is up x normal.
    b.right = up.cross(b.normal).normalized();
    b.down = -up;
    b.half_marker = m.size / 2;
    b.half_board = m.size / 2 + m.size / 4;  // quiet zone of 1.5 cells
    b.bits = markerBits(m.aruco_id);
    boards_.push_back(b);
  }
}

double SceneRaycaster::shade(const Eigen::Vector3d& n) {
  return 0.70 + 0.30 * std::max(0.0, n.dot(kLight));
}

double SceneRaycaster::shadowFactor(double x, double z) const {
  double f = 1.0;
  for (const Shadow& s : scene_.shadows) {
    const double yaw = s.yaw_deg * kPi / 180.0;
    const LocalXZ l = toFootprint(x, z, s.x, s.z, std::sin(yaw), std::cos(yaw));
    if (std::abs(l.s) <= s.length / 2 && std::abs(l.w) <= s.width / 2) f *= s.factor;
  }
  return f;
}

bool SceneRaycaster::castPrism(const Prism& p, const Eigen::Vector3d& o,
                               const Eigen::Vector3d& d, SurfaceHit* hit) const {
  // Ray in the prism's frame (s, y, w).
  const LocalXZ lo = toFootprint(o.x(), o.z(), p.cx, p.cz, p.sin_yaw, p.cos_yaw);
  const double ds = d.x() * p.sin_yaw + d.z() * p.cos_yaw;
  const double dw = d.x() * p.cos_yaw - d.z() * p.sin_yaw;
  double t_near = -kInf, t_far = kInf;
  int near_plane = -1;
  for (std::size_t i = 0; i < p.planes.size(); ++i) {
    const auto& pl = p.planes[i];
    const double denom = pl[0] * ds + pl[1] * d.y() + pl[2] * dw;
    const double num = pl[3] - (pl[0] * lo.s + pl[1] * o.y() + pl[2] * lo.w);
    if (std::abs(denom) < 1e-15) {
      if (num < 0) return false;  // parallel and outside
      continue;
    }
    const double t = num / denom;
    if (denom < 0) {
      if (t > t_near) {
        t_near = t;
        near_plane = static_cast<int>(i);
      }
    } else {
      t_far = std::min(t_far, t);
    }
    if (t_near > t_far) return false;
  }
  if (near_plane < 0 || t_near <= kMinT || t_near >= hit->t) return false;
  const auto& pl = p.planes[static_cast<std::size_t>(near_plane)];
  hit->t = t_near;
  hit->normal = Eigen::Vector3d(pl[0] * p.sin_yaw + pl[2] * p.cos_yaw, pl[1],
                                pl[0] * p.cos_yaw - pl[2] * p.sin_yaw);
  hit->kind = p.kind;
  hit->index = p.index;
  return true;
}

bool SceneRaycaster::castCylinder(const Cylinder& c, const Eigen::Vector3d& o,
                                  const Eigen::Vector3d& d, double t_max, double* t_out,
                                  Eigen::Vector3d* normal) {
  // Interval inside the infinite vertical cylinder ...
  const double ox = o.x() - c.x, oz = o.z() - c.z;
  const double a = d.x() * d.x() + d.z() * d.z();
  const double b = ox * d.x() + oz * d.z();
  const double cc = ox * ox + oz * oz - c.radius * c.radius;
  double t0, t1;
  bool side = true;
  if (a < 1e-18) {
    if (cc > 0) return false;
    t0 = -kInf;
    t1 = kInf;
  } else {
    const double disc = b * b - a * cc;
    if (disc < 0) return false;
    const double sq = std::sqrt(disc);
    t0 = (-b - sq) / a;
    t1 = (-b + sq) / a;
  }
  // ... intersected with the slab 0 <= y <= height.
  double s0 = -kInf, s1 = kInf;
  if (std::abs(d.y()) < 1e-15) {
    if (o.y() < 0 || o.y() > c.height) return false;
  } else {
    s0 = (0.0 - o.y()) / d.y();
    s1 = (c.height - o.y()) / d.y();
    if (s0 > s1) std::swap(s0, s1);
  }
  if (s0 > t0) {
    t0 = s0;
    side = false;
  }
  t1 = std::min(t1, s1);
  if (t0 > t1 || t0 <= kMinT || t0 >= t_max) return false;
  *t_out = t0;
  if (side) {
    *normal = Eigen::Vector3d(ox + t0 * d.x(), 0, oz + t0 * d.z()) / c.radius;
  } else {
    *normal = Eigen::Vector3d(0, d.y() < 0 ? 1.0 : -1.0, 0);
  }
  return true;
}

bool SceneRaycaster::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                          SurfaceHit* hit) const {
  hit->t = kInf;
  if (d.y() < 0 && o.y() > 0) {
    hit->t = -o.y() / d.y();
    hit->normal = Eigen::Vector3d::UnitY();
    hit->kind = SurfaceKind::kFloor;
    hit->index = -1;
  }
  for (const Prism& p : prisms_) {
    if (mayHit(p.bound_center, p.bound_radius, o, d, hit->t)) castPrism(p, o, d, hit);
  }
  auto castCylinders = [&](const std::vector<Cylinder>& cylinders, SurfaceKind kind) {
    for (std::size_t i = 0; i < cylinders.size(); ++i) {
      const Cylinder& c = cylinders[i];
      const Eigen::Vector3d center(c.x, c.height / 2, c.z);
      const double bound = std::sqrt(c.radius * c.radius + 0.25 * c.height * c.height);
      if (!mayHit(center, bound, o, d, hit->t)) continue;
      double t;
      Eigen::Vector3d n;
      if (castCylinder(c, o, d, hit->t, &t, &n)) {
        hit->t = t;
        hit->normal = n;
        hit->kind = kind;
        hit->index = static_cast<int>(i);
      }
    }
  };
  castCylinders(scene_.cylinders, SurfaceKind::kCylinder);
  castCylinders(rig_parts_, SurfaceKind::kRigPart);
  for (std::size_t i = 0; i < boards_.size(); ++i) {
    const Board& b = boards_[i];
    const double denom = b.normal.dot(d);
    if (std::abs(denom) < 1e-12) continue;
    const double t = b.normal.dot(b.center - o) / denom;
    if (t <= kMinT || t >= hit->t) continue;
    const Eigen::Vector3d q = o + t * d - b.center;
    if (std::abs(q.dot(b.right)) > b.half_board || std::abs(q.dot(b.down)) > b.half_board) continue;
    hit->t = t;
    hit->front = denom < 0;
    hit->normal = hit->front ? b.normal : Eigen::Vector3d(-b.normal);
    hit->kind = SurfaceKind::kMarker;
    hit->index = static_cast<int>(i);
  }
  if (!std::isfinite(hit->t)) return false;
  hit->point = o + hit->t * d;
  if (hit->kind == SurfaceKind::kFloor) hit->point.y() = 0.0;  // exactly on the plane
  if (hit->kind != SurfaceKind::kMarker) hit->front = true;
  return true;
}

double SceneRaycaster::radiance(const SurfaceHit& hit) const {
  const Eigen::Vector3d& p = hit.point;
  switch (hit.kind) {
    case SurfaceKind::kFloor:
      return texture_.floor(p.x(), p.z()) * shadowFactor(p.x(), p.z()) * shade(hit.normal);
    case SurfaceKind::kBox:
    case SurfaceKind::kCylinder:
    case SurfaceKind::kRamp:
      return texture_.solid(p) * shade(hit.normal);
    case SurfaceKind::kRigPart:
      return kRigGrey;
    case SurfaceKind::kMarker: {
      const Board& b = boards_[static_cast<std::size_t>(hit.index)];
      if (!hit.front) return 0.8 * texture_.solid(p);
      // Printed paper, evenly lit: no shading, so the detector sees full contrast.
      const Eigen::Vector3d q = p - b.center;
      const double a = q.dot(b.right), c = q.dot(b.down);
      if (std::abs(a) >= b.half_marker || std::abs(c) >= b.half_marker) return kMarkerWhite;
      const int col = std::clamp(static_cast<int>((a + b.half_marker) / (2 * b.half_marker) * 6), 0, 5);
      const int row = std::clamp(static_cast<int>((c + b.half_marker) / (2 * b.half_marker) * 6), 0, 5);
      return b.bits[static_cast<std::size_t>(row * 6 + col)] ? kMarkerWhite : kMarkerBlack;
    }
  }
  return kSkyGrey;
}

}  // namespace fslab
