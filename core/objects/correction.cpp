#include "core/objects/correction.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace fslab {
namespace {

constexpr double kPi = 3.14159265358979323846;

const Pose& requirePose(const RigCamera& camera) {
  if (!camera.pose) throw InputError("camera '" + camera.name + "': no pose in the rig (needed to measure)");
  return *camera.pose;
}

}  // namespace

CorrectionMaps correctionMaps(const RigCamera& camera, const Eigen::Matrix3Xd& rays_in_world,
                              cv::Size size, FieldLayout field) {
  const Pose& pose = requirePose(camera);
  if (rays_in_world.cols() != static_cast<Eigen::Index>(size.area())) {
    throw std::invalid_argument("correctionMaps: one ray per pixel needed");
  }
  const Eigen::Matrix3d cam_from_world = pose.orientation.conjugate().toRotationMatrix();
  const Eigen::Matrix3Xd rays_in_cam = cam_from_world * rays_in_world;
  Eigen::Matrix2Xd pixels;
  std::vector<unsigned char> ok;
  camera.model.projectMany(rays_in_cam, &pixels, &ok);

  CorrectionMaps m;
  m.full_x.create(size, CV_32FC1);
  m.full_y.create(size, CV_32FC1);
  m.valid = cv::Mat::zeros(size, CV_8UC1);
  cv::Mat fx(size, CV_32FC1), fy(size, CV_32FC1);
  const int field_rows = (camera.height - field.row_offset + field.row_step - 1) / field.row_step;
  const bool masked = !camera.mask.empty();
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const int i = v * size.width + u;
      const double pu = pixels(0, i), pv = pixels(1, i);
      const double field_v = (pv - field.row_offset) / field.row_step;
      bool seen = ok[i] && pu >= 0 && pu <= camera.width - 1 && field_v >= 0 && field_v <= field_rows - 1;
      if (seen && masked) {
        const int mu = static_cast<int>(std::lround(pu)), mv = static_cast<int>(std::lround(pv));
        seen = camera.mask.at<unsigned char>(std::clamp(mv, 0, camera.height - 1),
                                             std::clamp(mu, 0, camera.width - 1)) != 0;
      }
      m.full_x.at<float>(v, u) = seen ? static_cast<float>(pu) : -1.f;
      m.full_y.at<float>(v, u) = seen ? static_cast<float>(pv) : -1.f;
      fx.at<float>(v, u) = seen ? static_cast<float>(pu) : -10.f;
      fy.at<float>(v, u) = seen ? static_cast<float>(field_v) : -10.f;
      if (seen) m.valid.at<unsigned char>(v, u) = 255;
    }
  }
  cv::convertMaps(fx, fy, m.map1, m.map2, CV_16SC2);
  return m;
}

cv::Mat applyCorrection(const cv::Mat& image, const CorrectionMaps& maps) {
  cv::Mat out;
  cv::remap(image, out, maps.map1, maps.map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

Eigen::Matrix3Xd PerspectiveView::raysInWorld() const {
  Eigen::Matrix3Xd rays(3, size.area());
  const double cu = (size.width - 1) / 2.0, cv = (size.height - 1) / 2.0;
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      rays.col(v * size.width + u) =
          world_from_view * Eigen::Vector3d((u - cu) / focal_px, (v - cv) / focal_px, 1.0).normalized();
    }
  }
  return rays;
}

LonglatRectification::LonglatRectification(const RigCamera& left, const RigCamera& right,
                                           double scale, double fov_deg) {
  const Pose& pl = requirePose(left);
  const Pose& pr = requirePose(right);
  left_center_ = pl.position;
  right_center_ = pr.position;
  const Eigen::Vector3d baseline = right_center_ - left_center_;
  if (baseline.norm() < 1e-9) throw InputError("rig: the left and right optical centres coincide");
  const Eigen::Vector3d x = baseline.normalized();
  Eigen::Vector3d z = pl.rayToWorld(Eigen::Vector3d::UnitZ()) + pr.rayToWorld(Eigen::Vector3d::UnitZ());
  z -= z.dot(x) * x;
  if (z.norm() < 1e-9) throw InputError("rig: the optical axes run along the baseline; cannot rectify");
  z.normalize();
  world_from_rect_.col(0) = x;
  world_from_rect_.col(1) = z.cross(x);
  world_from_rect_.col(2) = z;

  // Square pixels of the left lens's central angular resolution, scaled.
  step_ = 1.0 / (left.model.fx * scale);
  const double fov = fov_deg > 0 ? fov_deg : std::min(left.model.max_fov_deg, right.model.max_fov_deg);
  const double half_beta = std::min(fov / 2, 180.0) * kPi / 180.0;
  const double half_phi = std::min(fov / 2, 89.0) * kPi / 180.0;
  const int half_w = static_cast<int>(std::ceil(half_phi / step_ - 1e-9));
  const int half_h = static_cast<int>(std::ceil(half_beta / step_ - 1e-9));
  width_ = 2 * half_w + 1;
  height_ = 2 * half_h + 1;
  cu_ = half_w;
  cv_ = half_h;
}

Eigen::Vector3d LonglatRectification::rayInRect(double u, double v) const {
  const double phi = longitude(u), beta = latitude(v);
  return {std::sin(phi), std::cos(phi) * std::sin(beta), std::cos(phi) * std::cos(beta)};
}

Eigen::Vector2d LonglatRectification::pixelOfWorldRay(const Eigen::Vector3d& ray_in_world) const {
  const Eigen::Vector3d r = (world_from_rect_.transpose() * ray_in_world).normalized();
  const double phi = std::asin(std::clamp(r.x(), -1.0, 1.0));
  const double beta = std::atan2(r.y(), r.z());
  return {cu_ + phi / step_, cv_ + beta / step_};
}

Eigen::Matrix3Xd LonglatRectification::raysInWorld() const {
  Eigen::Matrix3Xd rays(3, static_cast<Eigen::Index>(width_) * height_);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) rays.col(v * width_ + u) = rayInWorld(u, v);
  }
  return rays;
}

}  // namespace fslab
