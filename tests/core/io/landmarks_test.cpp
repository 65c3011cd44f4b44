#include "core/io/landmarks.h"

#include <filesystem>
#include <functional>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/input_error.h"
#include <opencv2/aruco.hpp>

#include "core/io/json_reader.h"
#include "core/util/error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

const fs::path kData = fs::path(FSLAB_TEST_DATA_DIR) / "io";
const double kNan = std::numeric_limits<double>::quiet_NaN();

using fslab::testing::errorOf;

fs::path scratchDir() {
  const fs::path dir = fs::path(FSLAB_BINARY_DIR) / "io_landmarks_test";
  fs::create_directories(dir);
  return dir;
}

TEST(LandmarksFile, ReadsTheExample) {
  const Landmarks lms = readLandmarks(kData / "landmarks_example.json");
  ASSERT_EQ(lms.landmarks.size(), 3u);
  const Landmark* l1 = lms.find("L1");
  ASSERT_NE(l1, nullptr);
  EXPECT_EQ(l1->position, Eigen::Vector3d(-1.5, 0.4, 1.2));
  ASSERT_TRUE(l1->marker.has_value());
  EXPECT_EQ(l1->marker->type, "aruco");
  EXPECT_EQ(l1->marker->dictionary, "DICT_4X4_50");
  EXPECT_EQ(l1->marker->id, 3);
  EXPECT_FALSE(lms.find("L2")->marker.has_value());
  EXPECT_EQ(lms.find("L2")->extra, (json{{"painted", true}}));
  EXPECT_EQ(lms.find("L3")->marker->id, 586);  // the last of DICT_APRILTAG_36h11's 587
  EXPECT_EQ(lms.find("L4"), nullptr);
}

TEST(ArucoDictionaries, NamesAndSizesAsOpenCv) {
  EXPECT_EQ(arucoDictionaryFromName("DICT_4X4_50"), cv::aruco::DICT_4X4_50);
  EXPECT_EQ(arucoDictionaryFromName("DICT_APRILTAG_36h11"), cv::aruco::DICT_APRILTAG_36h11);
  EXPECT_EQ(arucoDictionaryFromName("DICT_4x4_50"), std::nullopt);
  EXPECT_EQ(arucoDictionaryNames().size(), 21u);
  // The sizes OpenCV documents in aruco/dictionary.hpp.
  EXPECT_EQ(arucoDictionarySize(cv::aruco::DICT_4X4_50), 50);
  EXPECT_EQ(arucoDictionarySize(cv::aruco::DICT_7X7_1000), 1000);
  EXPECT_EQ(arucoDictionarySize(cv::aruco::DICT_ARUCO_ORIGINAL), 1024);
  EXPECT_EQ(arucoDictionarySize(cv::aruco::DICT_APRILTAG_16h5), 30);
  EXPECT_EQ(arucoDictionarySize(cv::aruco::DICT_APRILTAG_36h11), 587);
}

struct BadDoc {
  const char* what;
  std::function<void(json&)> edit;
  const char* expected;  // the message starts with this
};

class LandmarksBadInput : public ::testing::TestWithParam<BadDoc> {};

TEST_P(LandmarksBadInput, NamesTheKeyPath) {
  json j = parseJsonFile(kData / "landmarks_example.json");
  GetParam().edit(j);
  EXPECT_THAT(errorOf([&] { landmarksFromJson(j); }), ::testing::StartsWith(GetParam().expected))
      << GetParam().what;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, LandmarksBadInput,
    ::testing::Values(
        BadDoc{"wrong format", [](json& j) { j["format"] = "fslab.observations.v1"; },
               "format: expected 'fslab.landmarks.v1', got 'fslab.observations.v1'"},
        BadDoc{"missing landmarks", [](json& j) { j.erase("landmarks"); }, "landmarks: missing"},
        BadDoc{"duplicate id", [](json& j) { j["landmarks"][2]["id"] = "L1"; },
               "landmarks[2].id: duplicate landmark id 'L1'"},
        BadDoc{"one marker for two landmarks",
               [](json& j) { j["landmarks"][2]["marker"] = j["landmarks"][0]["marker"]; },
               "landmarks[2].marker: landmarks 'L1' and 'L3' both have marker id 3 of DICT_4X4_50"},
        BadDoc{"numeric id", [](json& j) { j["landmarks"][1]["id"] = 2; },
               "landmarks[1].id: must be a string, got number"},
        BadDoc{"empty id", [](json& j) { j["landmarks"][1]["id"] = ""; }, "landmarks[1].id: must not be empty"},
        BadDoc{"misspelt key", [](json& j) { j["landmarks"][1]["positon"] = {0, 0, 0}; },
               "landmarks[1]: unknown key 'positon'"},
        BadDoc{"position of 2", [](json& j) { j["landmarks"][0]["position"] = {1.0, 2.0}; },
               "landmarks[0].position: must be an array of 3 numbers, got 2 values"},
        BadDoc{"position NaN", [](json& j) { j["landmarks"][0]["position"][2] = kNan; },
               "landmarks[0].position[2]: must be a finite number, got nan"},
        BadDoc{"marker type", [](json& j) { j["landmarks"][0]["marker"]["type"] = "apriltag"; },
               "landmarks[0].marker.type: unknown marker type 'apriltag' (known: aruco)"},
        BadDoc{"marker dictionary", [](json& j) { j["landmarks"][0]["marker"]["dictionary"] = "DICT_4X4_51"; },
               "landmarks[0].marker.dictionary: unknown ArUco dictionary 'DICT_4X4_51' (known: DICT_4X4_50, "},
        BadDoc{"marker id past the dictionary", [](json& j) { j["landmarks"][0]["marker"]["id"] = 50; },
               "landmarks[0].marker.id: must be a marker id in 0..49 of DICT_4X4_50, got 50"},
        BadDoc{"marker id negative", [](json& j) { j["landmarks"][2]["marker"]["id"] = -1; },
               "landmarks[2].marker.id: must be a marker id in 0..586 of DICT_APRILTAG_36h11, got -1"},
        BadDoc{"marker id fractional", [](json& j) { j["landmarks"][2]["marker"]["id"] = 1.5; },
               "landmarks[2].marker.id: must be an integer, got 1.5"},
        BadDoc{"marker missing id", [](json& j) { j["landmarks"][0]["marker"].erase("id"); },
               "landmarks[0].marker.id: missing"},
        BadDoc{"landmark extra", [](json& j) { j["landmarks"][1]["extra"] = json::array(); },
               "landmarks[1].extra: must be an object, got array"}));

class ObservationsBadInput : public ::testing::TestWithParam<BadDoc> {};

TEST_P(ObservationsBadInput, NamesTheKeyPath) {
  json j = parseJsonFile(kData / "observations_frames.json");
  j["cameras"] = parseJsonFile(kData / "observations_example.json")["cameras"];
  GetParam().edit(j);
  EXPECT_THAT(errorOf([&] { observationsFromJson(j); }), ::testing::StartsWith(GetParam().expected))
      << GetParam().what;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ObservationsBadInput,
    ::testing::Values(
        BadDoc{"neither cameras nor frames",
               [](json& j) {
                 j.erase("cameras");
                 j.erase("frames");
               },
               "top level: needs 'cameras' or 'frames'"},
        BadDoc{"pixel as a string", [](json& j) { j["cameras"]["left"]["L1"][1] = "455.0"; },
               "cameras.left.L1[1]: must be a number, got string"},
        BadDoc{"pixel of 3", [](json& j) { j["cameras"]["right"]["L1"] = {1.0, 2.0, 3.0}; },
               "cameras.right.L1: must be an array of 2 numbers, got 3 values"},
        BadDoc{"pixel NaN", [](json& j) { j["frames"]["12"]["left"]["L1"][0] = kNan; },
               "frames.12.left.L1[0]: must be a finite number, got nan"},
        BadDoc{"camera not an object", [](json& j) { j["cameras"]["left"] = {812.3, 455.0}; },
               "cameras.left: must be an object, got array"},
        BadDoc{"negative frame", [](json& j) { j["frames"]["-1"] = json::object(); },
               "frames: key '-1' is not a frame index (a non-negative integer)"},
        BadDoc{"frame not a number", [](json& j) { j["frames"]["first"] = json::object(); },
               "frames: key 'first' is not a frame index"},
        BadDoc{"same frame twice", [](json& j) { j["frames"]["012"] = json::object(); },
               "frames: frame 12 appears twice (key '12')"},
        BadDoc{"unknown key", [](json& j) { j["frame"] = json::object(); }, "top level: unknown key 'frame'"},
        BadDoc{"wrong format", [](json& j) { j["format"] = "fslab.observation.v1"; },
               "format: expected 'fslab.observations.v1', got 'fslab.observation.v1'"}));

TEST(Landmarks, OneMarkerIdInTwoDictionariesIsTwoMarkers) {
  json j = parseJsonFile(kData / "landmarks_example.json");
  j["landmarks"][2]["marker"]["id"] = 3;  // DICT_APRILTAG_36h11 id 3 beside DICT_4X4_50 id 3
  EXPECT_EQ(landmarksFromJson(j).landmarks[2].marker->id, 3);
}

TEST(LandmarksFile, BadFilesNameTheFileAndKeyPath) {
  const fs::path bad = kData / "bad";
  EXPECT_EQ(errorOf([&] { readLandmarks(bad / "landmarks_duplicate_id.json"); }),
            (bad / "landmarks_duplicate_id.json").string() + ": landmarks[2].id: duplicate landmark id 'L1'");
  EXPECT_THAT(errorOf([&] { readLandmarks(bad / "landmarks_bad_dictionary.json"); }),
              ::testing::StartsWith((bad / "landmarks_bad_dictionary.json").string() +
                                    ": landmarks[0].marker.dictionary: unknown ArUco dictionary 'DICT_4x4_50'"));
  EXPECT_EQ(errorOf([&] { readObservations(bad / "observations_bad_pixel.json"); }),
            (bad / "observations_bad_pixel.json").string() +
                ": frames.7.left.L1[1]: must be a number, got string");
}

TEST(ObservationsFile, ReadsTheExamples) {
  const Observations single = readObservations(kData / "observations_example.json");
  EXPECT_TRUE(single.frames.empty());
  ASSERT_EQ(single.cameras.size(), 2u);
  EXPECT_EQ(single.cameras.at("left").at("L1"), Eigen::Vector2d(812.3, 455.0));
  EXPECT_EQ(single.cameras.at("right").at("L1"), Eigen::Vector2d(790.1, 452.8));

  const Observations rec = readObservations(kData / "observations_frames.json");
  EXPECT_TRUE(rec.cameras.empty());
  ASSERT_EQ(rec.frames.size(), 2u);
  EXPECT_EQ(rec.frames.at(0).at("left").size(), 2u);
  EXPECT_EQ(rec.frames.at(0).at("left").at("L2"), Eigen::Vector2d(640.0, 900.5));
  EXPECT_EQ(rec.frames.at(12).at("left").at("L1"), Eigen::Vector2d(813.0, 455.9));
  EXPECT_TRUE(rec.frames.at(12).at("right").empty());  // a camera that sees none
  EXPECT_EQ(rec.extra, (json{{"picked_by", "hand"}}));
}

TEST(LandmarksFile, RoundTrip) {
  Landmarks lms;
  for (int i = 0; i < 4; ++i) {
    Landmark lm;
    lm.id = "marker " + std::to_string(i);
    lm.position = Eigen::Vector3d(0.1 * i - 1.0 / 3.0, 1e-7 * i, 2.0 / 7.0 + i);
    if (i % 2 == 0) lm.marker = Marker{"aruco", i == 0 ? "DICT_6X6_250" : "DICT_ARUCO_ORIGINAL", 17 * i};
    if (i == 1) lm.extra = {{"surveyed", "total station"}, {"sigma_m", 0.002}};
    lms.landmarks.push_back(lm);
  }
  lms.extra = {{"site", "hall"}};
  const fs::path file = scratchDir() / "landmarks.json";
  writeLandmarks(file, lms);
  const Landmarks back = readLandmarks(file);
  ASSERT_EQ(back.landmarks.size(), lms.landmarks.size());
  for (std::size_t i = 0; i < lms.landmarks.size(); ++i) {
    const Landmark& a = lms.landmarks[i];
    const Landmark& b = back.landmarks[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.position, b.position);  // exact
    ASSERT_EQ(a.marker.has_value(), b.marker.has_value());
    if (a.marker) {
      EXPECT_EQ(a.marker->type, b.marker->type);
      EXPECT_EQ(a.marker->dictionary, b.marker->dictionary);
      EXPECT_EQ(a.marker->id, b.marker->id);
    }
    EXPECT_EQ(a.extra, b.extra);
  }
  EXPECT_EQ(back.extra, lms.extra);
  EXPECT_EQ(landmarksToJson(back), landmarksToJson(lms));
  // The example itself survives a rewrite unchanged.
  const json example = parseJsonFile(kData / "landmarks_example.json");
  EXPECT_EQ(landmarksToJson(landmarksFromJson(example)), example);
}

TEST(ObservationsFile, RoundTrip) {
  Observations obs;
  obs.cameras["left"]["L1"] = Eigen::Vector2d(812.3, 1.0 / 3.0);
  obs.cameras["right"]["L1"] = Eigen::Vector2d(790.1, 452.8);
  obs.cameras["right"]["L2"] = Eigen::Vector2d(-0.5, 1535.5);
  obs.frames[0]["left"]["L1"] = Eigen::Vector2d(1.0 / 7.0, 2.0);
  obs.frames[1234567]["right"]["L9"] = Eigen::Vector2d(3.25, 1e-9);
  obs.frames[3]["left"];  // empty camera
  obs.extra = {{"tool", "fslab-gui"}};
  const fs::path file = scratchDir() / "observations.json";
  writeObservations(file, obs);
  const Observations back = readObservations(file);
  EXPECT_EQ(back.cameras, obs.cameras);
  EXPECT_EQ(back.frames, obs.frames);
  EXPECT_EQ(back.extra, obs.extra);
  // An empty set is written as an empty `cameras` object and reads back.
  writeObservations(file, Observations{});
  const Observations empty = readObservations(file);
  EXPECT_TRUE(empty.cameras.empty());
  EXPECT_TRUE(empty.frames.empty());
  for (const char* name : {"observations_example.json", "observations_frames.json"}) {
    const json example = parseJsonFile(kData / name);
    EXPECT_EQ(observationsToJson(observationsFromJson(example)), example) << name;
  }
}

}  // namespace
}  // namespace fslab
