#include "core/tasks/map_run.h"

#include <chrono>
#include <cstdio>

#include "core/floor/floor_warnings.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace fslab {

void MapRunOptions::check() const {
  map.check();
  if (!(min_matched_fraction >= 0 && min_matched_fraction <= 1))
    throw InputError("min_matched_fraction: must be in [0, 1], got " + std::to_string(min_matched_fraction));
}

MapRun::MapRun(const Rig& rig, const FloorParams& params, const MapRunOptions& options, PoseTracker* tracker)
    : rig_(rig), params_(params), options_(options), tracker_(tracker), map_(options.map) {
  options_.check();
  if (!rig_.left().pose) throw InputError("the rig's left camera has no pose: the map's frames are measured with it");
}

MapRunFrame MapRun::addFrame(const FloorFrame& frame, const Pose* world_from_left) {
  MapRunFrame out;
  out.index = frame.index;
  const std::string where = frame.index ? "frame " + std::to_string(*frame.index) + ": " : "";
  if (tracker_) {
    const auto t0 = std::chrono::steady_clock::now();
    FloorFrameResult tracked;
    trackFloorFramePose(*tracker_, rig_, frame, &tracked);
    out.pose = tracked.pose;
    for (const PoseWarning& w : out.pose->warnings) out.warnings.push_back({w.code, w.message, frame.index});
    out.world_from_left = *tracker_->rig().left().pose;
    out.pose_ms = msSince(t0);
  } else {
    if (!world_from_left) throw InputError(where + "no pose for the frame");
    out.world_from_left = *world_from_left;
  }

  // Measured with the rig file's poses (top of map_run.h).
  FloorFrameOptions floor_options;
  floor_options.configure_context = options_.configure_context;
  const FloorFrameResult r = runFloorFrame(pipeline_, nullptr, rig_, frame, params_, floor_options);
  for (const Warning& w : r.floor_warnings) out.warnings.push_back(w);
  out.samples = r.floor.samples.size();
  out.valid = r.validSamples();
  out.valid_fraction = r.floor.valid_fraction;
  out.floor_ms = r.floor.timings.total_ms;

  const auto t1 = std::chrono::steady_clock::now();
  const Pose& rig_from_left = *rig_.left().pose;
  const Eigen::Quaterniond rotation = out.world_from_left.orientation * rig_from_left.orientation.conjugate();
  const Eigen::Vector3d translation = out.world_from_left.position - rotation * rig_from_left.position;
  out.fused = map_.addFrame(worldObservations(r.floor.samples, rotation.toRotationMatrix(), translation));
  out.fuse_ms = msSince(t1);
  if (out.fused.cells > out.fused.new_cells && out.fused.matched_fraction < options_.min_matched_fraction) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%.0f %% of the cells seen before agree with the map (under %.0f %%): the frame's pose may be wrong, "
                  "or something stands on the floor",
                  100 * out.fused.matched_fraction, 100 * options_.min_matched_fraction);
    out.warnings.push_back({"map_mismatch", buf, frame.index});
  }
  return out;
}

}  // namespace fslab
