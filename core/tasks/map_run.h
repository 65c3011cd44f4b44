// The fused floor map over a recording (`fslab-cli map`; docs/algorithms.md, "Fused floor
// map"): each frame measured as `floor` measures it, moved into the world by the frame's
// pose and fused into one world-fixed HeightMap (core/floor/height_map.h).
//
// Frames: the target area of the floor parameters lies in the rig file's frame — where
// the rig file's poses put the floor relative to the cameras, as for `floor` without
// landmarks. Every frame is measured there (so the pipeline's maps are built once, not
// per frame), and its points are moved into the world by
//   world_from_measured = world_from_left(frame) * inverse(rig_from_left),
// rig_from_left the rig file's left pose, world_from_left the frame's (from POSES.csv, or
// tracked from the landmarks, section II). The triangulation is the cameras' (their
// relation is the rig's), so a point is where the cameras saw it whatever pose the maps
// were built for; a frame whose floor is tilted or nearer than the rig file says is
// searched at other disparities (within max_height). A sample's sigma is kept as the
// measured frame's vertical sigma: the frames' tilt against the world (a few degrees)
// changes it by its cosine.
//
//   MapRun run(rig, params, options, tracker);   // tracker null: poses given per frame
//   for (...) run.addFrame(readFloorFrame(...), &pose_or_null);
//   heightMapCsv(run.map().cells());
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/floor/floor_pipeline.h"
#include "core/floor/height_map.h"
#include "core/io/floor_params.h"
#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/pose/detect_and_refine.h"
#include "core/tasks/floor_frame.h"

namespace fslab {

struct MapRunOptions {
  HeightMapOptions map;
  // A frame whose cells seen before agree with the map less than this (MapFrameStats::
  // matched_fraction) gets the warning `map_mismatch`: its pose is likely wrong.
  double min_matched_fraction = 0.5;
  // Prefixes an InputError of the pipeline's configure (floor_frame.h).
  std::string configure_context;

  void check() const;  // InputError naming the option
};

struct MapRunFrame {
  std::optional<long> index;
  Pose world_from_left;               // the pose the frame was moved by
  std::optional<PoseResult> pose;     // tracked: the refined pose
  std::size_t samples = 0, valid = 0;  // the frame's samples, matched
  double valid_fraction = 0;
  MapFrameStats fused;
  std::vector<Warning> warnings;      // the pose's, the floor's, map_mismatch
  double floor_ms = 0, pose_ms = 0, fuse_ms = 0;
};

class MapRun {
 public:
  // `tracker` (may be null) outlives the run; with it, each frame's pose is tracked from
  // its landmarks, else addFrame takes it. Throws InputError for a rig without the left
  // camera's pose or bad options.
  MapRun(const Rig& rig, const FloorParams& params, const MapRunOptions& options, PoseTracker* tracker = nullptr);

  // Measures and fuses one frame. `world_from_left` is required without a tracker and
  // ignored with one. Throws InputError as runFloorFrame, PoseRejected from the tracker.
  MapRunFrame addFrame(const FloorFrame& frame, const Pose* world_from_left = nullptr);

  const HeightMap& map() const { return map_; }
  const FloorPipeline& pipeline() const { return pipeline_; }

 private:
  Rig rig_;
  FloorParams params_;
  MapRunOptions options_;
  PoseTracker* tracker_ = nullptr;
  FloorPipeline pipeline_;
  HeightMap map_;
};

}  // namespace fslab
