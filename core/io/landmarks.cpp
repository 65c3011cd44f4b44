// Landmarks and observations files (spec, "Landmarks"). Key paths in messages use the
// names in the file: "cameras.left.L1[0]", "frames.12.right.L3".
#include "core/io/landmarks.h"

#include <array>
#include <set>

#include <opencv2/aruco.hpp>

#include "core/io/json_reader.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr const char* kLandmarksFormat = "fslab.landmarks.v1";
constexpr const char* kObservationsFormat = "fslab.observations.v1";

struct DictionaryName {
  const char* name;
  cv::aruco::PREDEFINED_DICTIONARY_NAME id;
};

// OpenCV 4.6's predefined dictionaries, by the names of their enumerators.
#define FSLAB_DICT(name) DictionaryName{#name, cv::aruco::name}
constexpr std::array kDictionaries = {
    FSLAB_DICT(DICT_4X4_50),         FSLAB_DICT(DICT_4X4_100),       FSLAB_DICT(DICT_4X4_250),
    FSLAB_DICT(DICT_4X4_1000),       FSLAB_DICT(DICT_5X5_50),        FSLAB_DICT(DICT_5X5_100),
    FSLAB_DICT(DICT_5X5_250),        FSLAB_DICT(DICT_5X5_1000),      FSLAB_DICT(DICT_6X6_50),
    FSLAB_DICT(DICT_6X6_100),        FSLAB_DICT(DICT_6X6_250),       FSLAB_DICT(DICT_6X6_1000),
    FSLAB_DICT(DICT_7X7_50),         FSLAB_DICT(DICT_7X7_100),       FSLAB_DICT(DICT_7X7_250),
    FSLAB_DICT(DICT_7X7_1000),       FSLAB_DICT(DICT_ARUCO_ORIGINAL), FSLAB_DICT(DICT_APRILTAG_16h5),
    FSLAB_DICT(DICT_APRILTAG_25h9),  FSLAB_DICT(DICT_APRILTAG_36h10), FSLAB_DICT(DICT_APRILTAG_36h11),
};
#undef FSLAB_DICT

Marker readMarker(const JsonReader& r) {
  r.allowKeys({"type", "dictionary", "id"});
  Marker m;
  const JsonReader type = r.member("type");
  m.type = type.asString();
  if (m.type != "aruco") type.fail("unknown marker type '" + m.type + "' (known: aruco)");

  const JsonReader dict = r.member("dictionary");
  m.dictionary = dict.asString();
  const std::optional<int> dict_id = arucoDictionaryFromName(m.dictionary);
  if (!dict_id) {
    std::string known;
    for (const DictionaryName& d : kDictionaries) known += (known.empty() ? "" : ", ") + std::string(d.name);
    dict.fail("unknown ArUco dictionary '" + m.dictionary + "' (known: " + known + ")");
  }

  const JsonReader id = r.member("id");
  m.id = id.asInt();
  const int size = arucoDictionarySize(*dict_id);
  if (m.id < 0 || m.id >= size) {
    id.fail("must be a marker id in 0.." + std::to_string(size - 1) + " of " + m.dictionary +
            ", got " + std::to_string(m.id));
  }
  return m;
}

Landmark readLandmark(const JsonReader& r) {
  r.allowKeys({"id", "position", "marker", "extra"});
  Landmark lm;
  const JsonReader id = r.member("id");
  lm.id = id.asString();
  if (lm.id.empty()) id.fail("must not be empty");
  lm.position = r.vector<3>("position");
  if (const auto marker = r.optionalMember("marker")) lm.marker = readMarker(*marker);
  lm.extra = r.extra();
  return lm;
}

void checkFormat(const JsonReader& r, const char* expected) {
  const JsonReader format = r.member("format");
  const std::string got = format.asString();
  if (got != expected) format.fail(std::string("expected '") + expected + "', got '" + got + "'");
}

// {camera: {landmark id: [u, v]}}
ObservationSet readObservationSet(const JsonReader& r) {
  r.expectObject();
  ObservationSet set;
  for (const std::string& cam : r.keys()) {
    const JsonReader c = r.member(cam);
    c.expectObject();
    for (const std::string& id : c.keys()) set[cam][id] = c.vector<2>(id);
    if (c.keys().empty()) set[cam];  // a camera that sees none of the landmarks
  }
  return set;
}

ordered_json observationSetToJson(const ObservationSet& set) {
  ordered_json j = ordered_json::object();
  for (const auto& [cam, pixels] : set) {
    ordered_json c = ordered_json::object();
    for (const auto& [id, uv] : pixels) c[id] = {uv.x(), uv.y()};
    j[cam] = std::move(c);
  }
  return j;
}

// A frame key is a non-negative decimal integer ("0", "12").
long readFrameIndex(const JsonReader& frames, const std::string& key) {
  const bool digits = !key.empty() && key.size() <= 15 &&
                      key.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) {
    frames.fail("key '" + key + "' is not a frame index (a non-negative integer)");
  }
  return std::stol(key);
}

ordered_json landmarksToOrderedJson(const Landmarks& landmarks) {
  ordered_json list = ordered_json::array();
  for (const Landmark& lm : landmarks.landmarks) {
    ordered_json l{{"id", lm.id}, {"position", {lm.position.x(), lm.position.y(), lm.position.z()}}};
    if (lm.marker) {
      l["marker"] = {{"type", lm.marker->type}, {"dictionary", lm.marker->dictionary},
                     {"id", lm.marker->id}};
    }
    if (!lm.extra.is_null()) l["extra"] = ordered_json(lm.extra);
    list.push_back(std::move(l));
  }
  ordered_json j{{"format", kLandmarksFormat}, {"landmarks", std::move(list)}};
  if (!landmarks.extra.is_null()) j["extra"] = ordered_json(landmarks.extra);
  return j;
}

ordered_json observationsToOrderedJson(const Observations& obs) {
  ordered_json j{{"format", kObservationsFormat}};
  if (!obs.cameras.empty() || obs.frames.empty()) j["cameras"] = observationSetToJson(obs.cameras);
  if (!obs.frames.empty()) {
    ordered_json frames = ordered_json::object();
    for (const auto& [index, set] : obs.frames) frames[std::to_string(index)] = observationSetToJson(set);
    j["frames"] = std::move(frames);
  }
  if (!obs.extra.is_null()) j["extra"] = ordered_json(obs.extra);
  return j;
}


}  // namespace

std::optional<int> arucoDictionaryFromName(std::string_view name) {
  for (const DictionaryName& d : kDictionaries) {
    if (name == d.name) return static_cast<int>(d.id);
  }
  return std::nullopt;
}

std::vector<std::string> arucoDictionaryNames() {
  std::vector<std::string> names;
  for (const DictionaryName& d : kDictionaries) names.emplace_back(d.name);
  return names;
}

int arucoDictionarySize(int dictionary) {
  return cv::aruco::getPredefinedDictionary(dictionary)->bytesList.rows;
}

const Landmark* Landmarks::find(const std::string& id) const {
  for (const Landmark& lm : landmarks) {
    if (lm.id == id) return &lm;
  }
  return nullptr;
}

Landmarks landmarksFromJson(const json& j) {
  const JsonReader r(j);
  r.allowKeys({"format", "landmarks", "extra"});
  checkFormat(r, kLandmarksFormat);
  Landmarks out;
  const JsonReader list = r.member("landmarks");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Landmark lm = readLandmark(list[i]);
    if (!ids.insert(lm.id).second) {
      list[i].member("id").fail("duplicate landmark id '" + lm.id + "'");
    }
    // A detected marker must say which landmark it is.
    for (const Landmark& other : out.landmarks) {
      if (lm.marker && other.marker && other.marker->dictionary == lm.marker->dictionary &&
          other.marker->id == lm.marker->id) {
        list[i].member("marker").fail("landmarks '" + other.id + "' and '" + lm.id + "' both have marker id " +
                                      std::to_string(lm.marker->id) + " of " + lm.marker->dictionary);
      }
    }
    out.landmarks.push_back(std::move(lm));
  }
  out.extra = r.extra();
  return out;
}

json landmarksToJson(const Landmarks& landmarks) { return json(landmarksToOrderedJson(landmarks)); }

Observations observationsFromJson(const json& j) {
  const JsonReader r(j);
  r.allowKeys({"format", "cameras", "frames", "extra"});
  checkFormat(r, kObservationsFormat);
  if (!r.has("cameras") && !r.has("frames")) r.fail("needs 'cameras' or 'frames' (or both)");
  Observations out;
  if (const auto cameras = r.optionalMember("cameras")) out.cameras = readObservationSet(*cameras);
  if (const auto frames = r.optionalMember("frames")) {
    frames->expectObject();
    for (const std::string& key : frames->keys()) {
      const long index = readFrameIndex(*frames, key);
      if (out.frames.count(index)) {
        frames->fail("frame " + std::to_string(index) + " appears twice (key '" + key + "')");
      }
      out.frames[index] = readObservationSet(frames->member(key));
    }
  }
  out.extra = r.extra();
  return out;
}

json observationsToJson(const Observations& observations) {
  return json(observationsToOrderedJson(observations));
}

Landmarks readLandmarks(const fs::path& path) { return readJsonFileAs(path, &landmarksFromJson); }

void writeLandmarks(const fs::path& path, const Landmarks& landmarks) {
  writeFileAtomic(path, dumpJsonPretty(landmarksToOrderedJson(landmarks)));
}

Observations readObservations(const fs::path& path) { return readJsonFileAs(path, &observationsFromJson); }

void writeObservations(const fs::path& path, const Observations& observations) {
  writeFileAtomic(path, dumpJsonPretty(observationsToOrderedJson(observations)));
}

}  // namespace fslab
