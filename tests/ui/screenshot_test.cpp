// Screenshot tests (F3D's habit): the real `fslab` binary renders its main views at a
// fixed size and the pictures are compared with stored baselines under a tolerance, so a
// layout, overlay, colour map or 3D change that nobody looked at shows up. When a picture
// differs, the actual image and a difference image are saved beside the test's output
// (test-output/screenshots/) for a person to open; after an intended change, run with
// FSLAB_UPDATE_BASELINES=1 to store the new baselines (then look at them before commit).
//
// Tolerance: the status bar's stage timings change from run to run, and text antialiasing
// may differ by a level; a picture passes when at most 0.5 % of its pixels differ by more
// than 48 grey levels in any channel and the mean difference is below 2 levels.
#include <cstdlib>
#include <filesystem>

#include <QProcess>
#include <QProcessEnvironment>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace {

namespace fs = std::filesystem;

const fs::path kBaselines = fs::path(FSLAB_TEST_DATA_DIR) / "screenshots";
const fs::path kOutput = fs::path(FSLAB_BINARY_DIR) / "test-output" / "screenshots";

struct Difference {
  double fraction_over = 0;  // share of pixels differing by more than the threshold
  double mean = 0;           // mean absolute difference over all channels
};

Difference compare(const cv::Mat& a, const cv::Mat& b, cv::Mat* diff_image) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  cv::Mat worst = channels[0].clone();
  for (size_t i = 1; i < channels.size(); ++i) worst = cv::max(worst, channels[i]);
  *diff_image = worst;
  Difference d;
  d.fraction_over = cv::countNonZero(worst > 48) / double(worst.total());
  d.mean = cv::mean(diff)[0];
  return d;
}

// Runs fslab with `args` + --screenshot, compares with the baseline `name`.png.
void expectMatchesBaseline(const std::string& name, const QStringList& args) {
  fs::create_directories(kOutput);
  const fs::path actual = kOutput / (name + "-actual.png");
  fs::remove(actual);
  QProcess app;
  app.start(FSLAB_GUI, args + QStringList{"--size", "1600x900", "--timeout", "240", "--screenshot",
                                          QString::fromStdString(actual.string())});
  ASSERT_TRUE(app.waitForFinished(300000));
  ASSERT_EQ(app.exitCode(), 0) << app.readAllStandardError().toStdString();
  const cv::Mat got = cv::imread(actual.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(got.empty());
  ASSERT_EQ(got.cols, 1600);
  ASSERT_EQ(got.rows, 900);

  const fs::path baseline = kBaselines / (name + ".png");
  const char* update = std::getenv("FSLAB_UPDATE_BASELINES");
  if (update && std::string(update) == "1") {
    fs::create_directories(kBaselines);
    fs::copy_file(actual, baseline, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "stored the baseline " << baseline;
  }
  const cv::Mat want = cv::imread(baseline.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(want.empty()) << "no baseline " << baseline << "; run with FSLAB_UPDATE_BASELINES=1 and look at "
                             << actual;
  ASSERT_EQ(want.size(), got.size());
  cv::Mat diff;
  const Difference d = compare(got, want, &diff);
  const bool same = d.fraction_over <= 0.005 && d.mean < 2.0;
  if (!same) cv::imwrite((kOutput / (name + "-diff.png")).string(), diff);
  EXPECT_TRUE(same) << name << ": " << 100 * d.fraction_over << " % of pixels differ by > 48 levels, mean "
                    << d.mean << "; actual " << actual << ", difference " << (kOutput / (name + "-diff.png"));
}

TEST(Screenshot, FloorDemoMainWindow) {
  expectMatchesBaseline("floor-demo", {"--demo"});
}

TEST(Screenshot, FloorDemoRectifiedAndDisparity) {
  expectMatchesBaseline("floor-rectified", {"--demo", "--dock", "floorResults"});
}

TEST(Screenshot, RoadDemoObjects) {
  expectMatchesBaseline("road-objects", {"--scene", "road", "--dock", "objects"});
}

// Without a display (ssh, a batch job) --help and --version still answer, and anything
// else is a message and exit 1 — not Qt's abort when it finds no platform.
TEST(AppCommandLine, WithoutADisplayHelpWorksAndTheRestIsAMessage) {
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  for (const char* k : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) env.remove(k);
  auto run = [&](const QStringList& args, QString* out, QString* err) {
    QProcess app;
    app.setProcessEnvironment(env);
    app.start(FSLAB_GUI, args);
    EXPECT_TRUE(app.waitForFinished(60000));
    *out = app.readAllStandardOutput();
    *err = app.readAllStandardError();
    EXPECT_EQ(app.exitStatus(), QProcess::NormalExit) << err->toStdString();
    return app.exitCode();
  };
  QString out, err;
  EXPECT_EQ(run({"--help"}, &out, &err), 0) << err.toStdString();
  EXPECT_TRUE(out.contains("--screenshot")) << out.toStdString();
  EXPECT_TRUE(out.contains("--session")) << out.toStdString();
  EXPECT_EQ(run({"--version"}, &out, &err), 0) << err.toStdString();
  EXPECT_TRUE(out.startsWith("fslab ")) << out.toStdString();
  EXPECT_TRUE(out.contains("Licence: Apache-2.0")) << out.toStdString();
  EXPECT_EQ(run({"--demo"}, &out, &err), 1);
  EXPECT_TRUE(err.contains("no display")) << err.toStdString();
  EXPECT_TRUE(err.contains("fslab-cli")) << err.toStdString();
}

// A mismatch is detected: the floor picture is not the road picture.
TEST(Screenshot, TheComparisonTellsDifferentPicturesApart) {
  const cv::Mat a = cv::imread((kBaselines / "floor-demo.png").string(), cv::IMREAD_COLOR);
  const cv::Mat b = cv::imread((kBaselines / "road-objects.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  cv::Mat diff;
  EXPECT_GT(compare(a, b, &diff).fraction_over, 0.05);
  EXPECT_LT(compare(a, a, &diff).fraction_over, 1e-12);
}

}  // namespace
