#include "core/floor/heights.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core/utility.hpp>

namespace fslab {

std::optional<Eigen::Vector3d> intersectRays(const Eigen::Vector3d& oa, const Eigen::Vector3d& da,
                                             const Eigen::Vector3d& ob, const Eigen::Vector3d& db) {
  // Minimise |oa + s da - (ob + t db)|^2 over s, t.
  const Eigen::Vector3d w = oa - ob;
  const double a = da.dot(da), b = da.dot(db), c = db.dot(db);
  const double d = da.dot(w), e = db.dot(w);
  const double denom = a * c - b * b;
  if (!(std::abs(denom) > 1e-14 * a * c)) return std::nullopt;
  const double s = (b * e - c * d) / denom;
  const double t = (a * e - b * d) / denom;
  return 0.5 * ((oa + s * da) + (ob + t * db));
}

std::optional<Eigen::Vector3d> triangulateFloorPixel(const FloorRectification& rect, double u, double v,
                                                      double disparity) {
  const Eigen::Vector3d p_left = rect.floorPoint(u, v);
  const Eigen::Vector3d p_right = rect.floorPoint(u + disparity, v);
  return intersectRays(rect.leftCenter(), p_left - rect.leftCenter(), rect.rightCenter(),
                       p_right - rect.rightCenter());
}

namespace {

// |det| of a map's Jacobian at (u, v) by central differences (one-sided at the border).
double mapArea(const cv::Mat& map, int u, int v) {
  const int u0 = std::max(u - 1, 0), u1 = std::min(u + 1, map.cols - 1);
  const int v0 = std::max(v - 1, 0), v1 = std::min(v + 1, map.rows - 1);
  if (u1 == u0 || v1 == v0) return 1.0;
  const cv::Vec2f du = (map.at<cv::Vec2f>(v, u1) - map.at<cv::Vec2f>(v, u0)) / static_cast<float>(u1 - u0);
  const cv::Vec2f dv = (map.at<cv::Vec2f>(v1, u) - map.at<cv::Vec2f>(v0, u)) / static_cast<float>(v1 - v0);
  return std::abs(static_cast<double>(du[0]) * dv[1] - static_cast<double>(du[1]) * dv[0]);
}

}  // namespace

double noiseCorrelation(const RectificationMaps& maps, int u, int v) {
  auto widening = [](double area) { return area > 0 ? std::max(1.0, 2.25 / area) : 1.0; };
  return 0.5 * (widening(mapArea(maps.left_map, u, v)) + widening(mapArea(maps.right_map, u, v)));
}

double noiseWidening(const FloorParams& params, const RectificationMaps& maps, int u, int v) {
  const double rho = noiseCorrelation(maps, u, v);
  if (!params.subpixel || params.subpixel_method != SubpixelMethod::kRefined) return rho;
  return kRefinedCorrelationShare * rho;
}

double heightSigma(const FloorRectification& rect, const RectificationMaps& maps, int u, int v, double disparity,
                   const cv::Vec2f& sigma_d) {
  const auto lo = triangulateFloorPixel(rect, u, v, disparity - 0.5);
  const auto hi = triangulateFloorPixel(rect, u, v, disparity + 0.5);
  const double dy_dd = lo && hi ? std::abs(hi->y() - lo->y()) : rect.params().height_resolution;
  const double noise = sigma_d[0], other = sigma_d[1];
  return dy_dd * std::sqrt(noiseWidening(rect.params(), maps, u, v) * noise * noise + other * other);
}

std::vector<FloorSample> collectSamples(const FloorRectification& rect, const RectificationMaps& maps,
                                        const cv::Mat& disparity, const cv::Mat& sigma_d, int sample) {
  const cv::Mat& usable = maps.usable;
  std::vector<FloorSample> samples;
  const double hr = rect.params().height_resolution;
  for (int v = 0; v < usable.rows; v += sample) {
    const auto* ok = usable.ptr<unsigned char>(v);
    const float* disp = disparity.ptr<float>(v);
    for (int u = 0; u < usable.cols; u += sample) {
      if (!ok[u]) continue;
      FloorSample s;
      s.u = u;
      s.v = v;
      if (std::isfinite(disp[u])) {
        if (auto p = triangulateFloorPixel(rect, u, v, disp[u])) {
          s.valid = true;
          s.disparity = disp[u];
          s.point = *p;
          s.height_approx = disp[u] * hr;
          s.sigma = heightSigma(rect, maps, u, v, disp[u], sigma_d.at<cv::Vec2f>(v, u));
        }
      }
      samples.push_back(s);
    }
  }
  return samples;
}

HeightGrid buildHeightGrid(const FloorRectification& rect, const RectificationMaps& maps,
                           const cv::Mat& disparity, const cv::Mat& sigma_d, double cell) {
  const cv::Mat& usable = maps.usable;
  const TargetArea& area = rect.params().target_area;
  const double theta = area.direction_deg * M_PI / 180.0;
  const Eigen::Vector2d length_axis(std::sin(theta), std::cos(theta));  // (X, Z)
  const Eigen::Vector2d width_axis(-std::cos(theta), std::sin(theta));
  const Eigen::Vector2d center(area.center.x(), area.center.z());
  HeightGrid grid;
  grid.cell = cell;
  grid.cols = std::max(1, static_cast<int>(std::ceil(area.width / cell - 1e-9)));
  grid.rows = std::max(1, static_cast<int>(std::ceil(area.length / cell - 1e-9)));
  grid.cells.resize(static_cast<size_t>(grid.cols) * grid.rows);
  grid.width_axis = width_axis;
  const Eigen::Vector2d corner = center - 0.5 * area.width * width_axis - 0.5 * area.length * length_axis;
  for (int j = 0; j < grid.rows; ++j)
    for (int i = 0; i < grid.cols; ++i)
      grid.cells[static_cast<size_t>(j) * grid.cols + i].center_xz =
          corner + (i + 0.5) * cell * width_axis + (j + 0.5) * cell * length_axis;

  std::vector<double> sum(grid.cells.size(), 0.0), sumsq(grid.cells.size(), 0.0), sumvar(grid.cells.size(), 0.0);
  for (int v = 0; v < usable.rows; ++v) {
    const auto* ok = usable.ptr<unsigned char>(v);
    const float* disp = disparity.ptr<float>(v);
    for (int u = 0; u < usable.cols; ++u) {
      if (!ok[u] || !std::isfinite(disp[u])) continue;
      const auto p = triangulateFloorPixel(rect, u, v, disp[u]);
      if (!p) continue;
      const Eigen::Vector2d local(p->x() - corner.x(), p->z() - corner.y());
      const int i = static_cast<int>(std::floor(local.dot(width_axis) / cell));
      const int j = static_cast<int>(std::floor(local.dot(length_axis) / cell));
      if (i < 0 || j < 0 || i >= grid.cols || j >= grid.rows) continue;
      const size_t k = static_cast<size_t>(j) * grid.cols + i;
      HeightCell& c = grid.cells[k];
      const double y = p->y();
      if (c.count == 0) c.min = c.max = y;
      c.min = std::min(c.min, y);
      c.max = std::max(c.max, y);
      ++c.count;
      sum[k] += y;
      sumsq[k] += y * y;
      const double sigma = heightSigma(rect, maps, u, v, disp[u], sigma_d.at<cv::Vec2f>(v, u));
      sumvar[k] += sigma * sigma;
    }
  }
  for (size_t k = 0; k < grid.cells.size(); ++k) {
    HeightCell& c = grid.cells[k];
    if (c.count == 0) continue;
    c.mean = sum[k] / c.count;
    c.std = std::sqrt(std::max(0.0, sumsq[k] / c.count - c.mean * c.mean));
    c.sigma = std::sqrt(sumvar[k] / c.count);
  }
  return grid;
}

}  // namespace fslab
