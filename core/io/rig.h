// Rig files — fslab.rig.v1 (spec, "Rig file"). Strict reading: unknown keys, missing
// keys, wrong types, non-finite numbers, non-unit or zero quaternions and parameters
// outside a model's domain are errors naming the key path, e.g.
//   "rig.json: cameras[1].model.fx: must be > 0".
// `extra` objects (top level, camera) are kept verbatim and otherwise ignored.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"

namespace fslab {

struct RigCamera {
  std::string name;
  int width = 0, height = 0;  // image_size [w, h] in px
  CameraModel model;
  std::optional<Pose> pose;   // world_from_camera; absent = not yet estimated
  std::string mask_path;      // as written in the file (relative to the rig file), or ""
  cv::Mat mask;               // CV_8UC1, 255 = sees the scene; empty = no mask
  nlohmann::json extra;       // null when absent
};

struct Rig {
  std::vector<RigCamera> cameras;
  nlohmann::json extra;

  const RigCamera* find(const std::string& name) const;
  RigCamera* find(const std::string& name);
  // The cameras "left" and "right"; throw InputError if the rig is not a stereo rig.
  const RigCamera& left() const;
  const RigCamera& right() const;
  RigCamera& left();
  RigCamera& right();
};

// `base_dir` resolves relative mask paths; masks are loaded (and checked to be the
// camera's image size) when `load_masks` is true.
Rig rigFromJson(const nlohmann::json& j, const std::filesystem::path& base_dir = {},
                bool load_masks = true);
nlohmann::json rigToJson(const Rig& rig);

// Model objects alone (the "model" key of a camera).
CameraModel cameraModelFromJson(const nlohmann::json& j, const std::string& key_path);
nlohmann::json cameraModelToJson(const CameraModel& model);

// Files. Errors are prefixed with the file's path. Writing is atomic; masks are not
// rewritten (their paths are kept).
Rig readRig(const std::filesystem::path& path);
// Makes relative mask paths absolute against `base_dir` (the rig file's folder), so the
// rig can be written elsewhere (a session) and still name its masks.
void resolveMaskPaths(Rig& rig, const std::filesystem::path& base_dir);
void writeRig(const std::filesystem::path& path, const Rig& rig);
// For the work that needs a stereo pair: InputError "<path>: cameras: no camera named
// 'right' (...)" unless `rig` (read from `path`) has the cameras 'left' and 'right'.
void checkStereoRig(const Rig& rig, const std::filesystem::path& path);

}  // namespace fslab
