#include "core/session/session.h"

#include "core/io/json_reader.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr SessionSource::Kind kKinds[] = {SessionSource::Kind::kBuiltin,
                                          SessionSource::Kind::kImages,
                                          SessionSource::Kind::kRecording,
                                          SessionSource::Kind::kLive};

fs::path resolve(const std::string& written, const fs::path& base_dir) {
  const fs::path p(written);
  if (p.is_absolute() || base_dir.empty()) return p.lexically_normal();
  return (base_dir / p).lexically_normal();
}

// Runs a nested document's reader; its InputErrors get "<key>." in front.
template <typename F>
auto nested(const JsonReader& r, const char* key, F&& from_json) {
  const JsonReader part = r.member(key);
  try {
    return from_json(part.value());
  } catch (const InputError& e) {
    rethrowWithPrefix(e, std::string(key) + ".");
  }
}

SessionSource readSource(const JsonReader& r, const fs::path& base_dir) {
  r.expectObject();
  SessionSource s;
  const JsonReader kind = r.member("kind");
  const std::string name = kind.asString();
  bool known = false;
  for (SessionSource::Kind k : kKinds) {
    if (sessionSourceKindName(k) == name) {
      s.kind = k;
      known = true;
    }
  }
  if (!known) kind.fail("unknown source kind '" + name + "' (known: builtin, images, recording, live)");
  switch (s.kind) {
    case SessionSource::Kind::kBuiltin:
      r.allowKeys({"kind", "scene"});
      s.scene = r.string("scene");
      if (s.scene.empty()) r.member("scene").fail("must not be empty");
      break;
    case SessionSource::Kind::kImages:
      r.allowKeys({"kind", "left", "right"});
      s.left = resolve(r.string("left"), base_dir);
      s.right = resolve(r.string("right"), base_dir);
      break;
    case SessionSource::Kind::kRecording:
      r.allowKeys({"kind", "path", "frame"});
      s.recording = resolve(r.string("path"), base_dir);
      if (r.has("frame")) {
        s.frame = r.integer("frame");
        if (s.frame < 0) r.member("frame").fail("must be >= 0, got " + std::to_string(s.frame));
      }
      break;
    case SessionSource::Kind::kLive:
      r.allowKeys({"kind", "spec", "capture"});
      s.spec = r.string("spec");
      if (s.spec.empty()) r.member("spec").fail("must not be empty");
      if (r.has("capture")) s.capture = r.member("capture").expectObject().value();
      break;
  }
  return s;
}

json sourceToJson(const SessionSource& s, const fs::path& base_dir) {
  json j{{"kind", sessionSourceKindName(s.kind)}};
  switch (s.kind) {
    case SessionSource::Kind::kBuiltin:
      j["scene"] = s.scene;
      break;
    case SessionSource::Kind::kImages:
      j["left"] = relativeToDir(s.left, base_dir).generic_string();
      j["right"] = relativeToDir(s.right, base_dir).generic_string();
      break;
    case SessionSource::Kind::kRecording:
      j["path"] = relativeToDir(s.recording, base_dir).generic_string();
      j["frame"] = s.frame;
      break;
    case SessionSource::Kind::kLive:
      j["spec"] = s.spec;
      if (s.capture.is_object()) j["capture"] = s.capture;
      break;
  }
  return j;
}

}  // namespace

std::string sessionSourceKindName(SessionSource::Kind kind) {
  switch (kind) {
    case SessionSource::Kind::kBuiltin: return "builtin";
    case SessionSource::Kind::kImages: return "images";
    case SessionSource::Kind::kRecording: return "recording";
    case SessionSource::Kind::kLive: return "live";
  }
  return "?";
}

fs::path relativeToDir(const fs::path& path, const fs::path& base_dir) {
  if (!path.is_absolute() || !base_dir.is_absolute()) return path;
  const fs::path rel = path.lexically_normal().lexically_relative(base_dir.lexically_normal());
  return rel.empty() ? path : rel;
}

Session sessionFromJson(const json& j, const fs::path& base_dir, bool load_masks) {
  const JsonReader r(j);
  r.expectObject();
  // The format first: another fslab file opened as a session says what it is.
  const JsonReader format = r.member("format");
  if (format.asString() != kSessionFormat) {
    format.fail(std::string("expected '") + kSessionFormat + "', got '" + format.asString() + "'");
  }
  r.allowKeys({"format", "source", "rig", "landmarks", "observations", "floor", "objects", "extra"});
  Session s;
  s.source = readSource(r.member("source"), base_dir);
  if (r.has("rig")) {
    s.rig = nested(r, "rig", [&](const json& v) { return rigFromJson(v, base_dir, load_masks); });
    // In memory, paths are absolute: the session may be saved elsewhere.
    resolveMaskPaths(*s.rig, base_dir);
  }
  if (r.has("landmarks")) s.landmarks = nested(r, "landmarks", &landmarksFromJson);
  if (r.has("observations")) s.observations = nested(r, "observations", &observationsFromJson);
  if (r.has("floor")) s.floor = nested(r, "floor", &floorParamsFromJson);
  if (r.has("objects")) s.objects = nested(r, "objects", &objectsParamsFromJson);
  s.extra = r.extra();
  return s;
}

namespace {

// Written in reading order: format and source first (json would sort the keys).
nlohmann::ordered_json sessionToOrderedJson(const Session& s, const fs::path& base_dir) {
  nlohmann::ordered_json j{{"format", kSessionFormat}, {"source", sourceToJson(s.source, base_dir)}};
  if (s.rig) {
    Rig rig = *s.rig;
    for (RigCamera& cam : rig.cameras) {
      if (!cam.mask_path.empty()) cam.mask_path = relativeToDir(cam.mask_path, base_dir).generic_string();
    }
    j["rig"] = rigToJson(rig);
  }
  j["landmarks"] = landmarksToJson(s.landmarks);
  j["observations"] = observationsToJson(s.observations);
  if (s.floor) j["floor"] = floorParamsToJson(*s.floor);
  if (s.objects) j["objects"] = objectsParamsToJson(*s.objects);
  if (!s.extra.is_null()) j["extra"] = s.extra;
  return j;
}

}  // namespace

json sessionToJson(const Session& s, const fs::path& base_dir) {
  return json(sessionToOrderedJson(s, base_dir));
}

Session readSession(const fs::path& path) {
  const fs::path base = fs::absolute(path).parent_path();
  return readJsonFileAs(path, [&](const json& j) { return sessionFromJson(j, base); });
}

void writeSession(const fs::path& path, const Session& session) {
  const fs::path base = fs::absolute(path).parent_path();
  writeFileAtomic(path, dumpJsonPretty(sessionToOrderedJson(session, base)));
}

}  // namespace fslab
