// `fslab-cli synth` end to end: the built program writes a folder that the core's own
// readers (core/io) load back; bad scenes exit with code 2.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/io/json_reader.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/synth/scene.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code;
  std::string err;
};

CliRun runCli(const std::string& args) {
  const fs::path err = fs::temp_directory_path() / ("synth_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(FSLAB_CLI) + " " + args + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(err);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

class SynthCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("synth_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SynthCli, FloorSceneFolderReadsBackThroughCoreIo) {
  const CliRun run = runCli("synth --scene floor --out " + (dir_ / "floor").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const fs::path d = dir_ / "floor";
  const Rig rig = readRig(d / "rig.json");  // loads and checks the masks
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_EQ(rig.left().width, 1536);
  ASSERT_TRUE(rig.left().pose.has_value());
  EXPECT_NEAR(rig.left().pose->position.x(), -0.243, 1e-12);
  EXPECT_EQ(rig.left().mask_path, "left-mask.png");
  EXPECT_EQ(rig.right().mask.rows, 1536);
  for (const char* name : {"left.png", "right.png"}) {
    const cv::Mat img = cv::imread((d / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty()) << name;
    EXPECT_EQ(img.type(), CV_8UC1);
    EXPECT_EQ(img.cols, 1536);
    EXPECT_EQ(img.rows, 1536);
  }
  const Landmarks lm = readLandmarks(d / "landmarks.json");
  const Observations obs = readObservations(d / "observations.json");
  EXPECT_EQ(lm.landmarks.size(), builtinScene("floor").markers.size());
  ASSERT_TRUE(obs.cameras.count("left"));
  EXPECT_GE(obs.cameras.at("left").size(), 10u);
  for (const auto& [id, px] : obs.cameras.at("right")) {
    EXPECT_NE(lm.find(id), nullptr) << id;
    EXPECT_GE(px.x(), -0.5);
    EXPECT_LT(px.x(), 1535.5);
  }
  const Scene back = sceneFromJson(parseJsonFile(d / "scene.json"));
  EXPECT_EQ(sceneToJson(back), sceneToJson(builtinScene("floor")));
  const nlohmann::json truth = parseJsonFile(d / "truth.json");
  EXPECT_EQ(truth["height_grid"]["cols"], 80);
  EXPECT_EQ(truth["objects"].size(), 5u);
  // Nothing but the documented files.
  int files = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    ++files;
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 9);
}

TEST_F(SynthCli, SceneFileIsRendered) {
  Scene s = builtinScene("road-background");
  for (RigCamera& c : s.rig.cameras) {  // small, so that the test stays quick
    c.width = c.height = 240;
    c.model.fx = c.model.fy = c.model.fx / 4;
    c.model.cx = c.model.cy = 119.5;
  }
  fs::create_directories(dir_);
  std::ofstream(dir_ / "scene.json") << sceneToJson(s).dump(2);
  const CliRun run = runCli("synth --scene " + (dir_ / "scene.json").string() + " --out " +
                         (dir_ / "out").string() + " --supersample 1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const cv::Mat img = cv::imread((dir_ / "out" / "right.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(img.cols, 240);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "left-mask.png"));
}

TEST_F(SynthCli, UnknownSceneOrBadFileExitsWith2) {
  CliRun run = runCli("synth --scene flor --out " + (dir_ / "x").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown scene 'flor'"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "x"));

  fs::create_directories(dir_);
  nlohmann::json j = sceneToJson(builtinScene("floor"));
  j["ramps"][0]["slope"] = 1;
  std::ofstream(dir_ / "bad.json") << j.dump(2);
  run = runCli("synth --scene " + (dir_ / "bad.json").string() + " --out " + (dir_ / "y").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("bad.json: ramps[0]: unknown key 'slope'"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "y"));

  // A huge image: refused by its key before any memory is spent (was exit 1
  // "Insufficient memory" naming nothing).
  j = sceneToJson(builtinScene("floor"));
  j["rig"]["cameras"][0]["image_size"] = {100000, 100000};
  std::ofstream(dir_ / "huge.json") << j.dump(2);
  run = runCli("synth --scene " + (dir_ / "huge.json").string() + " --out " + (dir_ / "h").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "error: " + (dir_ / "huge.json").string() +
                         ": rig.cameras[0].image_size: 100000x100000 px: more than the limit of 32768 px a side\n");
  EXPECT_FALSE(fs::exists(dir_ / "h"));

  std::ofstream(dir_ / "broken.json") << "{\"format\": ";
  run = runCli("synth --scene " + (dir_ / "broken.json").string() + " --out " + (dir_ / "z").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("broken.json"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace fslab
