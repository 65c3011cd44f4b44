// Landmarks — fslab.landmarks.v1 — and observations — fslab.observations.v1 (spec,
// "Landmarks"). Strict reading, errors naming the key path ("landmarks[2].marker.id:
// must be a marker id in 0..49 of DICT_4X4_50, got 50"); file functions prefix the path.
// `extra` objects (top level, landmark) are kept verbatim and otherwise ignored.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace fslab {

struct Marker {
  std::string type;        // "aruco"
  std::string dictionary;  // e.g. "DICT_4X4_50"
  int id = 0;
};

struct Landmark {
  std::string id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, m (a marker's centre)
  std::optional<Marker> marker;                        // absent: picked by hand
  nlohmann::json extra;
};

struct Landmarks {
  std::vector<Landmark> landmarks;
  nlohmann::json extra;
  const Landmark* find(const std::string& id) const;
};

// camera name -> landmark id -> pixel (u, v)
using ObservationSet = std::map<std::string, std::map<std::string, Eigen::Vector2d>>;

struct Observations {
  ObservationSet cameras;                  // single-image observations
  std::map<long, ObservationSet> frames;   // for a recording: frame index -> cameras
  nlohmann::json extra;                    // the top-level `extra` object; null when absent
};

// ArUco dictionaries by OpenCV's enumerator names ("DICT_4X4_50", "DICT_APRILTAG_36h11"):
// the cv::aruco::PREDEFINED_DICTIONARY_NAME value, or nullopt for an unknown name.
std::optional<int> arucoDictionaryFromName(std::string_view name);
std::vector<std::string> arucoDictionaryNames();
// The number of markers in a predefined dictionary (DICT_4X4_50: 50).
int arucoDictionarySize(int dictionary);

Landmarks landmarksFromJson(const nlohmann::json& j);
nlohmann::json landmarksToJson(const Landmarks& landmarks);
Observations observationsFromJson(const nlohmann::json& j);
nlohmann::json observationsToJson(const Observations& observations);

Landmarks readLandmarks(const std::filesystem::path& path);
void writeLandmarks(const std::filesystem::path& path, const Landmarks& landmarks);
Observations readObservations(const std::filesystem::path& path);
void writeObservations(const std::filesystem::path& path, const Observations& observations);

}  // namespace fslab
