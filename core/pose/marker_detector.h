// Finding a landmark's ArUco marker near where the current pose predicts it (the
// floor-plane rectification paper, section II: "landmarks are detected around the
// positions on the input images which are predicted from the known 3D position of
// landmarks and the approximate ... pose").
//
// A fisheye image bends a square marker, more so toward the edge of the view, so the
// marker is not looked for in the fisheye image itself: a small virtual pinhole view is
// rendered around the predicted ray through the camera model (cv::remap), where the
// marker is a plain perspective square. ArUco runs there; the marker's centre is the
// intersection of its diagonals — exact under perspective, since a homography keeps
// lines — and is mapped back to the fisheye image through the model.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "core/io/landmarks.h"

namespace fslab {

struct MarkerDetectOptions {
  // A detection counts only if its centre lies within this distance (fisheye px) of
  // the predicted pixel.
  double search_radius_px = 60.0;
  // Extra half-width of the local view beyond the search radius (fisheye px), so that a
  // marker centred at the search radius is still whole in the view.
  double margin_px = 40.0;
  // Local view pixels per fisheye pixel at the prediction (> 1 helps ArUco find
  // small markers).
  double view_scale = 2.0;
  // Refine ArUco's corners to sub-pixel accuracy.
  bool subpixel_corners = true;

  // Throws InputError naming the option.
  void check() const;
};

// Returns the fisheye pixel of `marker`'s centre seen along roughly `predicted_ray`
// (camera frame, any length) in `gray` (CV_8UC1), or nullopt if it is not found within
// the search radius. Throws InputError for a marker type or dictionary that is not
// supported.
std::optional<Eigen::Vector2d> detectMarkerNear(const cv::Mat& gray, const CameraModel& model,
                                                const Marker& marker,
                                                const Eigen::Vector3d& predicted_ray,
                                                const MarkerDetectOptions& options = {});

// Every marker of `dictionary` found in the whole fisheye image (no undistortion; for a
// first guess when there is no pose): ArUco id -> centre pixel (diagonal intersection).
std::map<int, Eigen::Vector2d> detectMarkersInImage(const cv::Mat& gray,
                                                    const std::string& dictionary);

// The OpenCV predefined dictionary id of a name such as "DICT_4X4_50"; InputError if
// unknown.
int arucoDictionaryId(const std::string& name);

}  // namespace fslab
