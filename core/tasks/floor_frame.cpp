#include "core/tasks/floor_frame.h"

#include <chrono>
#include <exception>

#include "core/floor/floor_warnings.h"
#include "core/io/json_reader.h"
#include "core/io/image_io.h"
#include "core/io/mixed_frame.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace fslab {

std::vector<Warning> FloorFrameResult::warnings() const {
  std::vector<Warning> all = pose_warnings;
  all.insert(all.end(), floor_warnings.begin(), floor_warnings.end());
  return all;
}

std::size_t FloorFrameResult::validSamples() const {
  std::size_t valid = 0;
  for (const FloorSample& s : floor.samples) valid += s.valid;
  return valid;
}

// The pose from the given observations, or from the markers found in the images (a mixed
// frame's fields shown at the full frame's size, whose pixels are the rig's, as the app's
// views show them).
void trackFloorFramePose(PoseTracker& tracker, const Rig& rig, const FloorFrame& frame, FloorFrameResult* out) {
  if (frame.observations) {
    out->pose = tracker.update(*frame.observations);
    return;
  }
  CameraImages images{{"left", frame.left}, {"right", frame.right}};
  if (frame.fields) {
    images = {{"left", fieldToFullFrame(frame.left, fieldLayout(true, frame.swap_fields), rig.left().height)},
              {"right", fieldToFullFrame(frame.right, fieldLayout(false, frame.swap_fields), rig.right().height)}};
  }
  DetectResult det = tracker.update(images);
  out->landmarks_detected = det.observations.count("left") ? det.observations.at("left").size() : 0;
  out->pose = std::move(det.pose);
}

FloorFrame readFloorFrame(const Rig& rig, const std::filesystem::path& left, const std::filesystem::path& right,
                          const std::filesystem::path& mixed, bool swap_fields, std::optional<long> index) {
  FloorFrame frame;
  frame.index = index;
  frame.fields = !mixed.empty();
  frame.swap_fields = swap_fields;
  if (frame.fields) {
    const cv::Mat image = toGrey8(readImage(mixed, rig.left()), rig.left(), mixed.string());
    checkMixedFrame(image, mixed.string());
    Fields split = splitMixedFrame(image, swap_fields);
    frame.left = std::move(split.left);
    frame.right = std::move(split.right);
  } else {
    frame.left = toGrey8(readImage(left, rig.left()), rig.left(), left.string());
    frame.right = toGrey8(readImage(right, rig.right()), rig.right(), right.string());
  }
  return frame;
}

FloorFrameResult runFloorFrame(FloorPipeline& pipeline, PoseTracker* tracker, const Rig& rig, const FloorFrame& frame,
                               const FloorParams& params, const FloorFrameOptions& options) {
  FloorFrameResult out;
  out.rig = rig;
  if (tracker) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      trackFloorFramePose(*tracker, rig, frame, &out);
    } catch (const std::exception& e) {
      if (!options.keep_poses_on_failure) throw;
      out.pose.reset();
      out.landmarks_detected.reset();
      out.pose_error = e.what();  // this frame is measured with the last poses
    }
    out.rig = tracker->rig();
    if (out.pose) {
      for (const PoseWarning& w : out.pose->warnings) out.pose_warnings.push_back({w.code, w.message, frame.index});
      if (options.on_pose) options.on_pose(*out.pose);
    }
    out.pose_ms = msSince(t0);
  }
  try {
    // Reuses the maps unless the geometry changed (floor_pipeline.h).
    pipeline.configure(out.rig.left(), out.rig.right(), params);
  } catch (const InputError& e) {
    if (options.configure_context.empty()) throw;
    rethrowWithPrefix(e, options.configure_context);
  }
  out.floor = frame.fields ? pipeline.processFields(frame.left, frame.right, frame.swap_fields, options.run)
                           : pipeline.process(frame.left, frame.right, options.run);
  out.floor_warnings = floorWarnings(out.floor, params, out.poseRmsPx(), frame.index);
  return out;
}

}  // namespace fslab
