#include "core/synth/truth.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include <Eigen/Eigenvalues>

#include "core/synth/raycast.h"

namespace fslab {
namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

// A primitive's footprint as a point test plus its bounding box in (X, Z).
struct Footprint {
  std::function<bool(double, double)> contains;
  double x0, x1, z0, z1, height, min_size;
};

Footprint rectangle(double cx, double cz, double width, double length, double yaw_deg, double height) {
  const double yaw = yaw_deg * kPi / 180.0, sy = std::sin(yaw), cy = std::cos(yaw);
  const double ex = std::abs(sy) * length / 2 + std::abs(cy) * width / 2;
  const double ez = std::abs(cy) * length / 2 + std::abs(sy) * width / 2;
  return {[=](double x, double z) {
            const LocalXZ l = toFootprint(x, z, cx, cz, sy, cy);
            return std::abs(l.s) <= length / 2 && std::abs(l.w) <= width / 2;
          },
          cx - ex, cx + ex, cz - ez, cz + ez, height, std::min(width, length)};
}

json objectsJson(const Scene& s) {
  json out = json::array();
  for (const Box& b : s.boxes) {
    out.push_back({{"type", "box"}, {"label", b.label}, {"x", b.x}, {"z", b.z}, {"width", b.width},
                   {"length", b.length}, {"height", b.height}, {"yaw_deg", b.yaw_deg}});
  }
  for (const Cylinder& c : s.cylinders) {
    out.push_back({{"type", "cylinder"}, {"label", c.label}, {"x", c.x}, {"z", c.z},
                   {"radius", c.radius}, {"height", c.height}});
  }
  for (const Ramp& r : s.ramps) {
    out.push_back({{"type", "ramp"}, {"label", r.label}, {"x", r.x}, {"z", r.z}, {"width", r.width},
                   {"length", r.length}, {"height", r.height}, {"yaw_deg", r.yaw_deg}});
  }
  return out;
}

}  // namespace

std::vector<ObjectTruth> objectTruths(const Scene& s) {
  std::vector<std::string> order;  // first appearance, boxes, then cylinders, then ramps
  std::map<std::string, std::vector<Footprint>> groups;
  auto add = [&](const std::string& label, const std::string& fallback, Footprint f) {
    const std::string key = label.empty() ? fallback : label;
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(std::move(f));
  };
  for (std::size_t i = 0; i < s.boxes.size(); ++i) {
    const Box& b = s.boxes[i];
    add(b.label, "box[" + std::to_string(i) + "]",
        rectangle(b.x, b.z, b.width, b.length, b.yaw_deg, b.height));
  }
  for (std::size_t i = 0; i < s.cylinders.size(); ++i) {
    const Cylinder& c = s.cylinders[i];
    add(c.label, "cylinder[" + std::to_string(i) + "]",
        {[c](double x, double z) { return std::hypot(x - c.x, z - c.z) <= c.radius; }, c.x - c.radius,
         c.x + c.radius, c.z - c.radius, c.z + c.radius, c.height, 2 * c.radius});
  }
  for (std::size_t i = 0; i < s.ramps.size(); ++i) {
    const Ramp& r = s.ramps[i];
    add(r.label, "ramp[" + std::to_string(i) + "]",
        rectangle(r.x, r.z, r.width, r.length, r.yaw_deg, r.height));
  }

  std::vector<ObjectTruth> out;
  for (const std::string& label : order) {
    const std::vector<Footprint>& parts = groups[label];
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, z0 = x0, z1 = -x0, min_size = x0;
    ObjectTruth t;
    t.label = label;
    for (const Footprint& f : parts) {
      x0 = std::min(x0, f.x0);
      x1 = std::max(x1, f.x1);
      z0 = std::min(z0, f.z0);
      z1 = std::max(z1, f.z1);
      min_size = std::min(min_size, f.min_size);
      t.height = std::max(t.height, f.height);
    }
    // Cell-centred samples of the union of the parts' footprints, about 200 across the
    // smallest side; the cells tile the bounding box exactly.
    const int nx = std::max(1, static_cast<int>(std::lround((x1 - x0) / (min_size / 200))));
    const int nz = std::max(1, static_cast<int>(std::lround((z1 - z0) / (min_size / 200))));
    const double step_x = (x1 - x0) / nx, step_z = (z1 - z0) / nz;
    double n = 0, sx = 0, sz = 0, sxx = 0, sxz = 0, szz = 0, volume = 0;
    for (int iz = 0; iz < nz; ++iz) {
      const double z = z0 + (iz + 0.5) * step_z;
      for (int ix = 0; ix < nx; ++ix) {
        const double x = x0 + (ix + 0.5) * step_x;
        bool inside = false;
        for (const Footprint& f : parts) inside = inside || f.contains(x, z);
        if (!inside) continue;
        volume += s.heightAt(x, z);
        n += 1;
        sx += x;
        sz += z;
        sxx += x * x;
        sxz += x * z;
        szz += z * z;
      }
    }
    if (n == 0) continue;
    t.x = sx / n;
    t.z = sz / n;
    t.area = n * step_x * step_z;
    t.volume = volume * step_x * step_z;
    Eigen::Matrix2d cov;  // rows/cols: X, Z
    cov << sxx / n - t.x * t.x, sxz / n - t.x * t.z, sxz / n - t.x * t.z, szz / n - t.z * t.z;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const Eigen::Vector2d major_axis = eig.eigenvectors().col(1);
    t.major = 4 * std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
    t.minor = 4 * std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
    double angle = std::atan2(major_axis.x(), major_axis.y()) * 180.0 / kPi;  // from +Z toward +X
    // (-90, 90]; an axis within 1e-6 deg of -90 is the same axis as +90.
    while (angle <= -90 + 1e-6) angle += 180;
    while (angle > 90 + 1e-6) angle -= 180;
    t.angle_deg = angle;
    out.push_back(t);
  }
  return out;
}

json truthToJson(const Scene& s) {
  json j;
  j["format"] = "fslab.synth-truth.v1";
  j["scene"] = s.name;
  j["poses"] = json::object();
  for (const RigCamera& cam : s.rig.cameras) {
    if (!cam.pose) continue;
    const Eigen::Quaterniond& q = cam.pose->orientation;
    const Eigen::Vector3d& p = cam.pose->position;
    j["poses"][cam.name] = {{"position", {p.x(), p.y(), p.z()}},
                            {"orientation", {q.w(), q.x(), q.y(), q.z()}}};
  }
  j["objects"] = objectsJson(s);
  j["object_summaries"] = json::array();
  for (const ObjectTruth& t : objectTruths(s)) {
    j["object_summaries"].push_back({{"label", t.label}, {"X", t.x}, {"Z", t.z},
                                     {"angle_deg", t.angle_deg}, {"major", t.major},
                                     {"minor", t.minor}, {"height", t.height}, {"area", t.area},
                                     {"volume", t.volume}});
  }
  json parts = json::array();
  for (const Cylinder& c : rigParts(s)) {
    parts.push_back({{"type", "cylinder"}, {"label", c.label}, {"x", c.x}, {"z", c.z},
                     {"radius", c.radius}, {"height", c.height}});
  }
  j["rig_parts"] = parts;

  // Heights at cell centres: X = x_min + (col + 0.5) cell, Z = z_min + (row + 0.5) cell.
  const TruthArea& a = s.truth_area;
  const int cols = static_cast<int>(std::ceil(a.width / a.cell - 1e-9));
  const int rows = static_cast<int>(std::ceil(a.length / a.cell - 1e-9));
  const double x_min = a.x - a.width / 2, z_min = a.z - a.length / 2;
  json heights = json::array();
  for (int r = 0; r < rows; ++r) {
    json row = json::array();
    for (int c = 0; c < cols; ++c) {
      const double h = s.heightAt(x_min + (c + 0.5) * a.cell, z_min + (r + 0.5) * a.cell);
      row.push_back(std::round(h * 1e6) / 1e6);  // 1 um is far below any measurement
    }
    heights.push_back(row);
  }
  j["height_grid"] = {{"x_min", x_min}, {"z_min", z_min}, {"cell", a.cell}, {"cols", cols},
                      {"rows", rows}, {"heights", heights}};
  return j;
}

}  // namespace fslab
