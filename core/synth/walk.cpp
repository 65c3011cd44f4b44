#include "core/synth/walk.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/io/image_io.h"
#include "core/io/json_reader.h"
#include "core/io/poses.h"
#include "core/io/rig.h"
#include "core/synth/renderer.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {

namespace {
constexpr double kPi = 3.14159265358979323846;
namespace fs = std::filesystem;
}  // namespace

void WalkOptions::check() const {
  auto bad = [](const std::string& what) { throw InputError("walk: " + what); };
  if (frames < 1 || frames > 100000) bad("frames: must be in 1..100000, got " + std::to_string(frames));
  if (!(fps > 0 && fps <= 1000)) bad("fps: must be in (0, 1000]");
  if (image_size < 64 || image_size > 4096) bad("image_size: must be in 64..4096, got " + std::to_string(image_size));
  if (!(std::abs(speed) <= 10)) bad("speed: must be within +-10 m/s");
  if (!(std::abs(sway_deg) <= 20)) bad("sway_deg: must be within +-20");
  if (!(std::abs(bob_m) <= 0.2)) bad("bob_m: must be within +-0.2 m");
  if (!(step_hz >= 0 && step_hz <= 10)) bad("step_hz: must be in [0, 10]");
}

std::vector<std::string> builtinRecordingNames() { return {"walk"}; }

FloorParams walkFloorParams() {
  FloorParams p;
  p.target_area = TargetArea{Eigen::Vector3d(0.0, 0.0, 0.9), 0.8, 0.8, 0.0};
  p.height_resolution = 0.01;
  p.max_height = 0.12;
  p.patch_size = 15;
  p.sample = 4;
  p.grid_cell = 0.02;
  p.check();
  return p;
}

Pose walkRigPose(const WalkOptions& o, long k) {
  const double t = k / o.fps, w = 2 * kPi * o.step_hz;
  const double a = o.sway_deg * kPi / 180;
  const double pitch = a * std::sin(w * t), roll = a * std::sin(0.5 * w * t);
  Pose p;
  p.orientation = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ());
  p.position = Eigen::Vector3d(0.02 * std::sin(0.5 * w * t), o.bob_m * std::sin(w * t + kPi / 2) - o.bob_m, o.speed * t);
  return p;
}

Pose walkLeftPose(const Scene& scene, const WalkOptions& options, long k) {
  const Pose rig = walkRigPose(options, k);
  const Pose& rest = *scene.rig.left().pose;
  return Pose{rig.worldFromCam(rest.position), (rig.orientation * rest.orientation).normalized()};
}

void writeWalkRecording(const fs::path& dir, const WalkOptions& options,
                        const std::function<void(double)>& progress) {
  const Scene world = walkScene(options);
  std::error_code ec;
  fs::create_directories(dir / "left", ec);
  fs::create_directories(dir / "right", ec);
  if (ec || !fs::is_directory(dir / "right")) throw InputError(dir.string() + ": cannot create folder");
  writeRig(dir / "rig.json", world.rig);
  writeFloorParams(dir / "floor.json", walkFloorParams());
  writeFileAtomic(dir / "scene.json", dumpJsonPretty(nlohmann::ordered_json::parse(sceneToJson(world).dump())));
  PoseTrack poses;
  std::string frames = "index,t_left_ns,t_right_ns,left,right\n";
  const std::int64_t t0_ns = 1798156800000000000;  // 2026-12-25T00:00:00Z
  for (long k = 0; k < options.frames; ++k) {
    Scene s = world;
    const Pose rig = walkRigPose(options, k);
    for (RigCamera& cam : s.rig.cameras)
      cam.pose = Pose{rig.worldFromCam(cam.pose->position), (rig.orientation * cam.pose->orientation).normalized()};
    // The seed picks the texture too, so it stays: the world is the same in every frame.
    const RenderedScene r = renderScene(s);
    char name[32];
    std::snprintf(name, sizeof name, "%06ld.png", k);
    writePngAtomic(dir / "left" / name, r.left);
    writePngAtomic(dir / "right" / name, r.right);
    const std::int64_t t = t0_ns + static_cast<std::int64_t>(std::llround(k * 1e9 / options.fps));
    frames += std::to_string(k) + "," + std::to_string(t) + "," + std::to_string(t) + ",left/" + name + ",right/" +
              name + "\n";
    poses[k] = walkLeftPose(world, options, k);
    if (progress) progress(double(k + 1) / options.frames);
  }
  writeFileAtomic(dir / "poses.csv", posesCsv(poses));
  const nlohmann::json session{{"source", "synth walk"},
                               {"frame_rate", options.fps},
                               {"frames_written", options.frames},
                               {"outcome", "complete"}};
  writeFileAtomic(dir / "session.json", dumpJsonPretty(nlohmann::ordered_json::parse(session.dump())));
  writeFileAtomic(dir / "frames.csv", frames);
}

}  // namespace fslab
