#include "core/floor/profile.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename HeightAt>
HeightProfile alongSection(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step, HeightAt height_at) {
  HeightProfile p;
  p.distance = sectionDistances(a, b, step);
  const double length = (b - a).norm();
  const Eigen::Vector2d dir = length > 0 ? Eigen::Vector2d((b - a) / length) : Eigen::Vector2d::Zero();
  p.height.reserve(p.distance.size());
  for (double s : p.distance) p.height.push_back(height_at(a + s * dir));
  return p;
}

}  // namespace

std::vector<double> sectionDistances(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step) {
  if (!(step > 0) || !std::isfinite(step)) throw InputError("profile step: must be > 0");
  const double length = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(length / step - 1e-9)));
  std::vector<double> d;
  d.reserve(n + 1);
  for (int i = 0; i < n; ++i) d.push_back(i * step);
  d.push_back(length);
  return d;
}

HeightGridFrame gridFrame(const HeightGrid& grid) {
  HeightGridFrame f;
  f.cell = grid.cell;
  if (grid.cells.empty() || grid.cell <= 0) return f;
  const Eigen::Vector2d c00 = grid.cells[0].center_xz;
  if (grid.cols > 1) {
    f.width_axis = (grid.cells[1].center_xz - c00).normalized();
    f.length_axis = Eigen::Vector2d(f.width_axis.y(), -f.width_axis.x());
  } else if (grid.rows > 1) {
    f.length_axis = (grid.cells[grid.cols].center_xz - c00).normalized();
    f.width_axis = Eigen::Vector2d(-f.length_axis.y(), f.length_axis.x());
  } else if (grid.width_axis.squaredNorm() > 0) {  // one cell: its centre says no direction
    f.width_axis = grid.width_axis;
    f.length_axis = Eigen::Vector2d(f.width_axis.y(), -f.width_axis.x());
  }
  f.corner = c00 - 0.5 * grid.cell * (f.width_axis + f.length_axis);
  return f;
}

int cellIndexAt(const HeightGrid& grid, const HeightGridFrame& frame, const Eigen::Vector2d& xz) {
  if (frame.cell <= 0) return -1;
  const Eigen::Vector2d local = xz - frame.corner;
  const double fi = std::floor(local.dot(frame.width_axis) / frame.cell);
  const double fj = std::floor(local.dot(frame.length_axis) / frame.cell);
  if (!(fi >= 0 && fj >= 0 && fi < grid.cols && fj < grid.rows)) return -1;
  return static_cast<int>(fj) * grid.cols + static_cast<int>(fi);
}

std::array<Eigen::Vector2d, 4> cellCorners(const HeightGrid& grid, const HeightGridFrame& frame, int k) {
  const int i = k % grid.cols, j = k / grid.cols;
  const Eigen::Vector2d w = frame.cell * frame.width_axis, l = frame.cell * frame.length_axis;
  const Eigen::Vector2d c = frame.corner + i * w + j * l;
  return {c, c + w, c + w + l, c + l};
}

HeightProfile sampleProfile(const HeightGrid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                            double step) {
  const HeightGridFrame frame = gridFrame(grid);
  return alongSection(a, b, step, [&](const Eigen::Vector2d& xz) {
    const int k = cellIndexAt(grid, frame, xz);
    return k >= 0 && grid.cells[k].count > 0 ? grid.cells[k].mean : kNaN;
  });
}

HeightProfile sampleProfile(const std::function<double(double x, double z)>& height_at, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b, double step) {
  return alongSection(a, b, step, [&](const Eigen::Vector2d& xz) { return height_at(xz.x(), xz.y()); });
}

HeightProfile sampleProfile(const std::vector<FloorSample>& samples, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b, double half_width, SampleHeight which) {
  const double length = (b - a).norm();
  HeightProfile p;
  if (length <= 0) return p;
  const Eigen::Vector2d dir = (b - a) / length;
  std::vector<std::array<double, 3>> hits;  // distance, height, sigma
  for (const FloorSample& s : samples) {
    if (!s.valid) continue;
    const Eigen::Vector2d d = Eigen::Vector2d(s.point.x(), s.point.z()) - a;
    const double along = d.dot(dir);
    const double across = d.x() * dir.y() - d.y() * dir.x();
    if (along < 0 || along > length || std::abs(across) > half_width) continue;
    hits.push_back({along, which == SampleHeight::kMeasured ? s.point.y() : s.height_approx, s.sigma});
  }
  std::sort(hits.begin(), hits.end());
  for (const auto& [along, h, sigma] : hits) {
    p.distance.push_back(along);
    p.height.push_back(h);
    if (which == SampleHeight::kMeasured) p.sigma.push_back(sigma);
  }
  return p;
}

std::string profileCsv(const std::vector<NamedProfile>& profiles, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double length = (b - a).norm();
  if (!(length > 0)) throw InputError("profile CSV: the section has no length");
  const Eigen::Vector2d dir = (b - a) / length;
  std::string out = "series,distance,X,Z,height,sigma\n";
  size_t rows = 0;
  char buf[160];
  for (const NamedProfile& np : profiles) {
    if (np.name.find_first_of(",\"\r\n") != std::string::npos)
      throw InputError("profile CSV: series name \"" + np.name + "\" holds a comma, quote or line break");
    const HeightProfile& p = np.profile;
    for (size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d xz = a + p.distance[i] * dir;
      std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f,", p.distance[i], xz.x(), xz.y());
      out += np.name + "," + buf;
      if (std::isfinite(p.height[i])) {
        std::snprintf(buf, sizeof buf, "%.6f", p.height[i]);
        out += buf;
      }
      out += ",";
      if (i < p.sigma.size() && std::isfinite(p.sigma[i])) {
        std::snprintf(buf, sizeof buf, "%.6f", p.sigma[i]);
        out += buf;
      }
      out += "\n";
      ++rows;
    }
  }
  if (rows == 0) throw InputError("profile CSV: no profile point to write (choose a section with data)");
  return out;
}

void writeProfileCsv(const std::filesystem::path& path, const std::vector<NamedProfile>& profiles,
                     const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  std::string csv;
  try {
    csv = profileCsv(profiles, a, b);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  writeFileAtomic(path, csv);
}

}  // namespace fslab
