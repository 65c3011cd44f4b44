// The calibration task (core/tasks/calibration.h): OpenCV's fisheye stereo test data
// (calib3d's point files; cv::fisheye::stereoCalibrate's values in expected_values.yaml),
// one camera given as the right one, the board detected in the ROS fisheye images, a
// board found nowhere, and `fslab-cli calibrate` writing the rig and results the task
// computes.
#include "core/tasks/calibration.h"

#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/calib/report.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(FSLAB_TEST_DATA_DIR) / "calib";
const fs::path kJy = kData / "opencv_fisheye_calib3_stereo_from_JY";

CalibOptions kannalaBrandt() {
  CalibOptions o;
  o.model = ModelType::kKannalaBrandt;
  o.check();
  return o;
}

TEST(Calibration, StereoFromPointFiles) {
  const CalibrationPoints points =
      loadCalibrationPoints(kJy / "left.xml", kJy / "right.xml", kJy / "object.xml", {1280, 800});
  ASSERT_EQ(points.data.num_cameras, 2);
  const CalibrationSolve s = solveCalibration(points.data, kannalaBrandt());
  // cv::fisheye::stereoCalibrate's K1, K2 and its returned rms (OpenCV 4.6).
  EXPECT_NEAR(s.rig.left().model.fx, 561.195925927249, 1e-3);
  EXPECT_NEAR(s.rig.right().model.cx, 678.971652040359, 1e-3);
  EXPECT_NEAR(s.result.stereo_rms_px, 0.3271361330321668, 1e-6);
  EXPECT_NEAR(s.rig.right().pose->position.x(), 0.0994, 1e-3);
  EXPECT_FALSE(s.options.progress);

  Report report = calibrationPointsReport(points, s.options);
  addCalibrationResults(&report, points.data, nullptr, "read", points.elapsed_ms, s);
  const nlohmann::json& doc = report.doc();
  ASSERT_EQ(doc["inputs"].size(), 3u);
  EXPECT_EQ(doc["inputs"][0]["role"], "points_left");
  EXPECT_EQ(doc["inputs"][1]["role"], "points_right");
  EXPECT_EQ(doc["inputs"][2]["role"], "object_points");
  EXPECT_EQ(doc["parameters"]["image_size"], nlohmann::json({1280, 800}));
  EXPECT_TRUE(doc["timings_ms"].contains("read"));
  EXPECT_TRUE(doc["timings_ms"].contains("calibrate"));
  EXPECT_NEAR(doc["results"]["rms_px"].get<double>(), 0.3271361330321668, 1e-6);
  EXPECT_EQ(doc["results"]["views"].size(), 68u);
}

// One camera given by its right-hand file alone is the right camera, in the rig and in
// the report's roles.
TEST(Calibration, RightCameraAloneIsNamedRight) {
  const CalibrationPoints points =
      loadCalibrationPoints(kJy / "right.xml", "", kJy / "object.xml", {1280, 800}, "right");
  ASSERT_EQ(points.data.num_cameras, 1);
  const CalibrationSolve s = solveCalibration(points.data, kannalaBrandt());
  ASSERT_EQ(s.rig.cameras.size(), 1u);
  EXPECT_EQ(s.rig.cameras[0].name, "right");
  EXPECT_NEAR(s.rig.cameras[0].model.cx, 678.97, 3.0);
  Report report = calibrationPointsReport(points, s.options);
  ASSERT_EQ(report.doc()["inputs"].size(), 2u);
  EXPECT_EQ(report.doc()["inputs"][0]["role"], "points_right");
}

// Three of the ROS fisheye pairs' right images (8x6 inner corners, 39 mm squares).
TEST(Calibration, DetectsTheBoardInTheRosImages) {
  const fs::path ros = kData / "ros_image_pipeline_pr439_fisheye_stereo";
  const std::vector<fs::path> right{ros / "right-0002.png", ros / "right-0005.png", ros / "right-0008.png"};
  const BoardSpec board = BoardSpec::parse("checkerboard:8x6:0.039");
  int calls = 0;
  const CalibrationDetection d = detectCalibration(right, {}, board, [&](int, int total) {
    ++calls;
    EXPECT_EQ(total, 3);
  }, "right");
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(d.data.camera_names[0], "right");
  int found = 0;
  for (const auto& im : d.report.cameras[0]) found += im.found;
  EXPECT_EQ(found, 3);
  for (const auto& im : d.report.cameras[0])
    if (im.found) {
      EXPECT_EQ(im.corners, 48);
    }
  EXPECT_NO_THROW(requireBoardInEveryCamera(d));
  Report report = calibrationImagesReport(d.left, d.right, d.data.camera_names[0], board, kannalaBrandt());
  ASSERT_EQ(report.doc()["inputs"].size(), 3u);
  EXPECT_EQ(report.doc()["inputs"][2]["role"], "right");
  EXPECT_EQ(report.doc()["parameters"], calibParametersJson(kannalaBrandt(), &board));

  // The same images where the board is not: named, with the images' reasons.
  CalibrationDetection none = d;
  for (auto& im : none.report.cameras[0]) {
    im.found = false;
    im.reason = "no corners";
  }
  try {
    requireBoardInEveryCamera(none);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not found in any left image (right-0002.png: no corners;"),
              std::string::npos)
        << e.what();
  }
}

// `fslab-cli calibrate` on the point files writes the rig and the results the task gives.
TEST(Calibration, CliWritesTheTaskResult) {
  const fs::path dir = fs::temp_directory_path() / ("fslab_calibration_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cmd = std::string(FSLAB_CLI) + " calibrate --model kannala_brandt --points-left " +
                          (kJy / "left.xml").string() + " --points-right " + (kJy / "right.xml").string() +
                          " --object-points " + (kJy / "object.xml").string() + " --image-size 1280x800 --out " +
                          (dir / "cli-rig.json").string() + " --report " + (dir / "cli-report.json").string() +
                          " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const CalibrationPoints points =
      loadCalibrationPoints(kJy / "left.xml", kJy / "right.xml", kJy / "object.xml", {1280, 800});
  const CalibrationSolve s = solveCalibration(points.data, kannalaBrandt());
  writeRig(dir / "task-rig.json", s.rig);
  EXPECT_EQ(readFile(dir / "task-rig.json"), readFile(dir / "cli-rig.json"));
  Report report = calibrationPointsReport(points, s.options);
  addCalibrationResults(&report, points.data, nullptr, "read", points.elapsed_ms, s);
  const nlohmann::json cli = nlohmann::json::parse(readFile(dir / "cli-report.json"));
  EXPECT_EQ(cli["results"], report.doc()["results"]);
  EXPECT_EQ(cli["parameters"], report.doc()["parameters"]);
  EXPECT_EQ(cli["inputs"], report.doc()["inputs"]);
  EXPECT_EQ(cli["poses"], report.doc()["poses"]);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fslab
