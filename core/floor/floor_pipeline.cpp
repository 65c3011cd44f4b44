#include "core/floor/floor_pipeline.h"

#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "core/util/timing.h"

namespace fslab {
namespace {

bool samePose(const std::optional<Pose>& a, const std::optional<Pose>& b) {
  if (!a || !b) return false;
  return a->position == b->position && a->orientation.coeffs() == b->orientation.coeffs();
}

bool sameModel(const RigCamera& a, const RigCamera& b) {
  const CameraModel &m = a.model, &n = b.model;
  return a.width == b.width && a.height == b.height && m.type == n.type && m.fx == n.fx &&
         m.fy == n.fy && m.cx == n.cx && m.cy == n.cy && m.max_fov_deg == n.max_fov_deg &&
         m.coeffs == n.coeffs && m.xi == n.xi && m.alpha == n.alpha && m.beta == n.beta &&
         m.pol == n.pol && m.invpol == n.invpol && m.c == n.c && m.d == n.d && m.e == n.e &&
         a.mask.data == b.mask.data;
}

bool sameGeometry(const FloorParams& a, const FloorParams& b) {
  return a.target_area.center == b.target_area.center && a.target_area.width == b.target_area.width &&
         a.target_area.length == b.target_area.length &&
         a.target_area.direction_deg == b.target_area.direction_deg &&
         a.height_resolution == b.height_resolution && a.patch_size == b.patch_size &&
         a.max_height == b.max_height;
}

}  // namespace

cv::Mat toGrey8(const cv::Mat& image, const RigCamera& camera, const std::string& what) {
  if (image.empty()) throw InputError(what + ": empty image");
  if (image.cols != camera.width || image.rows != camera.height)
    throw InputError(what + ": image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                     " but camera '" + camera.name + "' is " + std::to_string(camera.width) + "x" +
                     std::to_string(camera.height) + " in the rig");
  cv::Mat grey = image;
  if (grey.channels() == 3) cv::cvtColor(grey, grey, cv::COLOR_BGR2GRAY);
  else if (grey.channels() == 4) cv::cvtColor(grey, grey, cv::COLOR_BGRA2GRAY);
  else if (grey.channels() != 1) throw InputError(what + ": unsupported channel count");
  if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 257.0);
  else if (grey.depth() != CV_8U) throw InputError(what + ": unsupported pixel depth");
  return grey;
}

void FloorPipeline::configure(const RigCamera& left, const RigCamera& right, const FloorParams& params) {
  params.check();
  if (!left.pose || !right.pose) throw InputError("the rig's cameras need poses for floor heights");
  const bool reuse = configured_ && rect_ && samePose(left.pose, left_.pose) &&
                     samePose(right.pose, right_.pose) && sameModel(left, left_) &&
                     sameModel(right, right_) && sameGeometry(params, params_);
  left_ = left;
  right_ = right;
  params_ = params;
  configured_ = true;
  if (reuse) {
    // Only matching parameters changed: the maps stand; the rectification keeps its
    // geometry but must report the new parameters.
    rect_ = std::make_shared<const FloorRectification>(left.pose->position, right.pose->position, params);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  // New maps into the old ones' buffers when no result holds them (no fresh memory to
  // fault in); a failed build leaves the pipeline unconfigured.
  std::shared_ptr<RectificationMaps> maps =
      maps_ && maps_.use_count() == 1 ? std::move(maps_) : std::make_shared<RectificationMaps>();
  rect_.reset();
  maps_.reset();
  field_maps_.reset();
  configured_ = false;
  auto rect = std::make_shared<const FloorRectification>(left.pose->position, right.pose->position, params);
  buildRectificationMaps(*rect, left, right, maps.get());
  rect_ = std::move(rect);
  maps_ = std::move(maps);
  configured_ = true;
  last_maps_ms_ = msSince(t0);
}

FloorResult FloorPipeline::process(const cv::Mat& left_image, const cv::Mat& right_image,
                                   const FloorRunOptions& options) {
  requireConfigured();
  const auto t0 = std::chrono::steady_clock::now();
  const cv::Mat left = toGrey8(left_image, left_, "left image");
  const cv::Mat right = toGrey8(right_image, right_, "right image");
  return run(left, right, maps_, options, t0);
}

FloorResult FloorPipeline::processMixed(const cv::Mat& mixed_frame, bool swap_fields,
                                        const FloorRunOptions& options) {
  requireConfigured();
  checkMixedRig();
  const cv::Mat grey = toGrey8(mixed_frame, left_, "mixed frame");
  checkMixedFrame(grey);
  const Fields fields = splitMixedFrame(grey, swap_fields);
  return processFields(fields.left, fields.right, swap_fields, options);
}

FloorResult FloorPipeline::processFields(const cv::Mat& left_field, const cv::Mat& right_field, bool swap_fields,
                                         const FloorRunOptions& options) {
  requireConfigured();
  const auto t0 = std::chrono::steady_clock::now();
  checkMixedRig();
  const cv::Mat left = toGrey8(left_field, fieldCamera(left_, fieldLayout(true, swap_fields)), "left field");
  const cv::Mat right = toGrey8(right_field, fieldCamera(right_, fieldLayout(false, swap_fields)), "right field");
  return run(left, right, fieldMaps(swap_fields), options, t0);
}

void FloorPipeline::requireConfigured() const {
  if (!configured_ || !rect_ || !maps_) throw InputError("floor pipeline: not configured");
}

void FloorPipeline::checkMixedRig() const {
  if (left_.width != right_.width || left_.height != right_.height) {
    throw InputError("mixed frame: the rig's cameras differ in size (" + std::to_string(left_.width) + "x" +
                     std::to_string(left_.height) + " and " + std::to_string(right_.width) + "x" +
                     std::to_string(right_.height) + "); one camera's mixed frame holds two views of one size");
  }
}

const std::shared_ptr<const RectificationMaps>& FloorPipeline::fieldMaps(bool swap_fields) {
  if (field_maps_ && field_maps_swap_ == swap_fields) return field_maps_;
  auto f = std::make_shared<RectificationMaps>();
  auto convert = [&](const cv::Mat& map, const cv::Mat& valid, FieldLayout layout, cv::Mat* out_map,
                     cv::Mat* out_valid) {
    map.copyTo(*out_map);
    valid.copyTo(*out_valid);
    const double last_row = layout.rows(left_.height) - 1;
    for (int r = 0; r < out_map->rows; ++r) {
      auto* m = out_map->ptr<cv::Vec2f>(r);
      auto* v = out_valid->ptr<uchar>(r);
      for (int c = 0; c < out_map->cols; ++c) {
        const double row = layout.imageRow(m[c][1]);
        m[c][1] = static_cast<float>(row);
        // Half a row beyond the field's first or last row: outside its image.
        if (row < 0 || row > last_row) v[c] = 0;
      }
    }
  };
  convert(maps_->left_map, maps_->left_valid, fieldLayout(true, swap_fields), &f->left_map, &f->left_valid);
  convert(maps_->right_map, maps_->right_valid, fieldLayout(false, swap_fields), &f->right_map, &f->right_valid);
  f->in_target = maps_->in_target;
  f->usable = f->left_valid & f->right_valid & f->in_target;
  field_maps_ = std::move(f);
  field_maps_swap_ = swap_fields;
  return field_maps_;
}

FloorResult FloorPipeline::run(const cv::Mat& left, const cv::Mat& right,
                               std::shared_ptr<const RectificationMaps> maps, const FloorRunOptions& options,
                               std::chrono::steady_clock::time_point t_start) {
  FloorResult result;
  result.rect = rect_;
  result.maps = maps;
  result.timings.maps_ms = last_maps_ms_;
  last_maps_ms_ = 0;

  // From t_start: the conversion to grey counts as rectifying.
  result.rect_left = rectifyImage(left, maps->left_map, maps->left_valid);
  result.rect_right = rectifyImage(right, maps->right_map, maps->right_valid);
  result.timings.rectify_ms = msSince(t_start);

  auto t0 = std::chrono::steady_clock::now();
  MatchOptions match = MatchOptions::fromFloorParams(params_);
  const bool dense = options.dense || options.grid;
  if (dense) match.sample = 1;
  // Sigma where it is used: the samples, or every pixel for the grid.
  match.sigma_step = options.grid ? 1 : params_.sample;
  cv::Mat sigma_d;
  result.disparity = matchBidirectional(result.rect_left, result.rect_right, maps->left_valid,
                                        maps->right_valid, maps->usable, match, &sigma_d);
  result.timings.match_ms = msSince(t0);

  t0 = std::chrono::steady_clock::now();
  result.samples = collectSamples(*rect_, *maps, result.disparity, sigma_d, params_.sample);
  size_t valid = 0;
  for (const FloorSample& s : result.samples) valid += s.valid;
  result.valid_fraction = result.samples.empty() ? 0.0 : double(valid) / result.samples.size();
  if (options.grid) result.grid = buildHeightGrid(*rect_, *maps, result.disparity, sigma_d, params_.grid_cell);
  result.timings.heights_ms = msSince(t0);
  result.timings.total_ms = msSince(t_start) + result.timings.maps_ms;
  return result;
}

}  // namespace fslab
