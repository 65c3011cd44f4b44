// Correction images (Yamaguchi's chapter, section 3.1): images resampled through the inverse model
// of each fisheye lens so that template matching can run along straight rows.
//
// (a) A perspective view: a virtual pinhole camera (focal f px, principal point at the
//     image centre) with any orientation, for narrow use (a look at one region).
// (b) The stereo rectification that keeps the whole field of view: latitude-longitude
//     about the baseline. Rectified frame: x = the baseline direction (left optical
//     centre toward the right one), z = the two optical axes' mean made orthogonal to x,
//     y = z × x (image down). The planes containing the baseline are the epipolar
//     planes; a rectified row is one of them, at the angle beta = atan2(y, z) about x,
//     and a column is the angle phi = asin(x) of a ray within its plane:
//         ray(u, v) = (sin phi, cos phi sin beta, cos phi cos beta),
//         phi = (u - cu) * step, beta = (v - cv) * step.
//     A scene point seen from both centres keeps its beta (same row) and has a smaller
//     phi from the right centre, so the right pixel of left pixel (u, v) is (u - d, v)
//     with disparity d >= 0 (0 at infinity). Both cameras share the rectified rotation;
//     each camera's own pose maps a rectified ray into it, so cameras that are not quite
//     parallel are rectified exactly. Rows reach beta = +-(half the field of view), past
//     90 degrees for lenses over 180 degrees, so the edge of the image is still measured.
//
// Fields of a mixed frame (section 2.2, Fig. 3): the rig describes a camera at the full
// frame's size; its field holds full-frame rows row_step * r + row_offset. Maps are built
// by projecting into full-frame pixels and converting v_field = (v_full - offset) / step,
// which accounts for the half-row offset of the odd field exactly.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/io/mixed_frame.h"
#include "core/io/rig.h"

namespace fslab {

// Sampling maps from a correction image into one camera's image (or field).
struct CorrectionMaps {
  cv::Mat full_x, full_y;  // CV_32FC1: the camera's full-frame pixel; -1 where not seen
  cv::Mat map1, map2;      // fixed-point maps for cv::remap, in the image's (field's) pixels
  cv::Mat valid;           // CV_8UC1, 255 where the ray is seen (in view, inside, unmasked)
};

// Maps for `rays_in_world` (one column per correction pixel, row-major over `size`).
// Throws InputError if the camera has no pose.
CorrectionMaps correctionMaps(const RigCamera& camera, const Eigen::Matrix3Xd& rays_in_world,
                              cv::Size size, FieldLayout field = {});

// Resamples (bilinear) an 8-bit image or field with the maps; 0 outside the view.
cv::Mat applyCorrection(const cv::Mat& image, const CorrectionMaps& maps);

// (a) Perspective view.
struct PerspectiveView {
  Eigen::Matrix3d world_from_view = Eigen::Matrix3d::Identity();  // columns: view x, y, z
  double focal_px = 300;
  cv::Size size{640, 480};
  Eigen::Matrix3Xd raysInWorld() const;
};

// (b) The latitude-longitude stereo rectification.
class LonglatRectification {
 public:
  // step_rad = 1 / (left fx * scale); extent from fov_deg (0 = the lenses' own field of
  // view). Throws InputError if a camera has no pose or the optical centres coincide.
  LonglatRectification(const RigCamera& left, const RigCamera& right, double scale,
                       double fov_deg);

  int width() const { return width_; }
  int height() const { return height_; }
  double stepRad() const { return step_; }
  const Eigen::Matrix3d& worldFromRect() const { return world_from_rect_; }
  const Eigen::Vector3d& leftCenter() const { return left_center_; }
  const Eigen::Vector3d& rightCenter() const { return right_center_; }
  double baseline() const { return (right_center_ - left_center_).norm(); }

  Eigen::Vector3d rayInRect(double u, double v) const;
  Eigen::Vector3d rayInWorld(double u, double v) const { return world_from_rect_ * rayInRect(u, v); }
  // Longitude of column u and latitude of row v (rad), and the same world ray from their
  // sines and cosines (for callers that tabulate them: identical values).
  double longitude(double u) const { return (u - cu_) * step_; }
  double latitude(double v) const { return (v - cv_) * step_; }
  Eigen::Vector3d rayInWorld(double sin_lon, double cos_lon, double sin_lat, double cos_lat) const {
    return world_from_rect_ * Eigen::Vector3d(sin_lon, cos_lon * sin_lat, cos_lon * cos_lat);
  }
  // The rectified pixel of a world direction (no range check).
  Eigen::Vector2d pixelOfWorldRay(const Eigen::Vector3d& ray_in_world) const;
  Eigen::Matrix3Xd raysInWorld() const;

 private:
  Eigen::Matrix3d world_from_rect_;
  Eigen::Vector3d left_center_, right_center_;
  double step_ = 0, cu_ = 0, cv_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace fslab
