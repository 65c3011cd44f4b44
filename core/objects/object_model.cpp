#include "core/objects/object_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

namespace fslab {
namespace {

double percentile(std::vector<double> v, double q) {
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q / 100.0 * (v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// The footprint grid: cells of the object's bounding box with a margin for the closing.
cv::Mat footprintCells(const std::vector<Eigen::Vector3d>& points, const ModelOptions& o, int* i0, int* j0) {
  int i_min = INT32_MAX, i_max = INT32_MIN, j_min = INT32_MAX, j_max = INT32_MIN;
  std::vector<std::pair<int, int>> cells;
  cells.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    const int i = static_cast<int>(std::floor(p.x() / o.footprint_cell));
    const int j = static_cast<int>(std::floor(p.z() / o.footprint_cell));
    cells.emplace_back(i, j);
    i_min = std::min(i_min, i), i_max = std::max(i_max, i), j_min = std::min(j_min, j), j_max = std::max(j_max, j);
  }
  const int close = static_cast<int>(std::lround(o.footprint_close / o.footprint_cell));
  const int margin = close + 1;
  *i0 = i_min - margin;
  *j0 = j_min - margin;
  cv::Mat counts = cv::Mat::zeros(j_max - j_min + 1 + 2 * margin, i_max - i_min + 1 + 2 * margin, CV_32SC1);
  for (const auto& [i, j] : cells) ++counts.at<int>(j - *j0, i - *i0);
  cv::Mat occupied = counts >= o.footprint_min_points;
  if (close > 0) {
    const int k = 2 * close + 1;
    cv::morphologyEx(occupied, occupied, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
  }
  // Fill enclosed holes: whatever the outside (from the corner) does not reach.
  cv::Mat outside = occupied.clone();
  cv::floodFill(outside, cv::Point(0, 0), cv::Scalar(128));
  occupied.setTo(255, outside == 0);
  return occupied;
}

}  // namespace

ObjectModel fitObjectModel(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& heights,
                           const ModelOptions& o) {
  ObjectModel m;
  m.points = static_cast<int>(points.size());
  if (points.empty()) return m;
  int i0 = 0, j0 = 0;
  const cv::Mat occupied = footprintCells(points, o, &i0, &j0);
  // Moments of the union of the occupied cells: their centres', plus each square's own
  // cell^2 / 12 about its centre on both axes.
  double n = 0, sx = 0, sz = 0, sxx = 0, sxz = 0, szz = 0;
  for (int r = 0; r < occupied.rows; ++r) {
    for (int c = 0; c < occupied.cols; ++c) {
      if (!occupied.at<unsigned char>(r, c)) continue;
      const double x = (i0 + c + 0.5) * o.footprint_cell, z = (j0 + r + 0.5) * o.footprint_cell;
      n += 1, sx += x, sz += z, sxx += x * x, sxz += x * z, szz += z * z;
    }
  }
  if (n == 0) return m;
  m.x = sx / n;
  m.z = sz / n;
  m.area = n * o.footprint_cell * o.footprint_cell;
  const double own = o.footprint_cell * o.footprint_cell / 12;
  Eigen::Matrix2d cov;  // X, Z
  cov << sxx / n - m.x * m.x + own, sxz / n - m.x * m.z, sxz / n - m.x * m.z, szz / n - m.z * m.z + own;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  m.major = 4 * std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  m.minor = 4 * std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);
  double angle = std::atan2(axis.x(), axis.y()) * 180.0 / M_PI;  // from +Z toward +X
  while (angle <= -90) angle += 180;
  while (angle > 90) angle -= 180;
  m.angle_deg = angle;

  const double top = percentile(heights, o.height_percentile);
  std::vector<double> band;
  for (double h : heights) {
    if (h <= top && h >= top - o.top_band) band.push_back(h);
  }
  m.height = band.empty() ? top : percentile(band, 50);
  return m;
}

}  // namespace fslab
