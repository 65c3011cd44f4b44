#include "core/objects/point_cloud.h"

#include <algorithm>
#include <cmath>

#include "core/util/parallel.h"

namespace fslab {

std::optional<Eigen::Vector3d> closestPointMidpoint(const Eigen::Vector3d& origin_a,
                                                    const Eigen::Vector3d& dir_a,
                                                    const Eigen::Vector3d& origin_b,
                                                    const Eigen::Vector3d& dir_b) {
  // Minimise |oa + s a - ob - t b|^2 over s, t.
  const Eigen::Vector3d w = origin_a - origin_b;
  const double aa = dir_a.dot(dir_a), bb = dir_b.dot(dir_b), ab = dir_a.dot(dir_b);
  const double aw = dir_a.dot(w), bw = dir_b.dot(w);
  const double den = aa * bb - ab * ab;
  if (den <= 1e-12 * aa * bb) return std::nullopt;
  const double s = (ab * bw - bb * aw) / den;
  const double t = (aa * bw - ab * aw) / den;
  if (s <= 0 || t <= 0) return std::nullopt;
  return 0.5 * ((origin_a + s * dir_a) + (origin_b + t * dir_b));
}

namespace {

// Sines and cosines of the rectification's longitude per column and latitude per row.
struct AngleTables {
  std::vector<double> sin_lon, cos_lon, sin_lat, cos_lat;
  explicit AngleTables(const LonglatRectification& rect, int cols, int rows) {
    for (int u = 0; u < cols; ++u) {
      sin_lon.push_back(std::sin(rect.longitude(u)));
      cos_lon.push_back(std::cos(rect.longitude(u)));
    }
    for (int v = 0; v < rows; ++v) {
      sin_lat.push_back(std::sin(rect.latitude(v)));
      cos_lat.push_back(std::cos(rect.latitude(v)));
    }
  }
};

// The rays are those of rect.rayInWorld(u, v) and rect.rayInWorld(u - d, v), the left
// one and the latitude from the tables.
void addPoint(const LonglatRectification& rect, const AngleTables& t, const CorrectionMaps& left_maps, int u,
              int v, float d, double min_range, PointCloud* cloud) {
  const double lon_r = rect.longitude(u - d);
  const auto p = closestPointMidpoint(
      rect.leftCenter(), rect.rayInWorld(t.sin_lon[u], t.cos_lon[u], t.sin_lat[v], t.cos_lat[v]),
      rect.rightCenter(), rect.rayInWorld(std::sin(lon_r), std::cos(lon_r), t.sin_lat[v], t.cos_lat[v]));
  if (!p || (*p - rect.leftCenter()).norm() < min_range || (*p - rect.rightCenter()).norm() < min_range) return;
  cloud->points.push_back(*p);
  cloud->image_uv.emplace_back(left_maps.full_x.at<float>(v, u), left_maps.full_y.at<float>(v, u));
  cloud->rect_uv.emplace_back(static_cast<float>(u), static_cast<float>(v));
}

// Rows v = 0, v_step, 2 v_step, ... of the disparity in parallel chunks, each chunk's
// points appended in row order (the same cloud as one pass down the rows). `take(v, u)`
// says whether pixel (u, v) is triangulated; u runs over 0, u_step, 2 u_step, ...
template <class Take>
void triangulateRows(const LonglatRectification& rect, const CorrectionMaps& left_maps,
                     const cv::Mat& disparity, int v_step, int u_step, double min_range, Take take,
                     PointCloud* cloud) {
  const int rows = (disparity.rows + v_step - 1) / v_step;
  const int chunks = std::min(rows, 64);
  std::vector<PointCloud> parts(chunks);
  const AngleTables tables(rect, disparity.cols, disparity.rows);
  parallelFor(cv::Range(0, chunks), [&](const cv::Range& range) {
    for (int c = range.start; c < range.end; ++c) {
      PointCloud& part = parts[c];
      for (int k = rows * c / chunks; k < rows * (c + 1) / chunks; ++k) {
        const int v = k * v_step;
        const float* d = disparity.ptr<float>(v);
        for (int u = 0; u < disparity.cols; u += u_step) {
          if (std::isfinite(d[u]) && take(v, u)) addPoint(rect, tables, left_maps, u, v, d[u], min_range, &part);
        }
      }
    }
  });
  std::size_t total = cloud->size();
  for (const PointCloud& part : parts) total += part.size();
  cloud->points.reserve(total);
  cloud->image_uv.reserve(total);
  cloud->rect_uv.reserve(total);
  for (const PointCloud& part : parts) {
    cloud->points.insert(cloud->points.end(), part.points.begin(), part.points.end());
    cloud->image_uv.insert(cloud->image_uv.end(), part.image_uv.begin(), part.image_uv.end());
    cloud->rect_uv.insert(cloud->rect_uv.end(), part.rect_uv.begin(), part.rect_uv.end());
  }
}

}  // namespace

void triangulateMasked(const LonglatRectification& rect, const CorrectionMaps& left_maps,
                       const cv::Mat& disparity, const cv::Mat& mask, int sample, double min_range,
                       PointCloud* cloud) {
  triangulateRows(rect, left_maps, disparity, 1, 1, min_range, [&](int v, int u) {
    return mask.ptr<unsigned char>(v)[u] && (u % sample != 0 || v % sample != 0);
  }, cloud);
}

PointCloud triangulate(const LonglatRectification& rect, const CorrectionMaps& left_maps,
                       const cv::Mat& disparity, int sample, double min_range) {
  PointCloud cloud;
  triangulateRows(rect, left_maps, disparity, sample, sample, min_range, [](int, int) { return true; }, &cloud);
  return cloud;
}

}  // namespace fslab
