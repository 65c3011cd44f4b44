#include "core/objects/object_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

namespace fslab {
namespace {

double percentile(std::vector<double> v, double q) {
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q / 100.0 * (v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

constexpr float kNoPoint = std::numeric_limits<float>::lowest();

// The footprint grid: cells of the object's bounding box with a margin for the closing.
// `top` (CV_32FC1, same grid) receives each cell's greatest point height, kNoPoint where the
// cell holds no point.
cv::Mat footprintCells(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& heights,
                       const ModelOptions& o, int* i0, int* j0, cv::Mat* top) {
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
  *top = cv::Mat(counts.size(), CV_32FC1, cv::Scalar(kNoPoint));
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const int r = cells[k].second - *j0, c = cells[k].first - *i0;
    ++counts.at<int>(r, c);
    float& t = top->at<float>(r, c);
    t = std::max(t, static_cast<float>(heights[k]));
  }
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

// Volume (Yamaguchi's chapter, Fig. 7(b): the ellipse whose inside carries the height):
// the sum over the footprint cells of cell area x the cell's height above the background.
// A cell's height is its highest point (a cell on a wall holds the wall up to the top),
// capped at the object's height so that a stray match above the top adds nothing; cells
// without points (gaps closed, holes filled: parts hidden behind a higher part) take the
// mean of the measured cells within the closing square around them, else the object's
// height.
double footprintVolume(const cv::Mat& occupied, const cv::Mat& top, double height, const ModelOptions& o) {
  cv::Mat measured = top > kNoPoint, h;
  cv::min(top, static_cast<float>(height), h);
  h.setTo(0, ~measured);
  cv::Mat sum, count;
  const int close = static_cast<int>(std::lround(o.footprint_close / o.footprint_cell));
  const cv::Size k(2 * close + 1, 2 * close + 1);
  cv::boxFilter(h, sum, CV_32F, k, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::Mat ones;
  measured.convertTo(ones, CV_32F, 1.0 / 255);
  cv::boxFilter(ones, count, CV_32F, k, {-1, -1}, false, cv::BORDER_CONSTANT);
  double total = 0;
  for (int r = 0; r < occupied.rows; ++r) {
    for (int c = 0; c < occupied.cols; ++c) {
      if (!occupied.at<unsigned char>(r, c)) continue;
      if (measured.at<unsigned char>(r, c)) total += h.at<float>(r, c);
      else total += count.at<float>(r, c) > 0.5f ? sum.at<float>(r, c) / count.at<float>(r, c) : height;
    }
  }
  return total * o.footprint_cell * o.footprint_cell;
}

}  // namespace

ObjectModel fitObjectModel(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& heights,
                           const ModelOptions& o) {
  ObjectModel m;
  m.points = static_cast<int>(points.size());
  if (points.size() != heights.size()) throw std::invalid_argument("fitObjectModel: one height per point");
  if (points.empty()) return m;
  int i0 = 0, j0 = 0;
  cv::Mat top;
  const cv::Mat occupied = footprintCells(points, heights, o, &i0, &j0, &top);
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

  const double level = percentile(heights, o.height_percentile);
  std::vector<double> band;
  for (double h : heights) {
    if (h <= level && h >= level - o.top_band) band.push_back(h);
  }
  m.height = band.empty() ? level : percentile(band, 50);
  m.volume = footprintVolume(occupied, top, m.height, o);
  return m;
}

}  // namespace fslab
