#include "core/objects/objects_pipeline.h"

#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/objects/clustering.h"
#include "core/io/mixed_frame.h"
#include "core/objects/row_matcher.h"
#include "core/util/error.h"
#include "core/util/parallel.h"
#include "core/util/timing.h"

namespace fslab {
namespace {

using Clock = std::chrono::steady_clock;
std::string sizeText(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

const RigCamera& checked(const RigCamera& camera) {
  if (!camera.pose) throw InputError("rig: camera '" + camera.name + "' has no pose (needed to measure)");
  return camera;
}

}  // namespace

ObjectsPipeline::ObjectsPipeline(const Rig& rig, const ObjectsParams& params, bool swap_fields)
    : left_(checked(rig.left())),
      right_(checked(rig.right())),
      params_(params),
      swap_fields_(swap_fields),
      rect_((params.check(), left_), right_, params.rect_scale, params.rect_fov_deg) {
  const Eigen::Vector3d mid = 0.5 * (rect_.leftCenter() + rect_.rightCenter());
  center_xz_ = Eigen::Vector2d(mid.x(), mid.z());
}

const ObjectsPipeline::Maps& ObjectsPipeline::maps(bool mixed) {
  std::unique_ptr<Maps>& slot = mixed ? mixed_maps_ : stereo_maps_;
  last_maps_ms_ = 0;
  if (!slot) {
    const auto t0 = Clock::now();
    const Eigen::Matrix3Xd rays = rect_.raysInWorld();
    const cv::Size size(rect_.width(), rect_.height());
    auto m = std::make_unique<Maps>();
    m->left = correctionMaps(left_, rays, size, mixed ? fieldLayout(true, swap_fields_) : FieldLayout{});
    m->right = correctionMaps(right_, rays, size, mixed ? fieldLayout(false, swap_fields_) : FieldLayout{});
    slot = std::move(m);
    last_maps_ms_ = msSince(t0);
  }
  return *slot;
}

cv::Mat ObjectsPipeline::toGrey(const cv::Mat& image, const std::string& what) const {
  if (image.empty()) throw InputError(what + ": empty image");
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else if (image.channels() != 1) throw InputError(what + ": unsupported channel count " + std::to_string(image.channels()));
  if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 257.0);
  else if (grey.depth() != CV_8U) throw InputError(what + ": 8- or 16-bit image needed");
  return grey;
}

StereoMeasurement ObjectsPipeline::measure(const FrameImages& frame) {
  const auto t0 = Clock::now();
  const bool mixed = !frame.mixed.empty() || frame.fields;
  cv::Mat left, right;
  if (!frame.mixed.empty()) {
    const cv::Mat grey = toGrey(frame.mixed, frame.name + " (mixed)");
    checkMixedFrame(grey, frame.name);
    if (grey.cols != left_.width || grey.rows != left_.height || left_.width != right_.width ||
        left_.height != right_.height) {
      throw InputError(frame.name + ": mixed frame is " + sizeText(grey) + ", the rig's cameras are " +
                       std::to_string(left_.width) + "x" + std::to_string(left_.height) + " and " +
                       std::to_string(right_.width) + "x" + std::to_string(right_.height));
    }
    Fields f = splitMixedFrame(grey, swap_fields_);
    left = f.left;
    right = f.right;
  } else {
    const std::string kind = frame.fields ? "field" : "image";
    left = toGrey(frame.left, frame.name + " left " + kind);
    right = toGrey(frame.right, frame.name + " right " + kind);
    if (left.size() != right.size()) {
      throw InputError(frame.name + ": left " + kind + " is " + sizeText(left) + " but right " + kind + " is " +
                       sizeText(right));
    }
    const RigCamera l = frame.fields ? fieldCamera(left_, fieldLayout(true, swap_fields_)) : left_;
    const RigCamera r = frame.fields ? fieldCamera(right_, fieldLayout(false, swap_fields_)) : right_;
    if (left.cols != l.width || left.rows != l.height || right.cols != r.width || right.rows != r.height) {
      throw InputError(frame.name + ": " + kind + "s are " + sizeText(left) + ", the rig's cameras' " + kind +
                       "s are " + std::to_string(l.width) + "x" + std::to_string(l.height) + " and " +
                       std::to_string(r.width) + "x" + std::to_string(r.height));
    }
  }
  const Maps& m = maps(mixed);
  StereoMeasurement out;
  out.mixed = mixed;
  out.timings.maps_ms = last_maps_ms_;
  auto t = Clock::now();
  out.rect_left = applyCorrection(left, m.left);
  out.rect_right = applyCorrection(right, m.right);
  out.timings.rectify_ms = msSince(t);

  t = Clock::now();
  RowMatchOptions o;
  o.patch_size = params_.patch_size;
  o.max_disparity = params_.max_disparity;
  o.cost = params_.cost;
  o.corr_thresh = params_.corr_thresh;
  o.subpixel = params_.subpixel;
  o.lr_tolerance = params_.lr_tolerance;
  out.disparity = matchRows(out.rect_left, out.rect_right, m.left.valid, m.right.valid, o);
  const int seen = cv::countNonZero(m.left.valid);
  // NaN != NaN: the matched pixels are those equal to themselves.
  const int matched = cv::countNonZero((out.disparity == out.disparity) & m.left.valid);
  out.matched_fraction = seen > 0 ? double(matched) / seen : 0.0;
  out.timings.match_ms = msSince(t);

  t = Clock::now();
  out.cloud = triangulate(rect_, m.left, out.disparity, params_.sample, params_.min_range);
  out.timings.triangulate_ms = msSince(t);
  out.timings.total_ms = msSince(t0);
  return out;
}

void ObjectsPipeline::setBackground(const std::vector<FrameImages>& frames) {
  if (frames.empty()) throw InputError("no background frames: give at least one pair of the empty scene");
  std::vector<StereoMeasurement> measured;
  for (const FrameImages& f : frames) measured.push_back(measure(f));
  std::vector<const PointCloud*> clouds;
  for (const StereoMeasurement& m : measured) clouds.push_back(&m.cloud);
  setBackground(clouds);
}

void ObjectsPipeline::setBackground(const std::vector<const PointCloud*>& clouds) {
  if (clouds.empty()) throw InputError("no background frames: give at least one pair of the empty scene");
  background_ = BackgroundSurface(clouds, center_xz_, params_.max_range, params_.background_cell);
}

ObjectsResult ObjectsPipeline::process(const FrameImages& frame) {
  if (background_.empty()) throw InputError("no background: measure the empty scene first");
  return extract(measure(frame));
}

ObjectsResult ObjectsPipeline::extract(StereoMeasurement measurement) const {
  if (background_.empty()) throw InputError("no background: measure the empty scene first");
  const auto t0 = Clock::now();
  ObjectsResult r;
  r.measurement = std::move(measurement);
  PointCloud& cloud = r.measurement.cloud;
  // Object regions are triangulated at every matched pixel (the rest of the cloud stays on
  // the sample grid): small, far objects keep enough points for their footprints.
  const std::unique_ptr<Maps>& maps = r.measurement.mixed ? mixed_maps_ : stereo_maps_;
  const double range2 = params_.max_range * params_.max_range;
  auto isCandidate = [&](const Eigen::Vector3d& p, double h) {
    const double dx = p.x() - center_xz_.x(), dz = p.z() - center_xz_.y();
    return h > params_.min_height && h <= params_.max_height && dx * dx + dz * dz <= range2;
  };
  // Heights above the background of cloud points [from, size), in parallel.
  auto heightsFrom = [&](std::size_t from) {
    r.height.resize(cloud.size());
    parallelFor(cv::Range(static_cast<int>(from), static_cast<int>(cloud.size())), [&](const cv::Range& range) {
      for (int i = range.start; i < range.end; ++i) {
        const Eigen::Vector3d& p = cloud.points[i];
        r.height[i] = p.y() - background_.heightAt(p.x(), p.z());
      }
    }, 8);
  };
  heightsFrom(0);
  if (params_.sample > 1 && maps && !r.measurement.disparity.empty()) {
    cv::Mat mask = cv::Mat::zeros(r.measurement.disparity.size(), CV_8UC1);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (isCandidate(cloud.points[i], r.height[i])) {
        mask.at<unsigned char>(static_cast<int>(cloud.rect_uv[i].y()), static_cast<int>(cloud.rect_uv[i].x())) = 255;
      }
    }
    const int k = 2 * params_.sample - 1;
    cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
    const std::size_t sampled = cloud.size();
    triangulateMasked(rect_, maps->left, r.measurement.disparity, mask, params_.sample, params_.min_range, &cloud);
    heightsFrom(sampled);
  }
  r.labels.assign(cloud.size(), 0);
  // Object points: above the background by more than min_height, inside the measured area.
  std::vector<int> index;
  std::vector<Eigen::Vector3d> candidates;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (isCandidate(cloud.points[i], r.height[i])) {
      index.push_back(static_cast<int>(i));
      candidates.push_back(cloud.points[i]);
    }
  }
  // Stray matches (unsupported by neighbours) are dropped, then the rest is clustered.
  const std::vector<bool> supported = supportedPoints(candidates, params_.support_radius, params_.min_support);
  std::vector<int> kept_index;
  std::vector<Eigen::Vector3d> kept;
  for (std::size_t k = 0; k < index.size(); ++k) {
    if (supported[k]) {
      kept_index.push_back(index[k]);
      kept.push_back(candidates[k]);
    } else {
      r.labels[index[k]] = -1;
    }
  }
  index.swap(kept_index);
  candidates.swap(kept);
  r.candidate_points = index.size();
  const Clusters clusters = clusterPoints(candidates, params_.cluster_distance, params_.min_points);
  std::vector<std::vector<Eigen::Vector3d>> pts(clusters.count);
  std::vector<std::vector<double>> hs(clusters.count);
  for (std::size_t k = 0; k < index.size(); ++k) {
    const int label = clusters.labels[k];
    r.labels[index[k]] = label < 0 ? -1 : label + 1;
    if (label < 0) continue;
    pts[label].push_back(candidates[k]);
    hs[label].push_back(r.height[index[k]]);
  }
  ModelOptions mo;
  mo.footprint_cell = params_.footprint_cell;
  mo.footprint_min_points = params_.footprint_min_points;
  mo.footprint_close = params_.footprint_close;
  mo.height_percentile = params_.height_percentile;
  mo.top_band = params_.top_band;
  for (int c = 0; c < clusters.count; ++c) {
    ObjectModel m = fitObjectModel(pts[c], hs[c], mo);
    m.id = c + 1;
    r.objects.push_back(m);
  }
  r.timings = r.measurement.timings;
  r.timings.extract_ms = msSince(t0);
  r.timings.total_ms += r.timings.extract_ms;
  return r;
}

}  // namespace fslab
