#include "core/objects/point_cloud.h"

#include <cmath>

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

void addPoint(const LonglatRectification& rect, const CorrectionMaps& left_maps, int u, int v, float d,
              double min_range, PointCloud* cloud) {
  const auto p = closestPointMidpoint(rect.leftCenter(), rect.rayInWorld(u, v), rect.rightCenter(),
                                      rect.rayInWorld(u - d, v));
  if (!p || (*p - rect.leftCenter()).norm() < min_range || (*p - rect.rightCenter()).norm() < min_range) return;
  cloud->points.push_back(*p);
  cloud->image_uv.emplace_back(left_maps.full_x.at<float>(v, u), left_maps.full_y.at<float>(v, u));
  cloud->rect_uv.emplace_back(static_cast<float>(u), static_cast<float>(v));
}

}  // namespace

void triangulateMasked(const LonglatRectification& rect, const CorrectionMaps& left_maps,
                       const cv::Mat& disparity, const cv::Mat& mask, int sample, double min_range,
                       PointCloud* cloud) {
  for (int v = 0; v < disparity.rows; ++v) {
    const float* d = disparity.ptr<float>(v);
    const unsigned char* m = mask.ptr<unsigned char>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      if (m[u] && std::isfinite(d[u]) && (u % sample != 0 || v % sample != 0)) {
        addPoint(rect, left_maps, u, v, d[u], min_range, cloud);
      }
    }
  }
}

PointCloud triangulate(const LonglatRectification& rect, const CorrectionMaps& left_maps,
                       const cv::Mat& disparity, int sample, double min_range) {
  PointCloud cloud;
  for (int v = 0; v < disparity.rows; v += sample) {
    const float* d = disparity.ptr<float>(v);
    for (int u = 0; u < disparity.cols; u += sample) {
      if (!std::isfinite(d[u])) continue;
      addPoint(rect, left_maps, u, v, d[u], min_range, &cloud);
    }
  }
  return cloud;
}


}  // namespace fslab
