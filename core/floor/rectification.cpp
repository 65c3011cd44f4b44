#include "core/floor/rectification.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "core/util/limits.h"
#include "core/util/parallel.h"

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
  // patch_size is held below the limit by FloorParams::check; the target area and the
  // pixel size (fixed by height_resolution) decide the rest.
  constexpr double kMaxSide = limits::kMaxRectifiedSide;
  if (!(width_px < kMaxSide && height_px < kMaxSide)) {
    const auto num = [](double v) {
      std::ostringstream s;
      s << v;
      return s.str();
    };
    throw InputError("target_area: its rectified image would be " + num(std::ceil(width_px)) + " x " +
                     num(std::ceil(height_px)) + " px, more than the limit of " + num(kMaxSide) +
                     " px a side: target_area.width " + num(params_.target_area.width) + " m and length " +
                     num(params_.target_area.length) + " m at a pixel size of " + num(psize_m_) +
                     " m (from height_resolution " + num(params_.height_resolution) +
                     " m); make the target area smaller or height_resolution larger");
  }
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

// Sends floor points of rectified pixels through one camera's model.
class FloorProjector {
 public:
  FloorProjector(const FloorRectification& rect, const RigCamera& cam)
      : rect_(rect), cam_(cam), cam_from_world_(cam.pose->orientation.conjugate().toRotationMatrix()) {}

  // Fisheye pixels of rectified pixels (u[i], v) — one row line, one multiply-add a
  // pixel; ok[i] = 0 where the model has none.
  template <typename T>
  void projectRow(double v, const std::vector<T>& u, Eigen::Matrix2Xd* pixels, std::vector<unsigned char>* ok) {
    Eigen::Vector3d start, step;
    rect_.rowLine(v, &start, &step);
    const Eigen::Vector3d start_in_cam = cam_from_world_ * (start - cam_.pose->position);
    const Eigen::Vector3d step_in_cam = cam_from_world_ * step;
    points_.resize(3, static_cast<Eigen::Index>(u.size()));
    for (size_t i = 0; i < u.size(); ++i) points_.col(static_cast<Eigen::Index>(i)) = start_in_cam + u[i] * step_in_cam;
    cam_.model.projectMany(points_, pixels, ok);
  }

 private:
  const FloorRectification& rect_;
  const RigCamera& cam_;
  const Eigen::Matrix3d cam_from_world_;
  Eigen::Matrix3Xd points_;
};

// Writes one map entry and its validity: valid where the model projects the point into
// the image and every pixel that bilinear sampling touches is unmasked.
void writeEntry(const RigCamera& cam, bool projected, double px, double py, cv::Vec2f* entry, unsigned char* valid) {
  bool good = projected && px >= 0.0 && py >= 0.0 && px <= cam.width - 1 && py <= cam.height - 1;
  if (good && !cam.mask.empty()) {
    const int x0 = static_cast<int>(px), y0 = static_cast<int>(py);
    const int x1 = std::min(x0 + 1, cam.width - 1), y1 = std::min(y0 + 1, cam.height - 1);
    good = cam.mask.at<unsigned char>(y0, x0) > 127 && cam.mask.at<unsigned char>(y0, x1) > 127 &&
           cam.mask.at<unsigned char>(y1, x0) > 127 && cam.mask.at<unsigned char>(y1, x1) > 127;
  }
  *entry = good ? cv::Vec2f(static_cast<float>(px), static_cast<float>(py)) : cv::Vec2f(-1.f, -1.f);
  *valid = good ? 255 : 0;
}

// Fills one camera's map and validity for the grid band `band` (rows band * step up to
// the next node row; the last band includes the last row). Nodes every `step` pixels
// are projected exactly, and so are each cell's centre and edge midpoints; a cell whose
// nine points all project and whose five midpoints lie within max_error of the bilinear
// interpolation of its corners is interpolated, any other cell is projected pixel by pixel.
void fillCameraBand(const FloorRectification& rect, const RigCamera& cam, const MapGrid& grid, int band,
                    cv::Mat* map, cv::Mat* valid) {
  const int w = rect.width(), h = rect.height(), step = grid.step;
  const int v0 = band * step, v1 = std::min(v0 + step, h - 1);
  const int row_end = v1 == h - 1 ? h : v1;
  const int ncells = std::max(1, (w - 1 + step - 1) / step);
  FloorProjector projector(rect, cam);
  std::vector<int> node_u(ncells + 1);
  for (int k = 0; k <= ncells; ++k) node_u[k] = std::min(k * step, w - 1);

  // Grid points: per cell corners (4 shared), centre and edge midpoints.
  std::vector<unsigned char> interpolate(ncells, 0);
  Eigen::Matrix2Xd node_px;
  std::vector<unsigned char> node_ok;
  if (v1 > v0 && w > 1 && step > 1) {
    // Per row v0, v1 and their middle: the node columns, then the cells' middles.
    std::vector<double> us(node_u.begin(), node_u.end());
    for (int k = 0; k < ncells; ++k) us.push_back(0.5 * (node_u[k] + node_u[k + 1]));
    const Eigen::Index n = static_cast<Eigen::Index>(us.size());
    node_px.resize(2, 3 * n);
    node_ok.resize(static_cast<size_t>(3 * n));
    Eigen::Matrix2Xd row_px;
    std::vector<unsigned char> row_ok;
    const double rows[3] = {double(v0), double(v1), 0.5 * (v0 + v1)};
    for (int i = 0; i < 3; ++i) {
      projector.projectRow(rows[i], us, &row_px, &row_ok);
      node_px.middleCols(i * n, n) = row_px;
      std::copy(row_ok.begin(), row_ok.end(), node_ok.begin() + i * n);
    }
    // Top nodes, bottom nodes, vertical edge midpoints; top edge midpoints, bottom edge
    // midpoints, centres.
    const int n1 = ncells + 1, nn = static_cast<int>(n), top = 0, bottom = nn, mid = 2 * nn, tmid = n1,
              bmid = nn + n1, centre = 2 * nn + n1;
    const double max_sq = grid.max_error * grid.max_error;
    for (int k = 0; k < ncells; ++k) {
      const int ids[9] = {top + k, top + k + 1, bottom + k, bottom + k + 1, mid + k, mid + k + 1,
                          tmid + k, bmid + k, centre + k};
      bool good = true;
      for (int id : ids) good = good && node_ok[id];
      if (!good) continue;
      const Eigen::Vector2d p00 = node_px.col(top + k), p10 = node_px.col(top + k + 1);
      const Eigen::Vector2d p01 = node_px.col(bottom + k), p11 = node_px.col(bottom + k + 1);
      const auto off = [&](int id, const Eigen::Vector2d& interp) { return (node_px.col(id) - interp).squaredNorm(); };
      good = off(mid + k, 0.5 * (p00 + p01)) <= max_sq && off(mid + k + 1, 0.5 * (p10 + p11)) <= max_sq &&
             off(tmid + k, 0.5 * (p00 + p10)) <= max_sq && off(bmid + k, 0.5 * (p01 + p11)) <= max_sq &&
             off(centre + k, 0.25 * (p00 + p10 + p01 + p11)) <= max_sq;
      interpolate[k] = good;
    }
  }

  std::vector<int> exact_u;
  std::vector<double> px(w), py(w);
  std::vector<unsigned char> ok(w);
  Eigen::Matrix2Xd exact_px;
  std::vector<unsigned char> exact_ok;
  const int nn = 2 * ncells + 1;  // points per grid row in node_px
  for (int v = v0; v < row_end; ++v) {
    exact_u.clear();
    const double t = v1 > v0 ? double(v - v0) / (v1 - v0) : 0.0;
    for (int k = 0; k < ncells; ++k) {
      const int u_begin = node_u[k], u_end = k + 1 == ncells ? w : node_u[k + 1];
      if (!interpolate[k]) {
        for (int u = u_begin; u < u_end; ++u) exact_u.push_back(u);
        continue;
      }
      const Eigen::Vector2d a = (1.0 - t) * node_px.col(k) + t * node_px.col(nn + k);
      const Eigen::Vector2d b = (1.0 - t) * node_px.col(k + 1) + t * node_px.col(nn + k + 1);
      const double inv = 1.0 / (node_u[k + 1] - node_u[k]);
      for (int u = u_begin; u < u_end; ++u) {
        const double s = (u - u_begin) * inv;
        px[u] = a.x() + s * (b.x() - a.x());
        py[u] = a.y() + s * (b.y() - a.y());
        ok[u] = 1;
      }
    }
    if (!exact_u.empty()) {
      projector.projectRow(v, exact_u, &exact_px, &exact_ok);
      for (size_t i = 0; i < exact_u.size(); ++i) {
        const int u = exact_u[i];
        px[u] = exact_px(0, static_cast<Eigen::Index>(i));
        py[u] = exact_px(1, static_cast<Eigen::Index>(i));
        ok[u] = exact_ok[i];
      }
    }
    auto* m = map->ptr<cv::Vec2f>(v);
    auto* val = valid->ptr<unsigned char>(v);
    for (int u = 0; u < w; ++u) writeEntry(cam, ok[u], px[u], py[u], &m[u], &val[u]);
  }
}

}  // namespace

RectificationMaps buildRectificationMaps(const FloorRectification& rect, const RigCamera& left,
                                         const RigCamera& right, const MapGrid& grid) {
  RectificationMaps maps;
  buildRectificationMaps(rect, left, right, &maps, grid);
  return maps;
}

void buildRectificationMaps(const FloorRectification& rect, const RigCamera& left, const RigCamera& right,
                            RectificationMaps* out, const MapGrid& grid) {
  for (const RigCamera* cam : {&left, &right}) {
    if (!cam->pose) throw InputError("camera '" + cam->name + "' has no pose");
  }
  if (grid.step < 1 || !(grid.max_error >= 0.0)) throw InputError("map grid: step must be >= 1 and max_error >= 0");
  const int w = rect.width(), h = rect.height();
  RectificationMaps& maps = *out;
  maps.left_map.create(h, w, CV_32FC2);
  maps.right_map.create(h, w, CV_32FC2);
  maps.left_valid.create(h, w, CV_8UC1);
  maps.right_valid.create(h, w, CV_8UC1);
  maps.in_target.create(h, w, CV_8UC1);
  const int nbands = std::max(1, (h - 1 + grid.step - 1) / grid.step);
  parallelFor(cv::Range(0, nbands), [&](const cv::Range& bands) {
    for (int band = bands.start; band < bands.end; ++band) {
      fillCameraBand(rect, left, grid, band, &maps.left_map, &maps.left_valid);
      fillCameraBand(rect, right, grid, band, &maps.right_map, &maps.right_valid);
      const int v0 = band * grid.step, v1 = std::min(v0 + grid.step, h - 1);
      for (int v = v0; v < (v1 == h - 1 ? h : v1); ++v) {
        auto* t = maps.in_target.ptr<unsigned char>(v);
        Eigen::Vector3d start, step;
        rect.rowLine(v, &start, &step);
        for (int u = 0; u < w; ++u) t[u] = rect.inTargetArea(start + u * step) ? 255 : 0;
      }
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
}

cv::Mat rectifyImage(const cv::Mat& fisheye, const cv::Mat& map, const cv::Mat& valid) {
  CV_Assert(fisheye.type() == CV_8UC1);
  cv::Mat out;
  cv::remap(fisheye, out, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  out.setTo(0, valid == 0);
  return out;
}

}  // namespace fslab
