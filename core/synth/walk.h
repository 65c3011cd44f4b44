// The built-in walk (`fslab-cli synth --scene walk`; docs/synthetic-scenes.md, "walk"): a
// rendered recording of a fisheye pair carried forward over a floor with a step and a
// ramp with a biped's sway, with its truth poses as POSES.csv, for the fused map
// (`fslab-cli map`, core/tasks/map_run.h).
//
// Frames: the rig's frame is fslab's world at rest (the rig file's poses: cameras 0.6 m
// up at X = +-0.06, looking along +Z pitched 35 degrees down; image right is -X). At frame
// k (t = k / fps) the rig is at
//   world_from_rig(k) = [R_x(pitch(t)) R_z(roll(t)) | (sway(t), bob(t), speed t)]
// pitch(t) = A sin(2 pi f t), roll(t) = A sin(pi f t) (one lateral sway per stride of two
// steps), bob(t) = B sin(2 pi f t + pi / 2), sway(t) = 0.02 sin(pi f t); A = sway_deg,
// B = bob_m, f = step_hz. POSES.csv holds world_from_left(k) = world_from_rig(k)
// rig_from_left. The floor parameters' target area lies in the rig's frame, ahead of it.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/camera/pose.h"
#include "core/io/floor_params.h"
#include "core/synth/scene.h"

namespace fslab {

struct WalkOptions {
  int frames = 66;          // at 30 fps: 2.2 s, 2.2 m at speed 1 m/s
  double fps = 30;
  int image_size = 640;     // px, square images (equidistant, 200 degrees)
  double speed = 1.0;       // m/s along +Z
  double sway_deg = 3.0;    // pitch and roll amplitude
  double bob_m = 0.02;      // height amplitude
  double step_hz = 1.8;     // steps per second

  void check() const;  // InputError naming the option
};

// The names `fslab-cli synth --scene` writes as a recording: "walk".
std::vector<std::string> builtinRecordingNames();

// The world (floor, step, ramp) with the rig at rest (the rig file's poses).
Scene walkScene(const WalkOptions& options = {});
// The parameters `fslab-cli map` measures the walk with: the target area in the rig's
// frame, 0.8 m x 0.8 m from 0.5 m to 1.3 m ahead.
FloorParams walkFloorParams();
// world_from_rig at frame k (top of file).
Pose walkRigPose(const WalkOptions& options, long k);
// world_from_left at frame k: the walk's POSES.csv row.
Pose walkLeftPose(const Scene& scene, const WalkOptions& options, long k);

// Renders the walk into `dir` (created if needed): a recording folder (docs/formats.md,
// "Recording folder": frames.csv, left/NNNNNN.png, right/NNNNNN.png, session.json) and
// beside it rig.json (at rest), poses.csv (truth), floor.json (walkFloorParams) and
// scene.json (the world). `progress(fraction)` may be null.
void writeWalkRecording(const std::filesystem::path& dir, const WalkOptions& options,
                        const std::function<void(double)>& progress = nullptr);

}  // namespace fslab
