// fslab-cli objects: the objects CSV as the spec writes it, the PLY, --recording with a
// frame column, the report, and exit code 2 with a message for bad input.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/io/mixed_frame.h"
#include "core/objects/objects_output.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;

const fs::path& dir() {
  static const fs::path d = [] {
    const fs::path p = fs::path(FSLAB_BINARY_DIR) / "objects_cli_test";
    fs::remove_all(p);
    fs::create_directories(p);
    const Scene road = builtinScene("road"), bg = builtinScene("road-background");
    writeRenderedScene(p / "road", road, renderScene(road));
    writeRenderedScene(p / "bg", bg, renderScene(bg));
    for (const char* s : {"road", "bg"}) {
      const cv::Mat l = cv::imread((p / s / "left.png").string(), cv::IMREAD_GRAYSCALE);
      const cv::Mat r = cv::imread((p / s / "right.png").string(), cv::IMREAD_GRAYSCALE);
      cv::imwrite((p / s / "mixed.png").string(), makeMixedFrame(l, r));
      cv::imwrite((p / s / "odd.png").string(), makeMixedFrame(l, r).rowRange(0, 959));
    }
    return p;
  }();
  return d;
}

struct CliRun {
  int rc;
  std::string err;
};

CliRun cli(const std::string& args) {
  const fs::path err = dir() / "stderr.txt";
  const std::string cmd = std::string(FSLAB_CLI) + " objects " + args + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  return {WEXITSTATUS(status), s.str()};
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string path(const std::string& rel) { return (dir() / rel).string(); }

std::string stereoArgs() {
  return "--rig " + path("road/rig.json") + " --left " + path("road/left.png") + " --right " +
         path("road/right.png") + " --background-left " + path("bg/left.png") + " --background-right " +
         path("bg/right.png");
}

TEST(ObjectsCli, WritesTheSpecCsvPlyAndReport) {
  const CliRun r = cli(stereoArgs() + " --out " + path("o.csv") + " --points-out " + path("o.ply") +
                    " --report " + path("report.json"));
  ASSERT_EQ(r.rc, 0) << r.err;
  std::istringstream csv(read(dir() / "o.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "id,X,Z,angle_deg,major,minor,height,points,volume");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    int id, points;
    double x, z, a, ma, mi, h, volume;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%lf,%lf,%lf,%lf,%lf,%lf,%d,%lf", &id, &x, &z, &a, &ma, &mi, &h, &points,
                          &volume),
              9)
        << line;
    // Heights over the footprint: more than nothing, less than the ellipse's area times
    // the height with the margin of a rectangle (its ellipse holds 1.05 x its area).
    EXPECT_GT(volume, 0);
    EXPECT_LT(volume, 1.1 * M_PI / 4 * ma * mi * h) << line;
    EXPECT_EQ(id, rows);
    EXPECT_GT(a, -90);
    EXPECT_LE(a, 90);
    EXPECT_GE(ma, mi);
    EXPECT_GT(points, 0);
  }
  EXPECT_EQ(rows, 6);
  PointCloud cloud;
  std::vector<int> labels;
  readLabelledCloudPly(dir() / "o.ply", &cloud, &labels);
  EXPECT_GT(cloud.size(), 100000u);
  int max_label = 0;
  for (int l : labels) max_label = std::max(max_label, l);
  EXPECT_EQ(max_label, 6);
  const nlohmann::json rep = nlohmann::json::parse(read(dir() / "report.json"));
  EXPECT_EQ(rep["parameters"]["format"], "fslab.objects.v1");
  EXPECT_EQ(rep["results"]["objects"].size(), 6u);
  EXPECT_TRUE(rep["timings_ms"].contains("match"));
  EXPECT_EQ(rep["results"]["rectified_size"][0], 961);
  // An ordinary frame: the warnings array is there, and empty.
  ASSERT_TRUE(rep["warnings"].is_array());
  EXPECT_TRUE(rep["warnings"].empty()) << rep["warnings"].dump();
}

TEST(ObjectsCli, MixedFramesAndRecording) {
  const CliRun mixed = cli("--rig " + path("road/rig.json") + " --mixed " + path("road/mixed.png") +
                        " --background-mixed " + path("bg/mixed.png") + " --out " + path("m.csv"));
  ASSERT_EQ(mixed.rc, 0) << mixed.err;
  const std::string m = read(dir() / "m.csv");
  EXPECT_EQ(std::count(m.begin(), m.end(), '\n'), 7);
  // A two-frame stereo recording: the CSV gains a leading frame column.
  const fs::path rec = dir() / "rec";
  fs::create_directories(rec);
  // A third frame whose right image is flat grey matches nowhere: a warning, not silence.
  const cv::Mat right = cv::imread(path("road/right.png"), cv::IMREAD_GRAYSCALE);
  cv::imwrite(path("flat.png"), cv::Mat(right.size(), CV_8U, cv::Scalar(128)));
  // Image paths stay inside the recording's folder (docs/formats.md): the images are copied in.
  for (const char* f : {"road/left.png", "road/right.png", "bg/left.png", "bg/right.png", "flat.png"}) {
    const fs::path to = rec / fs::path(f).relative_path();
    fs::create_directories(to.parent_path());
    fs::copy_file(path(f), to, fs::copy_options::overwrite_existing);
  }
  std::ofstream(rec / "frames.csv") << "index,t_left_ns,t_right_ns,left,right\n"
                                    << "0,0,0,road/left.png,road/right.png\n"
                                    << "1,1,1,bg/left.png,bg/right.png\n"
                                    << "2,2,2,road/left.png,flat.png\n";
  const CliRun r = cli("--rig " + path("road/rig.json") + " --recording " + rec.string() + " --background-left " +
                    path("bg/left.png") + " --background-right " + path("bg/right.png") + " --out " + path("r.csv") +
                    " --frames-out " + path("r-frames.csv") + " --report " + path("r.json"));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("frame 2: warning low_match"), std::string::npos) << r.err;
  std::istringstream frames(read(dir() / "r-frames.csv"));
  std::string row;
  std::getline(frames, row);
  EXPECT_EQ(row, "frame,t_ns,matched_fraction,points,objects,warnings");
  for (int f = 0; f < 3; ++f) {
    ASSERT_TRUE(std::getline(frames, row));
    long index, t;
    double matched;
    size_t points, objects;
    char warnings[128] = "";
    ASSERT_GE(std::sscanf(row.c_str(), "%ld,%ld,%lf,%zu,%zu,%127s", &index, &t, &matched, &points, &objects, warnings), 5)
        << row;
    EXPECT_EQ(index, f);
    EXPECT_EQ(objects, f == 0 ? 6u : 0u) << row;
    EXPECT_EQ(std::string(warnings), f == 2 ? "low_match;no_points" : "") << row;
    if (f < 2) {
      EXPECT_GT(matched, 0.3) << row;
    }
  }
  const auto report = nlohmann::json::parse(read(dir() / "r.json"));
  ASSERT_EQ(report["warnings"].size(), 2u) << report["warnings"].dump();
  EXPECT_EQ(report["warnings"][0]["frame"], 2);
  std::istringstream csv(read(dir() / "r.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "frame,id,X,Z,angle_deg,major,minor,height,points,volume");
  int frame0 = 0, frame1 = 0;
  while (std::getline(csv, line)) (line.rfind("0,", 0) == 0 ? frame0 : frame1)++;
  EXPECT_EQ(frame0, 6);
  EXPECT_EQ(frame1, 0);  // the empty scene has no objects, the flat frame none either
}

TEST(ObjectsCli, BadInputExitsTwoAndWritesNothing) {
  const std::string out = " --out " + path("bad.csv");
  const std::string rig = "--rig " + path("road/rig.json");
  struct Bad {
    std::string args, message;
  };
  const std::vector<Bad> cases = {
      {rig + " --left " + path("road/left.png") + " --right " + path("road/right.png"), "no background"},
      {rig + " --mixed " + path("road/odd.png") + " --background-mixed " + path("bg/mixed.png"), "image is 960x959"},
      {rig + " --mixed " + path("road/mixed.png") + " --background-mixed " + path("bg/odd.png"), "image is 960x959"},
      {rig + " --left " + path("road/left.png") + " --right " + path("road/odd.png") + " --background-left " +
           path("bg/left.png") + " --background-right " + path("bg/right.png"), "camera 'right' is 960x960"},
      {rig + " --left " + path("road/nope.png") + " --right " + path("road/right.png") + " --background-left " +
           path("bg/left.png") + " --background-right " + path("bg/right.png"), "nope.png"},
      {rig + " --left " + path("road/left.png") + " --right " + path("road/right.png") + " --background-left " +
           path("bg/left.png"), "same number"},
  };
  for (const Bad& b : cases) {
    const CliRun r = cli(b.args + out);
    EXPECT_EQ(r.rc, 2) << b.args << "\n" << r.err;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir() / "bad.csv"));
  }
}

}  // namespace
}  // namespace fslab
