// Session files — fslab.session.v1 (spec, "Sessions"; keys in docs/sessions.md): what a
// GUI session needs to come back exactly as it was — the source (a built-in scene, a
// stereo pair of image files, one frame of a recording, or live cameras), the rig with its solved
// poses, the landmarks, the observations picked or corrected by hand, and the floor and
// object parameters. Each part is the same JSON document its own file would hold (the
// rig a fslab.rig.v1 document, …), nested under its key, so one reader checks both.
//
// Paths (image files, a recording folder, masks) are written relative to the session
// file's folder when they can be, and read relative to it: a session folder can be
// moved or shared with its data. Reading is strict like every reader: errors name the
// key path ("session.json: floor.patch_size: must be odd and >= 3, got 30").
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/io/floor_params.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/objects/objects_params.h"

namespace fslab {

inline constexpr const char* kSessionFormat = "fslab.session.v1";

struct SessionSource {
  enum class Kind { kBuiltin, kImages, kRecording, kLive };
  Kind kind = Kind::kBuiltin;
  std::string scene = "floor";              // kBuiltin: core/synth builtinScene name
  std::filesystem::path left, right;        // kImages: absolute after reading
  std::filesystem::path recording;          // kRecording: the folder, absolute after reading
  long frame = 0;                           // kRecording: frames.csv index shown
  std::string spec;                         // kLive: a SOURCE string (spec, "Command line")
  // kLive: the camera settings as CaptureRequest::toJson writes them (without
  // "source"); null: the cameras' own. Checked when the source is opened.
  nlohmann::json capture;
};

std::string sessionSourceKindName(SessionSource::Kind kind);  // "builtin", "images", "recording", "live"

struct Session {
  SessionSource source;
  std::optional<Rig> rig;              // absent: a built-in scene's own rig
  Landmarks landmarks;
  Observations observations;
  std::optional<FloorParams> floor;    // absent: no target area chosen yet
  std::optional<ObjectsParams> objects;
  nlohmann::json extra;                // the top-level `extra` object; null when absent
};

// `base_dir` is the session file's folder: relative paths are resolved against it
// (masks are loaded when `load_masks`), and written relative to it.
Session sessionFromJson(const nlohmann::json& j, const std::filesystem::path& base_dir,
                        bool load_masks = true);
nlohmann::json sessionToJson(const Session& session, const std::filesystem::path& base_dir);

// Files. Errors are prefixed with the file's path; writing is atomic (a failed save
// leaves the previous session file as it was).
Session readSession(const std::filesystem::path& path);
void writeSession(const std::filesystem::path& path, const Session& session);

// `path` relative to `base_dir` when both are absolute and a relative path exists;
// otherwise `path` unchanged. Used for every path a session writes.
std::filesystem::path relativeToDir(const std::filesystem::path& path,
                                    const std::filesystem::path& base_dir);

}  // namespace fslab
