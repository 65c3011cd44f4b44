#include "core/synth/scene.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/synth/raycast.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Tripod column (rigParts): how far behind the rig's centre, how thick, and how far below
// the optical centres its top (the mounting plate) ends.
constexpr double kColumnBehind = 0.12, kColumnRadius = 0.025, kColumnGap = 0.10;

LocalXZ footprint(double x, double z, double cx, double cz, double yaw_deg) {
  const double yaw = yaw_deg * kPi / 180.0;
  return toFootprint(x, z, cx, cz, std::sin(yaw), std::cos(yaw));
}

void require(bool ok, const std::string& key, const std::string& problem) {
  if (!ok) throw InputError(key + ": " + problem);
}

void requirePositive(double v, const std::string& key) {
  require(std::isfinite(v) && v > 0, key, "must be > 0");
}

void requireFinite(double v, const std::string& key) {
  require(std::isfinite(v), key, "must be a finite number");
}

std::string at(const char* list, std::size_t i) { return std::string(list) + "[" + std::to_string(i) + "]."; }

}  // namespace

double Scene::heightAt(double x, double z) const {
  double h = 0.0;
  for (const Box& b : boxes) {
    const LocalXZ l = footprint(x, z, b.x, b.z, b.yaw_deg);
    if (std::abs(l.s) <= b.length / 2 && std::abs(l.w) <= b.width / 2) h = std::max(h, b.height);
  }
  for (const Cylinder& c : cylinders) {
    if (std::hypot(x - c.x, z - c.z) <= c.radius) h = std::max(h, c.height);
  }
  for (const Ramp& r : ramps) {
    const LocalXZ l = footprint(x, z, r.x, r.z, r.yaw_deg);
    if (std::abs(l.s) <= r.length / 2 && std::abs(l.w) <= r.width / 2) {
      h = std::max(h, r.height * (l.s + r.length / 2) / r.length);
    }
  }
  return h;
}

Landmarks Scene::landmarks() const {
  Landmarks out;
  for (const MarkerBoard& m : markers) {
    Landmark l;
    l.id = m.landmark_id;
    l.position = m.center;
    l.marker = Marker{"aruco", "DICT_4X4_50", m.aruco_id};
    out.landmarks.push_back(l);
  }
  return out;
}

void Scene::validate() const {
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    requireFinite(b.x, at("boxes", i) + "x");
    requireFinite(b.z, at("boxes", i) + "z");
    requirePositive(b.width, at("boxes", i) + "width");
    requirePositive(b.length, at("boxes", i) + "length");
    requirePositive(b.height, at("boxes", i) + "height");
    requireFinite(b.yaw_deg, at("boxes", i) + "yaw_deg");
  }
  for (std::size_t i = 0; i < cylinders.size(); ++i) {
    const Cylinder& c = cylinders[i];
    requireFinite(c.x, at("cylinders", i) + "x");
    requireFinite(c.z, at("cylinders", i) + "z");
    requirePositive(c.radius, at("cylinders", i) + "radius");
    requirePositive(c.height, at("cylinders", i) + "height");
  }
  for (std::size_t i = 0; i < ramps.size(); ++i) {
    const Ramp& r = ramps[i];
    requireFinite(r.x, at("ramps", i) + "x");
    requireFinite(r.z, at("ramps", i) + "z");
    requirePositive(r.width, at("ramps", i) + "width");
    requirePositive(r.length, at("ramps", i) + "length");
    requirePositive(r.height, at("ramps", i) + "height");
    requireFinite(r.yaw_deg, at("ramps", i) + "yaw_deg");
  }
  for (std::size_t i = 0; i < shadows.size(); ++i) {
    const Shadow& s = shadows[i];
    requireFinite(s.x, at("shadows", i) + "x");
    requireFinite(s.z, at("shadows", i) + "z");
    requirePositive(s.width, at("shadows", i) + "width");
    requirePositive(s.length, at("shadows", i) + "length");
    requireFinite(s.yaw_deg, at("shadows", i) + "yaw_deg");
    require(s.factor >= 0 && s.factor <= 1, at("shadows", i) + "factor", "must be in [0, 1]");
  }
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const MarkerBoard& m = markers[i];
    require(!m.landmark_id.empty(), at("markers", i) + "landmark_id", "must not be empty");
    require(m.center.allFinite(), at("markers", i) + "center", "must be finite");
    require(m.normal.allFinite() && m.normal.norm() > 1e-9, at("markers", i) + "normal",
            "must be a non-zero vector");
    requirePositive(m.size, at("markers", i) + "size");
    require(m.aruco_id >= 0 && m.aruco_id < 50, at("markers", i) + "aruco_id",
            "must be in 0..49 (DICT_4X4_50)");
    for (std::size_t k = 0; k < i; ++k) {
      require(markers[k].landmark_id != m.landmark_id, at("markers", i) + "landmark_id",
              "'" + m.landmark_id + "' used twice");
      require(markers[k].aruco_id != m.aruco_id, at("markers", i) + "aruco_id",
              std::to_string(m.aruco_id) + " used twice");
    }
  }
  requirePositive(texture_scale, "texture_scale");
  requirePositive(gain_left, "gain_left");
  requirePositive(gain_right, "gain_right");
  require(std::isfinite(noise_sigma) && noise_sigma >= 0, "noise_sigma", "must be >= 0");
  require(supersample >= 1 && supersample <= 8, "supersample", "must be in 1..8");
  requirePositive(truth_area.width, "truth_area.width");
  requirePositive(truth_area.length, "truth_area.length");
  requirePositive(truth_area.cell, "truth_area.cell");
  require(truth_area.width / truth_area.cell <= 1e4 && truth_area.length / truth_area.cell <= 1e4,
          "truth_area.cell", "too small for the area (more than 10000 cells a side)");
  require(!rig.cameras.empty(), "rig.cameras", "must hold at least one camera");
  for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCamera& c = rig.cameras[i];
    const std::string key = "rig.cameras[" + std::to_string(i) + "]";
    require(c.width > 0 && c.height > 0, key + ".image_size", "must be > 0");
    limits::checkImageSize(c.width, c.height, key + ".image_size");
    require(c.pose.has_value(), key + ".pose", "missing: a synthetic scene needs true poses");
    try {
      c.model.validate();
    } catch (const InputError& e) {
      throw InputError(key + ".model." + e.what());
    }
  }
}

std::vector<Cylinder> rigParts(const Scene& scene) {
  if (!scene.rig_in_view) return {};
  const RigCamera* left = scene.rig.find("left");
  const RigCamera* right = scene.rig.find("right");
  if (!left || !right || !left->pose || !right->pose) return {};
  const Eigen::Vector3d mid = 0.5 * (left->pose->position + right->pose->position);
  // "Behind": against the optical axis, on the base plane; a rig looking straight down
  // uses its image-up direction instead.
  Eigen::Vector3d back = -(left->pose->orientation * Eigen::Vector3d::UnitZ());
  back.y() = 0;
  if (back.norm() < 0.2) {
    back = left->pose->orientation * Eigen::Vector3d(0, -1, 0);
    back.y() = 0;
  }
  back.normalize();
  Cylinder column;
  column.x = mid.x() + kColumnBehind * back.x();
  column.z = mid.z() + kColumnBehind * back.z();
  column.radius = kColumnRadius;
  column.height = std::max(0.05, mid.y() - kColumnGap);
  column.label = "tripod";
  return {column};
}

}  // namespace fslab
