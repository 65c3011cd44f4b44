// Landmarks — fslab.landmarks.v1 — and observations — fslab.observations.v1 (spec,
// "Landmarks and observations"). Strict reading, errors naming the key path.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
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
};

Landmarks landmarksFromJson(const nlohmann::json& j);
nlohmann::json landmarksToJson(const Landmarks& landmarks);
Observations observationsFromJson(const nlohmann::json& j);
nlohmann::json observationsToJson(const Observations& observations);

Landmarks readLandmarks(const std::filesystem::path& path);
void writeLandmarks(const std::filesystem::path& path, const Landmarks& landmarks);
Observations readObservations(const std::filesystem::path& path);
void writeObservations(const std::filesystem::path& path, const Observations& observations);

}  // namespace fslab
