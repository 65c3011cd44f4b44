// One frame of floor heights (the floor-plane rectification paper), as `fslab-cli floor`
// and the app's floor view both run it: the pose tracked from the landmarks (section II:
// each frame starts from the last frame's poses), the pipeline configured for the rig
// with those poses (its maps are kept while the geometry stays, floor_pipeline.h), the
// pair or the mixed frame's two fields measured, and the frame's warnings.
//
//   FloorPipeline pipeline;
//   PoseTracker tracker(rig, landmarks, detect);          // optional
//   FloorFrame frame{left, right};
//   const FloorFrameResult r = runFloorFrame(pipeline, &tracker, rig, frame, params, {});
//
// The caller owns the pipeline and the tracker (the CLI for a whole recording, the app's
// controller across parameter changes) and hands them to one frame at a time.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/floor/floor_pipeline.h"
#include "core/io/floor_params.h"
#include "core/io/landmarks.h"
#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/pose/detect_and_refine.h"

namespace fslab {

// One frame: a stereo pair, or the two fields of one camera's mixed frame
// (splitMixedFrame: half the rig's rows each).
struct FloorFrame {
  cv::Mat left, right;  // 8-bit grey
  bool fields = false;
  bool swap_fields = false;   // fields: the left camera is in the odd rows
  std::optional<long> index;  // a recording's frame: its warnings carry it
  // The landmarks' pixels in this frame instead of detecting their markers (nullptr:
  // detect them in the images; in fields, shown at the full frame's size).
  const ObservationSet* observations = nullptr;
};

struct FloorFrameOptions {
  FloorRunOptions run;  // dense matching, the world grid
  // A pose the frame's landmarks do not bear out: false, the run throws (PoseRejected;
  // the CLI); true, the frame is measured with the tracker's last poses and
  // FloorFrameResult::pose_error says why (the app, on live frames).
  bool keep_poses_on_failure = false;
  // Prefixes an InputError of configure() (the parameters with the rig's geometry), so
  // that the message names both files: "floor.json with rig.json: ". Empty: none.
  std::string configure_context;
  // Called once the pose is refined, before the frame is measured (the CLI prints the
  // fits then, so they precede the frame's own messages).
  std::function<void(const PoseResult&)> on_pose;
};

struct FloorFrameResult {
  FloorResult floor;
  Rig rig;  // the rig the frame was measured with (the tracked poses, if tracking)
  // With tracking: the refined pose, unless it failed (keep_poses_on_failure).
  std::optional<PoseResult> pose;
  std::optional<std::size_t> landmarks_detected;  // markers found in the left image (detected)
  std::string pose_error;                         // keep_poses_on_failure: why it failed
  double pose_ms = 0;
  // The pose's warnings and then the floor's (floorWarnings), with the frame's index.
  std::vector<Warning> pose_warnings, floor_warnings;

  std::optional<double> poseRmsPx() const { return pose ? std::optional<double>(pose->rms_px) : std::nullopt; }
  // pose_warnings followed by floor_warnings: the frame's, as the report lists them.
  std::vector<Warning> warnings() const;
  std::size_t validSamples() const;
};

// A recording's frame read as runFloorFrame takes it: a stereo pair (`left`, `right`) or
// one camera's mixed frame (`mixed`, split into its fields), each image checked against
// the rig and converted to 8-bit grey; messages name the file.
FloorFrame readFloorFrame(const Rig& rig, const std::filesystem::path& left, const std::filesystem::path& right,
                          const std::filesystem::path& mixed, bool swap_fields, std::optional<long> index);

// Section II for one frame: `tracker` updated from the frame's landmarks (its given
// observations, or the markers found in the images); `out`'s pose and landmarks_detected
// set. Throws PoseRejected as the tracker does. runFloorFrame calls it; the map's task
// (map_run.h) too, which measures the frame with the rig file's poses instead.
void trackFloorFramePose(PoseTracker& tracker, const Rig& rig, const FloorFrame& frame, FloorFrameResult* out);

// Runs one frame. `tracker` may be null (the rig's poses are used as they are); else it
// is updated from the frame's landmarks and its rig is the one measured with. Throws
// InputError for images that do not fit the rig or parameters the rig cannot use
// (prefixed with configure_context), PoseRejected as above.
FloorFrameResult runFloorFrame(FloorPipeline& pipeline, PoseTracker* tracker, const Rig& rig, const FloorFrame& frame,
                               const FloorParams& params, const FloorFrameOptions& options);

}  // namespace fslab
