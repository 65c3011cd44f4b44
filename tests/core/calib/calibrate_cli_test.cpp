// `fslab-cli calibrate` end to end: OpenCV's fisheye point files in, a rig (world = left
// camera) and a report with the rms as OpenCV returns it and per-view errors out; images
// with --board; bad input exits 2 and writes nothing.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/rig.h"
#include "core/util/atomic_file.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;

#ifdef FSLAB_CLI
const fs::path kData = fs::path(FSLAB_TEST_DATA_DIR) / "calib";
const std::string kJy = (kData / "opencv_fisheye_calib3_stereo_from_JY").string();

fs::path tmpDir() {
  const fs::path d = fs::path(FSLAB_BINARY_DIR) / "tmp" / "calibrate_cli_test";
  fs::create_directories(d);
  return d;
}

int run(const std::string& args) {
  const int rc = std::system((std::string(FSLAB_CLI) + " " + args + " 2>/dev/null").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(CalibrateCli, StereoFromPointFiles) {
  const fs::path rig_path = tmpDir() / "jy_rig.json", report_path = tmpDir() / "jy_report.json";
  ASSERT_EQ(run("calibrate --model kannala_brandt --points-left " + kJy + "/left.xml --points-right " + kJy +
                "/right.xml --object-points " + kJy + "/object.xml --image-size 1280x800 --out " +
                rig_path.string() + " --report " + report_path.string()),
            0);
  const Rig rig = readRig(rig_path);
  ASSERT_EQ(rig.cameras.size(), 2u);
  // cv::fisheye::stereoCalibrate's K1, K2 (expected_values.yaml) and the left camera as world.
  EXPECT_NEAR(rig.left().model.fx, 561.195925927249, 1e-3);
  EXPECT_NEAR(rig.right().model.cx, 678.971652040359, 1e-3);
  EXPECT_NEAR(rig.left().pose->position.norm(), 0.0, 1e-15);
  EXPECT_NEAR(rig.right().pose->position.x(), 0.0994, 1e-3);
  const nlohmann::json rep = nlohmann::json::parse(readFile(report_path));
  EXPECT_EQ(rep["subcommand"], "calibrate");
  EXPECT_EQ(rep["inputs"].size(), 3u);
  EXPECT_NEAR(rep["results"]["rms_px"].get<double>(), 0.3271361330321668, 1e-6);  // OpenCV 4.6's return
  // Each camera's rms is its stereo-refined model's; its own fit's is labelled so.
  const nlohmann::json& left = rep["results"]["cameras"][0];
  EXPECT_NEAR(left["single_camera"]["rms_px"].get<double>(), 0.263782587133546, 1e-7);
  EXPECT_GT(left["rms_px"].get<double>(), left["single_camera"]["rms_px"].get<double>());
  EXPECT_NEAR(left["single_camera"]["model"]["fx"].get<double>(), 558.478087865323, 1e-3);  // calibrate's K
  EXPECT_NEAR(left["model"]["fx"].get<double>(), 561.195925927249, 1e-3);                   // stereoCalibrate's K1
  EXPECT_EQ(left["uncertainty"]["at_angles"][0]["theta_deg"], 0.0);
  EXPECT_GT(left["uncertainty"]["at_angles"][0]["sigma_px"].get<double>(), 0.0);
  EXPECT_EQ(left["uncertainty"]["grid"]["sigma_px"].size(), 40u);  // 800 rows / 20 px
  EXPECT_GT(left["cross_validation"]["even_on_odd_rms_px"].get<double>(), 0.2);
  EXPECT_TRUE(rep["results"]["stereo"]["outlier_pairs"].empty());  // OpenCV's test views are synchronised
  EXPECT_EQ(rep["results"]["stereo"]["intrinsics_refined"], true);  // so the stereo solve refines K1, K2
  EXPECT_EQ(rep["results"]["views"].size(), 68u);
  EXPECT_EQ(rep["results"]["views"][0]["residuals_px"].size(), 48u);
  EXPECT_TRUE(rep["results"]["dropped_views"].empty());
  EXPECT_TRUE(rep["poses"].contains("right"));
}

// The 46 ROS pairs (stored corners): stereo outlier pairs are split off, so by default each
// camera keeps its own fit (docs/calibration.md, step 8) and the report says so;
// --refine-stereo-intrinsics refines them anyway, and they move off the own fit.
TEST(CalibrateCli, StereoIntrinsicsKeptUnlessAskedToRefine) {
  const std::string c = (kData / "ros_fisheye_corners").string();
  const std::string args = "calibrate --model kannala_brandt --points-left " + c + "/left.yaml --points-right " + c +
                           "/right.yaml --object-points " + c + "/object.yaml --image-size 800x503 --out ";
  nlohmann::json kept, refined;
  for (const bool refine : {false, true}) {
    const fs::path rig = tmpDir() / (refine ? "ros_refined.json" : "ros_kept.json");
    const fs::path rep = tmpDir() / (refine ? "ros_refined_report.json" : "ros_kept_report.json");
    ASSERT_EQ(run(args + rig.string() + " --report " + rep.string() + (refine ? " --refine-stereo-intrinsics" : "")), 0);
    (refine ? refined : kept) = nlohmann::json::parse(readFile(rep));
  }
  EXPECT_EQ(kept["results"]["stereo"]["intrinsics_refined"], false);
  EXPECT_EQ(refined["results"]["stereo"]["intrinsics_refined"], true);
  EXPECT_FALSE(kept["results"]["stereo"]["outlier_pairs"].empty());
  const nlohmann::json& k = kept["results"]["cameras"][0];
  const nlohmann::json& r = refined["results"]["cameras"][0];
  EXPECT_NEAR(k["model"]["cy"].get<double>(), k["single_camera"]["model"]["cy"].get<double>(), 1e-9);
  // Measured: the joint solve moves the left cy by 0.63 px.
  EXPECT_GT(std::abs(r["model"]["cy"].get<double>() - r["single_camera"]["model"]["cy"].get<double>()), 0.3);
}

TEST(CalibrateCli, MonoFromImages) {
  const std::string ros = (kData / "ros_image_pipeline_pr439_fisheye_stereo").string();
  const fs::path rig_path = tmpDir() / "ros_rig.json", report_path = tmpDir() / "ros_report.json";
  ASSERT_EQ(run("calibrate --model eucm --images-left '" + ros + "/left-00*.png' --board checkerboard:8x6:0.039 "
                "--out " + rig_path.string() + " --report " + report_path.string()),
            0);
  const Rig rig = readRig(rig_path);
  ASSERT_EQ(rig.cameras.size(), 1u);
  EXPECT_EQ(rig.cameras[0].model.type, ModelType::kEucm);
  EXPECT_NEAR(rig.cameras[0].model.fx, 290.7, 3.0);  // eucm fx is close to the ROS (kannala_brandt) one
  const nlohmann::json rep = nlohmann::json::parse(readFile(report_path));
  EXPECT_GE(rep["results"]["detection"]["left"]["found"].get<int>(), 12);
  EXPECT_GT(rep["results"]["rms_px"].get<double>(), 0.1);
}

// One camera given as the right one: the rig's camera, the report's camera and its inputs
// are "right", not "left".
TEST(CalibrateCli, RightCameraAloneIsNamedRight) {
  const fs::path rig_path = tmpDir() / "jy_right_rig.json", report_path = tmpDir() / "jy_right_report.json";
  ASSERT_EQ(run("calibrate --model kannala_brandt --points-right " + kJy + "/right.xml --object-points " + kJy +
                "/object.xml --image-size 1280x800 --out " + rig_path.string() + " --report " + report_path.string()),
            0);
  const Rig rig = readRig(rig_path);
  ASSERT_EQ(rig.cameras.size(), 1u);
  EXPECT_EQ(rig.cameras[0].name, "right");
  EXPECT_NEAR(rig.cameras[0].model.cx, 678.97, 3.0);  // the right camera's (stereoCalibrate's K2: 678.97)
  const nlohmann::json rep = nlohmann::json::parse(readFile(report_path));
  EXPECT_EQ(rep["results"]["cameras"][0]["name"], "right");
  EXPECT_EQ(rep["results"]["views"][0]["camera"], "right");
  EXPECT_EQ(rep["inputs"][0]["role"], "points_right");
  EXPECT_TRUE(rep["poses"].contains("right"));

  const std::string ros = (kData / "ros_image_pipeline_pr439_fisheye_stereo").string();
  ASSERT_EQ(run("calibrate --model equidistant --images-right '" + ros + "/right-00[0-2]*.png' --board "
                "checkerboard:8x6:0.039 --out " + rig_path.string() + " --report " + report_path.string()),
            0);
  EXPECT_EQ(readRig(rig_path).cameras[0].name, "right");
  const nlohmann::json rep_images = nlohmann::json::parse(readFile(report_path));
  EXPECT_TRUE(rep_images["results"]["detection"].contains("right"));
  EXPECT_FALSE(rep_images["results"]["detection"].contains("left"));
  EXPECT_EQ(rep_images["inputs"][0]["role"], "right");
}

TEST(CalibrateCli, BadInputExits2AndWritesNothing) {
  const fs::path out = tmpDir() / "never.json";
  fs::remove(out);
  const std::string pts = "--points-left " + kJy + "/left.xml --object-points " + kJy + "/object.xml ";
  EXPECT_EQ(run("calibrate --model kannala_brandt " + pts + "--image-size 1280 --out " + out.string()), 2);
  EXPECT_EQ(run("calibrate --model fancy " + pts + "--image-size 1280x800 --out " + out.string()), 2);
  EXPECT_EQ(run("calibrate --model ocam " + pts + "--image-size 1280x800 --out " + out.string()), 2);
  EXPECT_EQ(run("calibrate --model kannala_brandt --points-left " + kJy + "/left.xml --object-points " + kJy +
                "/missing.xml --image-size 1280x800 --out " + out.string()),
            2);
  EXPECT_EQ(run("calibrate --model kannala_brandt --images-left '/nonexistent/*.png' --board checkerboard:8x6:0.03 "
                "--out " + out.string()),
            2);
  EXPECT_FALSE(fs::exists(out));
}
#endif

}  // namespace
}  // namespace fslab
