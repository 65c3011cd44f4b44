// The loop of the floor-plane rectification paper, section II: predict each landmark's pixel from the current pose,
// detect its marker there, update the pose from the detections, and repeat "until the
// estimation converges". Also the helper for recordings, where each frame starts from
// the previous frame's pose (spec, "Command line": "each frame's pose starts from the
// previous frame's").
#pragma once

#include <map>
#include <string>

#include <opencv2/core.hpp>

#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/pose/marker_detector.h"
#include "core/pose/pose_estimator.h"

namespace fslab {

struct DetectOptions {
  PoseOptions pose;            // how each update refines the pose
  MarkerDetectOptions marker;  // how each landmark is looked for
  // Rounds of "detect, refine" at most.
  int max_loop_iterations = 10;
  // Converged when no camera's pose moves more than both of these in one round.
  double converged_position_m = 1e-4;
  double converged_orientation_deg = 0.01;

  // Throws InputError naming the option.
  void check() const;
};

// Camera name -> image (CV_8UC1 or CV_8UC3, the camera's image size).
using CameraImages = std::map<std::string, cv::Mat>;

struct DetectResult {
  PoseResult pose;             // the final refinement (its rig holds the poses)
  ObservationSet observations; // the markers found in the last round
  int loop_iterations = 0;
  bool converged = false;      // the pose stopped moving before max_loop_iterations
};

// One detection pass at the rig's current poses: every landmark with a marker that
// projects into a camera's image is looked for near its predicted pixel. A camera
// without a pose is searched as a whole image instead (no prediction).
ObservationSet detectLandmarks(const Rig& rig, const Landmarks& landmarks,
                               const CameraImages& images, const MarkerDetectOptions& options = {});

// The loop. The rig's poses are the approximate starting poses; `relation` is the rig
// whose poses give the calibrated left-right relation (refineRigPose; null: `rig`).
// Throws InputError for missing or wrongly sized images and for everything
// refineRigPose rejects (PoseRejected included).
DetectResult detectAndRefine(const Rig& rig, const Landmarks& landmarks,
                             const CameraImages& images, const DetectOptions& options = {},
                             const Rig* relation = nullptr);

// For a recording: keeps the last frame's poses as the next frame's start. The
// left-right relation kept (joint mode) and compared with is the start rig's, every
// frame.
class PoseTracker {
 public:
  PoseTracker(Rig start, Landmarks landmarks, DetectOptions options = {})
      : rig_(start), calibrated_(std::move(start)), landmarks_(std::move(landmarks)),
        options_(std::move(options)) {}

  DetectResult update(const CameraImages& images);
  PoseResult update(const ObservationSet& observations);
  const Rig& rig() const { return rig_; }

 private:
  Rig rig_;
  Rig calibrated_;  // the start: its relation is the calibration's
  Landmarks landmarks_;
  DetectOptions options_;
};

}  // namespace fslab
