// The 3D measurement of Yamaguchi's chapter for one frame: correction images (latitude-longitude
// rectification, section 3.1), template matching along rows (3.2), triangulation, the
// background structure taken away (4.2), clustering by 3D distance (4.1) and the
// cylindroid / ellipse models (4.2, Fig. 7). The CLI, the GUI and the tests call the
// same ObjectsPipeline with the same ObjectsParams.
//
// A frame is a stereo pair (left and right images at the rig's sizes) or a mixed frame
// (mixed_frame.h; the rig's cameras at the full frame's size). Maps are built once per
// rig and frame kind and reused.
#pragma once

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "core/io/rig.h"
#include "core/objects/background.h"
#include "core/objects/correction.h"
#include "core/objects/object_model.h"
#include "core/objects/objects_params.h"
#include "core/objects/point_cloud.h"

namespace fslab {

// One frame: `mixed` set, or `left` and `right` — the two images of a pair or, with
// `fields`, the two fields of a mixed frame already split (splitMixedFrame: as a mixed
// live source delivers them). `name` prefixes error messages.
struct FrameImages {
  cv::Mat left, right, mixed;
  std::string name = "frame";
  bool fields = false;
  static FrameImages pair(cv::Mat l, cv::Mat r, std::string name = "frame") { return {l, r, {}, name, false}; }
  static FrameImages mixedFrame(cv::Mat m, std::string name = "frame") { return {{}, {}, m, name, false}; }
  static FrameImages mixedFields(cv::Mat l, cv::Mat r, std::string name = "frame") { return {l, r, {}, name, true}; }
};

struct ObjectsTimings {
  double maps_ms = 0, rectify_ms = 0, match_ms = 0, triangulate_ms = 0, extract_ms = 0, total_ms = 0;
};

struct StereoMeasurement {
  cv::Mat rect_left, rect_right;  // CV_8UC1 correction images
  cv::Mat disparity;              // CV_32FC1, NaN where no match
  PointCloud cloud;               // the `sample` grid (object regions densified by extract)
  double matched_fraction = 0;    // share of the left correction image's seen pixels matched
  bool mixed = false;             // measured from a mixed frame
  ObjectsTimings timings;
};

struct ObjectsResult {
  StereoMeasurement measurement;
  std::vector<double> height;     // per cloud point: Y above the background
  std::vector<int> labels;        // per cloud point: object id >= 1; 0 background; -1 dropped
  std::vector<ObjectModel> objects;
  std::size_t candidate_points = 0;  // above the background, in range, not strays (clustered next)
  ObjectsTimings timings;
};

class ObjectsPipeline {
 public:
  // Throws InputError for a rig without left/right cameras or poses, or bad parameters.
  ObjectsPipeline(const Rig& rig, const ObjectsParams& params, bool swap_fields = false);

  // Correction images, matching and the point cloud. Throws InputError for images that
  // do not fit the rig (size, a mixed frame of odd height, fields that are not the rig's
  // cameras' fields, left and right sizes differ).
  StereoMeasurement measure(const FrameImages& frame);

  // The background structure from one or more frames of the empty scene.
  void setBackground(const std::vector<FrameImages>& frames);
  void setBackground(const std::vector<const PointCloud*>& clouds);
  const BackgroundSurface& background() const { return background_; }

  // Everything for one frame; needs a background (InputError otherwise).
  ObjectsResult process(const FrameImages& frame);
  // Extraction, clustering and models on an already measured frame.
  ObjectsResult extract(StereoMeasurement measurement) const;

  const LonglatRectification& rectification() const { return rect_; }
  const ObjectsParams& params() const { return params_; }

 private:
  struct Maps {
    CorrectionMaps left, right;
  };
  const Maps& maps(bool mixed);
  cv::Mat toGrey(const cv::Mat& image, const std::string& what) const;

  RigCamera left_, right_;
  ObjectsParams params_;
  bool swap_fields_;
  LonglatRectification rect_;
  std::unique_ptr<Maps> stereo_maps_, mixed_maps_;
  double last_maps_ms_ = 0;
  BackgroundSurface background_;
  Eigen::Vector2d center_xz_;
};

}  // namespace fslab
