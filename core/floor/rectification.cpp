#include "core/floor/rectification.h"

#include <cmath>
#include <limits>
#include <string>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace fslab {
namespace {

const Eigen::Vector3d kUp(0.0, 1.0, 0.0);

// Central projection of `point` from `center` onto Y = 0.
Eigen::Vector3d projectToFloor(const Eigen::Vector3d& center, const Eigen::Vector3d& point) {
  const double t = center.y() / (center.y() - point.y());
  return center + t * (point - center);
}

}  // namespace

FloorRectification::FloorRectification(const Eigen::Vector3d& left_center,
                                       const Eigen::Vector3d& right_center,
                                       const FloorParams& params)
    : params_(params), left_center_(left_center), right_center_(right_center) {
  params_.check();
  baseline_ = right_center_ - left_center_;
  origin_ = params_.target_area.center;
  origin_.y() = 0.0;
  if (!left_center_.allFinite() || !right_center_.allFinite())
    throw InputError("camera positions must be finite");
  if (left_center_.y() <= params_.max_height || right_center_.y() <= params_.max_height)
    throw InputError("both optical centres must be above the base plane by more than max_height (left Y = " +
                     std::to_string(left_center_.y()) + ", right Y = " +
                     std::to_string(right_center_.y()) + ")");
  const Eigen::Vector3d horizontal_baseline(baseline_.x(), 0.0, baseline_.z());
  if (horizontal_baseline.norm() < 1e-3)
    throw InputError("the stereo baseline is vertical: the floor rectification needs cameras side by side");

  // x axis: the plane through LCp, RCp, Op meets Y = 0 (section III.B).
  ex_ = rowDirection(0.0);
  ey_ = ex_.cross(kUp);

  // psize (Fig. 3): distance between the two central projections of Op + hr * Y.
  const Eigen::Vector3d raised = origin_ + params_.height_resolution * kUp;
  psize_m_ = (projectToFloor(left_center_, raised) - projectToFloor(right_center_, raised)).norm();
  if (!(psize_m_ > 1e-6))
    throw InputError("height_resolution gives a pixel size of zero for this rig");

  const double theta = params_.target_area.direction_deg * M_PI / 180.0;
  length_axis_ = Eigen::Vector3d(std::sin(theta), 0.0, std::cos(theta));
  width_axis_ = length_axis_.cross(kUp);

  // Bounding box of the four corners in (x', y'), widened by patch_size // 2 (spec).
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  double ymin = xmin, ymax = -xmin;
  x0_ = y0_ = 0.0;
  for (int a : {-1, 1}) {
    for (int b : {-1, 1}) {
      const Eigen::Vector3d corner = origin_ + a * 0.5 * params_.target_area.width * width_axis_ +
                                     b * 0.5 * params_.target_area.length * length_axis_;
      const Eigen::Vector2d xy = pixelOf(corner);
      xmin = std::min(xmin, xy.x());
      xmax = std::max(xmax, xy.x());
      ymin = std::min(ymin, xy.y());
      ymax = std::max(ymax, xy.y());
    }
  }
  const int half = params_.patch_size / 2;
  const double width_px = xmax - xmin + 2.0 * half;
  const double height_px = ymax - ymin + 2.0 * half;
  constexpr double kMaxSide = 20000.0;
  if (!(width_px < kMaxSide && height_px < kMaxSide))
    throw InputError("the rectified image would be " + std::to_string(width_px) + " x " +
                     std::to_string(height_px) +
                     " px: height_resolution is too small for this target area");
  x0_ = xmin - half;
  y0_ = ymin - half;
  width_ = static_cast<int>(std::ceil(width_px - 1e-9));
  height_ = static_cast<int>(std::ceil(height_px - 1e-9));
}

Eigen::Vector3d FloorRectification::rowDirection(double y_prime) const {
  // Y' on the y axis (for y' = 0, Op itself; ey_ is unused then, which lets the
  // constructor derive ex from this very function).
  const Eigen::Vector3d y_point = y_prime == 0.0 ? origin_ : origin_ + y_prime * psize_m_ * ey_;
  const Eigen::Vector3d normal = baseline_.cross(y_point - left_center_);
  Eigen::Vector3d dir = normal.cross(kUp);
  dir.y() = 0.0;
  dir.normalize();
  // Oriented from the right optical centre's side toward the left one's.
  if (dir.dot(left_center_ - right_center_) < 0.0) dir = -dir;
  return dir;
}

void FloorRectification::rowLine(double v, Eigen::Vector3d* start, Eigen::Vector3d* step) const {
  const double y_prime = y0_ + v;
  const Eigen::Vector3d y_point = origin_ + y_prime * psize_m_ * ey_;
  const Eigen::Vector3d dir = rowDirection(y_prime);
  // Where row y' meets the column line parallel to ey through Op + x' psize ex: moving
  // one column moves psize along ex, i.e. psize / (dir . ex) along the row.
  *step = (psize_m_ / dir.dot(ex_)) * dir;
  *start = y_point + x0_ * *step;
}

Eigen::Vector3d FloorRectification::floorPoint(double u, double v) const {
  Eigen::Vector3d start, step;
  rowLine(v, &start, &step);
  return start + u * step;
}

Eigen::Vector2d FloorRectification::pixelOf(const Eigen::Vector3d& floor_point) const {
  Eigen::Vector3d q = floor_point;
  q.y() = 0.0;
  const double x_prime = (q - origin_).dot(ex_) / psize_m_;
  // The row whose plane (through LCp, RCp) contains q meets the y axis at Y'(y').
  const Eigen::Vector3d m = baseline_.cross(q - left_center_);
  const double y_prime = m.dot(left_center_ - origin_) / (psize_m_ * m.dot(ey_));
  return {x_prime - x0_, y_prime - y0_};
}

bool FloorRectification::inTargetArea(const Eigen::Vector3d& floor_point) const {
  const Eigen::Vector3d d = floor_point - origin_;
  return std::abs(d.dot(length_axis_)) <= 0.5 * params_.target_area.length + 1e-12 &&
         std::abs(d.dot(width_axis_)) <= 0.5 * params_.target_area.width + 1e-12;
}

namespace {

// Fills one camera's map and validity for rows [row_begin, row_end).
void fillCameraRows(const FloorRectification& rect, const RigCamera& cam, int row_begin,
                    int row_end, cv::Mat* map, cv::Mat* valid) {
  const int w = rect.width();
  const Pose& pose = *cam.pose;
  const Eigen::Matrix3d cam_from_world = pose.orientation.conjugate().toRotationMatrix();
  Eigen::Matrix3Xd points(3, w);
  Eigen::Matrix2Xd pixels;
  std::vector<unsigned char> ok;
  const bool has_mask = !cam.mask.empty();
  for (int v = row_begin; v < row_end; ++v) {
    Eigen::Vector3d start, step;
    rect.rowLine(v, &start, &step);
    const Eigen::Vector3d start_in_cam = cam_from_world * (start - pose.position);
    const Eigen::Vector3d step_in_cam = cam_from_world * step;
    for (int u = 0; u < w; ++u) points.col(u) = start_in_cam + u * step_in_cam;
    cam.model.projectMany(points, &pixels, &ok);
    auto* m = map->ptr<cv::Vec2f>(v);
    auto* val = valid->ptr<unsigned char>(v);
    for (int u = 0; u < w; ++u) {
      const double px = pixels(0, u), py = pixels(1, u);
      bool good = ok[u] && px >= 0.0 && py >= 0.0 && px <= cam.width - 1 && py <= cam.height - 1;
      if (good && has_mask) {
        // Every pixel that bilinear sampling touches must be unmasked.
        const int x0 = static_cast<int>(px), y0 = static_cast<int>(py);
        const int x1 = std::min(x0 + 1, cam.width - 1), y1 = std::min(y0 + 1, cam.height - 1);
        good = cam.mask.at<unsigned char>(y0, x0) > 127 && cam.mask.at<unsigned char>(y0, x1) > 127 &&
               cam.mask.at<unsigned char>(y1, x0) > 127 && cam.mask.at<unsigned char>(y1, x1) > 127;
      }
      m[u] = good ? cv::Vec2f(static_cast<float>(px), static_cast<float>(py)) : cv::Vec2f(-1.f, -1.f);
      val[u] = good ? 255 : 0;
    }
  }
}

}  // namespace

RectificationMaps buildRectificationMaps(const FloorRectification& rect, const RigCamera& left,
                                         const RigCamera& right) {
  for (const RigCamera* cam : {&left, &right}) {
    if (!cam->pose) throw InputError("camera '" + cam->name + "' has no pose");
  }
  const int w = rect.width(), h = rect.height();
  RectificationMaps maps;
  maps.left_map.create(h, w, CV_32FC2);
  maps.right_map.create(h, w, CV_32FC2);
  maps.left_valid.create(h, w, CV_8UC1);
  maps.right_valid.create(h, w, CV_8UC1);
  maps.in_target.create(h, w, CV_8UC1);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    fillCameraRows(rect, left, rows.start, rows.end, &maps.left_map, &maps.left_valid);
    fillCameraRows(rect, right, rows.start, rows.end, &maps.right_map, &maps.right_valid);
    for (int v = rows.start; v < rows.end; ++v) {
      auto* t = maps.in_target.ptr<unsigned char>(v);
      Eigen::Vector3d start, step;
      rect.rowLine(v, &start, &step);
      for (int u = 0; u < w; ++u) t[u] = rect.inTargetArea(start + u * step) ? 255 : 0;
    }
  });
  cv::bitwise_and(maps.left_valid, maps.right_valid, maps.usable);
  cv::bitwise_and(maps.usable, maps.in_target, maps.usable);
  if (cv::countNonZero(maps.usable) == 0) {
    const bool left_sees = cv::countNonZero(maps.left_valid & maps.in_target) > 0;
    const bool right_sees = cv::countNonZero(maps.right_valid & maps.in_target) > 0;
    throw InputError(std::string("target_area: no part of it is seen by both cameras (") +
                     (left_sees ? "left sees part of it" : "left does not see it") + ", " +
                     (right_sees ? "right sees part of it" : "right does not see it") + ")");
  }
  return maps;
}

cv::Mat rectifyImage(const cv::Mat& fisheye, const cv::Mat& map, const cv::Mat& valid) {
  CV_Assert(fisheye.type() == CV_8UC1);
  cv::Mat out;
  cv::remap(fisheye, out, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  out.setTo(0, valid == 0);
  return out;
}

}  // namespace fslab
