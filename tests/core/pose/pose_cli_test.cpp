// fslab-cli pose on a rendered builtinScene("floor") written as `fslab-cli synth` writes
// it (writeRenderedScene): the refined rig matches the true poses and the report gives
// each camera's fit; bad input exits 2 and writes nothing; a rig whose left-right
// relation is off (issue 12) exits 2 naming the camera, in pose and in floor.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "core/io/json_reader.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/util/sha256.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180.0;

// Runs `fslab-cli SUBCOMMAND ARGS`; its stderr into `err` when given.
int runCli(const std::string& subcommand, const std::string& args, std::string* err = nullptr) {
  const fs::path err_path = fs::path(FSLAB_BINARY_DIR) / "test-output" / "pose_cli" / "stderr.txt";
  const std::string cmd = std::string(FSLAB_CLI) + " " + subcommand + " " + args + " 2>" +
                          (err ? err_path.string() : std::string("/dev/null"));
  const int status = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(err_path);
    err->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run(const std::string& args, std::string* err = nullptr) { return runCli("pose", args, err); }

class PoseCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(FSLAB_BINARY_DIR) / "test-output" / "pose_cli");
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const Scene scene = builtinScene("floor");
    const RenderedScene rendered = renderScene(scene);
    writeRenderedScene(*dir_, scene, rendered);
    truth_ = new Rig(readRig(*dir_ / "rig.json"));
    // The start: the whole rig 10 cm and 5 degrees off, written beside the masks.
    Rig start = *truth_;
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d(0.3, 1, -0.4).normalized()));
    const Eigen::Vector3d pivot = start.cameras[0].pose->position;
    for (RigCamera& cam : start.cameras) {
      cam.pose->orientation = turn * cam.pose->orientation;
      cam.pose->position = turn * (cam.pose->position - pivot) + pivot + Eigen::Vector3d(0.05, 0.06, -0.06);
    }
    writeRig(*dir_ / "start.json", start);
  }
  static void TearDownTestSuite() {
    delete truth_;
    delete dir_;
  }

  static std::string p(const std::string& name) { return (*dir_ / name).string(); }

  void expectNearTruth(const Rig& rig) const {
    for (size_t c = 0; c < truth_->cameras.size(); ++c) {
      SCOPED_TRACE(truth_->cameras[c].name);
      EXPECT_LT((rig.cameras[c].pose->position - truth_->cameras[c].pose->position).norm(), 0.005);
      EXPECT_LT(rig.cameras[c].pose->orientation.angularDistance(truth_->cameras[c].pose->orientation) / kDeg,
                0.1);
    }
  }

  static fs::path* dir_;
  static Rig* truth_;
};

fs::path* PoseCliTest::dir_ = nullptr;
Rig* PoseCliTest::truth_ = nullptr;

TEST_F(PoseCliTest, FromImages) {
  for (const char* mode : {"", " --joint", " --independent"}) {
    SCOPED_TRACE(mode);
    fs::remove(p("out.json"));
    ASSERT_EQ(run("--rig " + p("start.json") + " --landmarks " + p("landmarks.json") + " --left " +
                  p("left.png") + " --right " + p("right.png") + mode + " --out " + p("out.json") +
                  " --report " + p("report.json")),
              0);
    expectNearTruth(readRig(p("out.json")));
    const nlohmann::json report = parseJsonFile(p("report.json"));
    EXPECT_EQ(report["subcommand"], "pose");
    EXPECT_FALSE(report["software"]["version"].get<std::string>().empty());
    bool saw_left = false;
    for (const auto& input : report["inputs"]) {
      EXPECT_EQ(input["sha256"].get<std::string>(), sha256File(input["path"].get<std::string>()));
      saw_left = saw_left || input["role"] == "left";
    }
    EXPECT_TRUE(saw_left);
    EXPECT_EQ(report["parameters"]["pose"]["joint"].get<bool>(), std::string(mode) != " --independent");
    EXPECT_DOUBLE_EQ(report["parameters"]["pose"]["max_rms_px"].get<double>(), 3.0);
    ASSERT_EQ(report["results"]["cameras"].size(), 2u);
    for (const auto& fit : report["results"]["cameras"]) {
      EXPECT_GE(fit["inliers"].get<int>(), 8);
      EXPECT_LE(fit["inliers"].get<int>(), fit["observations"].get<int>());
      EXPECT_LT(fit["rms_all_px"].get<double>(), 1.0);  // the detector's 0.2 px, and the fit
      EXPECT_LE(fit["rms_px"].get<double>(), fit["rms_all_px"].get<double>() + 1e-12);
    }
    ASSERT_EQ(report["results"]["relation_changes"].size(), 1u);
    EXPECT_EQ(report["results"]["relation_changes"][0]["applied"].get<bool>(), std::string(mode) == " --independent");
    EXPECT_TRUE(report["warnings"].is_array());
    EXPECT_GE(report["results"]["residuals"].size(), 16u);
    for (const auto& r : report["results"]["residuals"]) {
      if (!r["outlier"].get<bool>()) {
        EXPECT_LT(r["norm_px"].get<double>(), 3.0);
      }
    }
    EXPECT_TRUE(report["timings_ms"].contains("detect_and_refine"));
    EXPECT_TRUE(report["poses"].contains("left"));
  }
}

TEST_F(PoseCliTest, FromObservations) {
  fs::remove(p("out.json"));
  ASSERT_EQ(run("--rig " + p("start.json") + " --landmarks " + p("landmarks.json") +
                " --observations " + p("observations.json") + " --out " + p("out.json")),
            0);
  expectNearTruth(readRig(p("out.json")));
}

// Each camera of the rig file moved 5 cm and 3 degrees on its own (issue 12): joint pose
// and floor exit 2 for every perturbation tried, naming the camera with its inliers and
// rms and what to do; nothing is written. --independent solves it.
TEST_F(PoseCliTest, DriftedRigExitsTwoNamingTheCamera) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    Rig rig = *truth_;
    for (RigCamera& cam : rig.cameras) {
      const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      cam.pose->orientation = Eigen::Quaterniond(Eigen::AngleAxisd(3 * kDeg, axis)) * cam.pose->orientation;
      cam.pose->position += 0.05 * dir;
    }
    writeRig(p("drifted.json"), rig);
    fs::remove(p("out.json"));
    fs::remove(p("report.json"));
    const std::string inputs = "--rig " + p("drifted.json") + " --landmarks " + p("landmarks.json") +
                               " --observations " + p("observations.json");
    std::string err;
    EXPECT_EQ(run(inputs + " --out " + p("out.json") + " --report " + p("report.json"), &err), 2);
    EXPECT_NE(err.find("error: rig (joint): rejected: camera '"), std::string::npos) << err;
    EXPECT_NE(err.find("observations as inliers"), std::string::npos) << err;
    EXPECT_NE(err.find("recalibrate the rig, or solve each camera on its own (independent mode, --independent)"),
              std::string::npos)
        << err;
    // The per-camera lines come first: inliers and both rms of each camera.
    EXPECT_NE(err.find("pose: left: "), std::string::npos) << err;
    EXPECT_NE(err.find("pose: right: "), std::string::npos) << err;
    EXPECT_NE(err.find(" px over all"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(p("out.json")));
    EXPECT_FALSE(fs::exists(p("report.json")));

    EXPECT_EQ(runCli("floor", inputs + " --left " + p("left.png") + " --right " + p("right.png") + " --out " +
                                  p("heights.csv"), &err),
              2);
    EXPECT_NE(err.find("error: rig (joint): rejected: camera '"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(p("heights.csv")));

    ASSERT_EQ(run(inputs + " --independent --out " + p("out.json") + " --report " + p("report.json"), &err), 0)
        << err;
    expectNearTruth(readRig(p("out.json")));
    // The relation the rig file gave is far from what the solves found: a warning.
    const nlohmann::json report = parseJsonFile(p("report.json"));
    ASSERT_GE(report["warnings"].size(), 1u);
    EXPECT_EQ(report["warnings"][0]["code"], "relation_changed");
    EXPECT_NE(err.find("pose: warning relation_changed: "), std::string::npos) << err;
  }
}

TEST_F(PoseCliTest, BadInputExitsTwoAndWritesNothing) {
  fs::remove(p("bad.json"));
  const std::string base = "--rig " + p("start.json") + " --out " + p("bad.json");
  // Missing landmarks file.
  EXPECT_EQ(run(base + " --landmarks " + p("nope.json") + " --observations " + p("observations.json")), 2);
  // Both observations and images.
  EXPECT_EQ(run(base + " --landmarks " + p("landmarks.json") + " --observations " +
                p("observations.json") + " --left " + p("left.png") + " --right " + p("right.png")),
            2);
  // Neither.
  EXPECT_EQ(run(base + " --landmarks " + p("landmarks.json")), 2);
  // Three observations per camera: too few.
  Observations obs = readObservations(p("observations.json"));
  for (auto& [camera, by_id] : obs.cameras)
    while (by_id.size() > 3) by_id.erase(by_id.begin());
  writeObservations(p("three.json"), obs);
  EXPECT_EQ(run(base + " --landmarks " + p("landmarks.json") + " --observations " + p("three.json")), 2);
  // Not an image.
  EXPECT_EQ(run(base + " --landmarks " + p("landmarks.json") + " --left " + p("landmarks.json") +
                " --right " + p("right.png")),
            2);
  EXPECT_FALSE(fs::exists(p("bad.json")));
}

}  // namespace
}  // namespace fslab
