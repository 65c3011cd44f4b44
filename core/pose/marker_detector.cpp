#include "core/pose/marker_detector.h"

#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace fslab {

void MarkerDetectOptions::check() const {
  auto fail = [](const std::string& what) { throw InputError("marker detection options: " + what); };
  if (!(search_radius_px > 0)) fail("search_radius_px: must be > 0");
  if (!(margin_px >= 0)) fail("margin_px: must be >= 0");
  if (!(view_scale > 0) || view_scale > 8) fail("view_scale: must be in (0, 8]");
}

int arucoDictionaryId(const std::string& name) {
  static const std::map<std::string, int> kNames = {
#define FSLAB_DICT(n) {#n, cv::aruco::n}
      FSLAB_DICT(DICT_4X4_50),   FSLAB_DICT(DICT_4X4_100),  FSLAB_DICT(DICT_4X4_250),
      FSLAB_DICT(DICT_4X4_1000), FSLAB_DICT(DICT_5X5_50),   FSLAB_DICT(DICT_5X5_100),
      FSLAB_DICT(DICT_5X5_250),  FSLAB_DICT(DICT_5X5_1000), FSLAB_DICT(DICT_6X6_50),
      FSLAB_DICT(DICT_6X6_100),  FSLAB_DICT(DICT_6X6_250),  FSLAB_DICT(DICT_6X6_1000),
      FSLAB_DICT(DICT_7X7_50),   FSLAB_DICT(DICT_7X7_100),  FSLAB_DICT(DICT_7X7_250),
      FSLAB_DICT(DICT_7X7_1000), FSLAB_DICT(DICT_ARUCO_ORIGINAL),
#undef FSLAB_DICT
  };
  auto it = kNames.find(name);
  if (it == kNames.end()) throw InputError("marker dictionary '" + name + "' is not supported");
  return it->second;
}

namespace {

struct Found {
  int id;
  Eigen::Vector2d centre;
};

// Intersection of the diagonals c0-c2 and c1-c3 of a detected quadrilateral.
Eigen::Vector2d diagonalIntersection(const std::vector<cv::Point2f>& c) {
  const Eigen::Vector3d a0(c[0].x, c[0].y, 1), a2(c[2].x, c[2].y, 1);
  const Eigen::Vector3d a1(c[1].x, c[1].y, 1), a3(c[3].x, c[3].y, 1);
  const Eigen::Vector3d x = a0.cross(a2).cross(a1.cross(a3));
  if (std::abs(x.z()) < 1e-12) {
    return Eigen::Vector2d((a0.x() + a1.x() + a2.x() + a3.x()) / 4, (a0.y() + a1.y() + a2.y() + a3.y()) / 4);
  }
  return x.head<2>() / x.z();
}

std::vector<Found> detect(const cv::Mat& gray, int dictionary_id, bool subpixel) {
  cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(dictionary_id);
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  if (subpixel) params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(gray, dictionary, corners, ids, params);
  std::vector<Found> found;
  for (size_t i = 0; i < ids.size(); ++i) found.push_back({ids[i], diagonalIntersection(corners[i])});
  return found;
}

int checkedDictionary(const Marker& marker) {
  if (marker.type != "aruco") {
    throw InputError("marker type '" + marker.type + "' is not supported (supported: aruco)");
  }
  return arucoDictionaryId(marker.dictionary);
}

}  // namespace

std::optional<Eigen::Vector2d> detectMarkerNear(const cv::Mat& gray, const CameraModel& model,
                                                const Marker& marker,
                                                const Eigen::Vector3d& predicted_ray,
                                                const MarkerDetectOptions& options) {
  options.check();
  const int dictionary_id = checkedDictionary(marker);
  const Eigen::Vector3d axis = predicted_ray.normalized();
  Eigen::Vector2d predicted;
  Eigen::Matrix<double, 2, 3> d_pixel_d_ray;
  if (!axis.allFinite() || !model.project(axis, &predicted, &d_pixel_d_ray)) return std::nullopt;

  // The local view's frame (cam_from_view columns): x roughly along the camera's x, z
  // along the predicted ray, right-handed so the marker is not mirrored.
  Eigen::Vector3d ex = Eigen::Vector3d::UnitX() - axis.x() * axis;
  if (ex.norm() < 0.1) ex = Eigen::Vector3d::UnitY() - axis.y() * axis;
  ex.normalize();
  const Eigen::Vector3d ey = axis.cross(ex);
  Eigen::Matrix3d cam_from_view;
  cam_from_view << ex, ey, axis;

  // Pixels per radian of the fisheye image around the prediction (the projection's
  // Jacobian on the tangent plane); the view keeps that resolution times view_scale.
  Eigen::Matrix<double, 3, 2> tangent;
  tangent << ex, ey;
  const double fisheye_px_per_rad = std::sqrt(std::abs((d_pixel_d_ray * tangent).determinant()));
  if (!(fisheye_px_per_rad > 0)) return std::nullopt;
  const double f = options.view_scale * fisheye_px_per_rad;
  const int size = static_cast<int>(
      std::ceil(2.0 * (options.search_radius_px + options.margin_px) * options.view_scale)) | 1;
  const double c = (size - 1) / 2.0;

  Eigen::Matrix3Xd rays(3, static_cast<Eigen::Index>(size) * size);
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u)
      rays.col(static_cast<Eigen::Index>(v) * size + u) =
          cam_from_view * Eigen::Vector3d((u - c) / f, (v - c) / f, 1.0);
  Eigen::Matrix2Xd pixels;
  std::vector<unsigned char> ok;
  model.projectMany(rays, &pixels, &ok);
  cv::Mat map_x(size, size, CV_32FC1), map_y(size, size, CV_32FC1);
  for (int v = 0; v < size; ++v) {
    for (int u = 0; u < size; ++u) {
      const Eigen::Index i = static_cast<Eigen::Index>(v) * size + u;
      map_x.at<float>(v, u) = ok[i] ? static_cast<float>(pixels(0, i)) : -1e4f;
      map_y.at<float>(v, u) = ok[i] ? static_cast<float>(pixels(1, i)) : -1e4f;
    }
  }
  cv::Mat view;
  cv::remap(gray, view, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128));

  std::optional<Eigen::Vector2d> best;
  double best_distance = options.search_radius_px;
  for (const Found& found : detect(view, dictionary_id, options.subpixel_corners)) {
    if (found.id != marker.id) continue;
    const Eigen::Vector3d ray =
        cam_from_view * Eigen::Vector3d((found.centre.x() - c) / f, (found.centre.y() - c) / f, 1.0);
    Eigen::Vector2d pixel;
    if (!model.project(ray, &pixel)) continue;
    const double distance = (pixel - predicted).norm();
    if (distance <= best_distance) {
      best_distance = distance;
      best = pixel;
    }
  }
  return best;
}

std::map<int, Eigen::Vector2d> detectMarkersInImage(const cv::Mat& gray,
                                                    const std::string& dictionary) {
  std::map<int, Eigen::Vector2d> out;
  std::map<int, int> count;
  for (const Found& found : detect(gray, arucoDictionaryId(dictionary), true)) {
    out[found.id] = found.centre;
    ++count[found.id];
  }
  // An id seen twice is ambiguous: drop it.
  for (const auto& [id, n] : count)
    if (n > 1) out.erase(id);
  return out;
}

}  // namespace fslab
