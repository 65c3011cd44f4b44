// The floor-height pipeline of the floor-plane rectification paper for one stereo frame: floor-plane rectification
// (III), bidirectional matching (IV.A), ray-intersection heights (IV.B). The CLI, the GUI
// and the tests all call FloorPipeline::process with the same FloorParams.
//
// The sampling maps depend only on the two poses, the models and the geometric
// parameters (target area, height_resolution, patch_size); they are built on the first
// frame and reused until one of those changes (section III: "built once per pose").
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "core/floor/heights.h"
#include "core/floor/matcher.h"
#include "core/floor/rectification.h"
#include "core/io/floor_params.h"
#include "core/io/mixed_frame.h"
#include "core/io/rig.h"

namespace fslab {

struct FloorRunOptions {
  bool dense = false;  // match every usable pixel (disparity image, GUI); else the sample grid
  bool grid = false;   // build the world-grid height map (implies dense)
};

struct FloorTimings {
  double maps_ms = 0;     // 0 when the cached maps were reused
  double rectify_ms = 0;
  double match_ms = 0;
  double heights_ms = 0;
  double total_ms = 0;
};

struct FloorResult {
  std::shared_ptr<const FloorRectification> rect;
  std::shared_ptr<const RectificationMaps> maps;
  cv::Mat rect_left, rect_right;  // CV_8UC1 rectified images
  cv::Mat disparity;              // CV_32FC1, NaN where no match (or not computed)
  std::vector<FloorSample> samples;
  std::optional<HeightGrid> grid;
  double valid_fraction = 0;      // share of samples with a match
  FloorTimings timings;
};

class FloorPipeline {
 public:
  // Throws InputError for a rig without stereo cameras or poses, bad parameters, a
  // target area neither camera sees (the pipeline is then not configured).
  void configure(const RigCamera& left, const RigCamera& right, const FloorParams& params);

  // Throws InputError when the images do not match the rig (size, type) or were not
  // configured.
  FloorResult process(const cv::Mat& left_image, const cv::Mat& right_image,
                      const FloorRunOptions& options = {});

  // The same for a mixed frame (mixed_frame.h) of the rig's full frame size, from one
  // camera holding both views: each field is sampled through the floor maps with its
  // rows converted (v_field = (v_full - offset) / 2), so the heights are those of the
  // full-size pair at half the vertical resolution. The result's maps are the fields'.
  // Throws InputError for an odd number of rows or a frame that is not the cameras' size.
  FloorResult processMixed(const cv::Mat& mixed_frame, bool swap_fields, const FloorRunOptions& options = {});
  // The same for the two fields of a mixed frame, already split (splitMixedFrame): the
  // left camera's and the right camera's, each as many rows as its field has.
  FloorResult processFields(const cv::Mat& left_field, const cv::Mat& right_field, bool swap_fields,
                            const FloorRunOptions& options = {});

  const FloorRectification* rectification() const { return rect_.get(); }

 private:
  FloorResult run(const cv::Mat& left, const cv::Mat& right, std::shared_ptr<const RectificationMaps> maps,
                  const FloorRunOptions& options, std::chrono::steady_clock::time_point t_start);
  const std::shared_ptr<const RectificationMaps>& fieldMaps(bool swap_fields);
  void checkMixedRig() const;
  void requireConfigured() const;

  RigCamera left_, right_;
  FloorParams params_;
  std::shared_ptr<const FloorRectification> rect_;
  // Not const here: a rebuild reuses the buffers of maps no result holds any more.
  std::shared_ptr<RectificationMaps> maps_;
  // The maps converted to the fields of a mixed frame, built on the first mixed frame
  // after each map rebuild (configure drops them with the maps).
  std::shared_ptr<const RectificationMaps> field_maps_;
  bool field_maps_swap_ = false;
  double last_maps_ms_ = 0;
  bool configured_ = false;
};

// Converts an image of any depth/channels (8/16-bit, grey/BGR) to 8-bit grey, checking its
// size against the camera. `what` names it in messages ("left image L.png").
cv::Mat toGrey8(const cv::Mat& image, const RigCamera& camera, const std::string& what);

}  // namespace fslab
