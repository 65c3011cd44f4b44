// fslab-cli floor end to end on `fslab-cli synth` output: the files the spec promises,
// and exit code 2 with nothing written for bad input.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/mixed_recording.h"

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = std::string(FSLAB_CLI) + " " + args + " 2>/tmp/fslab-floor-cli-stderr.txt";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class FloorCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("fslab-floor-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    ASSERT_EQ(run("synth --scene floor --out " + (dir_ / "scene").string()), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static fs::path writeParams(const std::string& name, const std::string& body) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << body;
    return p;
  }
  static std::string inputs() {
    const fs::path s = dir_ / "scene";
    return "--rig " + (s / "rig.json").string() + " --left " + (s / "left.png").string() + " --right " +
           (s / "right.png").string();
  }
  static inline fs::path dir_;
};

const char* kParams = R"({"format": "fslab.floor.v1",
  "target_area": {"center": [-0.4, 0.0, -1.0], "width": 1.6, "length": 2.0, "direction_deg": 0.0}})";

TEST_F(FloorCli, WritesHeightsGridDisparityAndReport) {
  const fs::path params = writeParams("params.json", kParams);
  const fs::path out = dir_ / "heights.csv", grid = dir_ / "grid.csv", disp = dir_ / "disp.png",
                 report = dir_ / "report.json", rl = dir_ / "rl.png";
  ASSERT_EQ(run("floor " + inputs() + " --params " + params.string() + " --out " + out.string() + " --grid-out " +
                grid.string() + " --disparity " + disp.string() + " --rectified-left " + rl.string() +
                " --report " + report.string()),
            0);
  std::istringstream csv(slurp(out));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "u,v,valid,disparity,X,Y,Z,height_approx,sigma");
  int rows = 0, valid = 0;
  while (std::getline(csv, line)) {
    ++rows;
    int u, v, ok;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%d", &u, &v, &ok), 3) << line;
    EXPECT_EQ(u % 20, 0);
    EXPECT_EQ(v % 20, 0);
    if (ok) {
      ++valid;
      double d, x, y, z, approx, sigma;
      ASSERT_EQ(std::sscanf(line.c_str(), "%*d,%*d,%*d,%lf,%lf,%lf,%lf,%lf,%lf", &d, &x, &y, &z, &approx, &sigma), 6)
          << line;
      EXPECT_NEAR(approx, d * 0.02, 1e-6);
      EXPECT_NEAR(y, approx, 0.03);  // near the cameras the approximation is close (Fig. 11)
      // A 1 sigma of Y: positive, and far below the search's +-0.2 m on this textured floor.
      EXPECT_GT(sigma, 0) << line;
      EXPECT_LT(sigma, 0.02) << line;
    } else {
      EXPECT_EQ(line.substr(line.size() - 6), ",,,,,,") << line;
    }
  }
  EXPECT_GT(rows, 1000);
  EXPECT_GT(valid, rows * 3 / 4);

  EXPECT_EQ(slurp(grid).substr(0, 33), "X,Z,count,mean,min,max,std,sigma\n");

  const auto r = nlohmann::json::parse(slurp(report));
  const auto& res = r["results"];
  EXPECT_NEAR(res["psize"].get<double>(), 0.00259, 0.00002);
  const int w = res["rectified_size"][0], h = res["rectified_size"][1];
  EXPECT_EQ(res["search_range_px"].get<int>(), 10);
  EXPECT_NEAR(res["valid_fraction"].get<double>(), double(valid) / rows, 1e-9);
  EXPECT_EQ(r["parameters"]["patch_size"].get<int>(), 31);
  EXPECT_EQ(r["inputs"].size(), 4u);  // rig, params, left, right
  for (const auto& in : r["inputs"]) EXPECT_EQ(in["sha256"].get<std::string>().size(), 64u);
  EXPECT_TRUE(r["timings_ms"].contains("match"));
  EXPECT_TRUE(r["poses"].contains("left"));
  // A good frame: the warnings array is there, and empty.
  ASSERT_TRUE(r["warnings"].is_array());
  EXPECT_TRUE(r["warnings"].empty()) << r["warnings"].dump();

  // Fig. 8(c): grey 128 = 0 on the floor, 0 = no match, the rectified size.
  const cv::Mat d = cv::imread(disp.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(d.cols, w);
  ASSERT_EQ(d.rows, h);
  const cv::Mat l = cv::imread(rl.string(), cv::IMREAD_GRAYSCALE);
  EXPECT_EQ(l.size(), d.size());
  int floor_grey = 0, matched = 0;
  for (int v = 0; v < h; v += 7)
    for (int u = 0; u < w; u += 7) {
      const int g = d.at<uchar>(v, u);
      if (g) ++matched;
      if (g >= 127 && g <= 129) ++floor_grey;
    }
  EXPECT_GT(floor_grey, matched / 2);
}

TEST_F(FloorCli, BadParametersExitTwoAndWriteNothing) {
  const std::string area = R"("target_area": {"center": [-0.4, 0.0, -1.0], "width": 1.6, "length": 2.0})";
  const std::pair<const char*, std::string> bad[] = {
      {"even patch", std::string(R"({"format": "fslab.floor.v1", )") + area + R"(, "patch_size": 30})"},
      {"zero resolution", std::string(R"({"format": "fslab.floor.v1", )") + area + R"(, "height_resolution": 0})"},
      {"non-finite", std::string(R"({"format": "fslab.floor.v1", )") + area + R"(, "max_height": 1e999})"},
      {"unseen target", R"({"format": "fslab.floor.v1", "target_area": {"center": [-0.4, 0.0, -40.0], "width": 1.0, "length": 1.0}})"},
      {"truncated", std::string(R"({"format": "fslab.floor.v1", )") + area},
  };
  for (const auto& [what, body] : bad) {
    const fs::path params = writeParams("bad.json", body);
    const fs::path out = dir_ / "bad.csv";
    EXPECT_EQ(run("floor " + inputs() + " --params " + params.string() + " --out " + out.string()), 2) << what;
    EXPECT_FALSE(fs::exists(out)) << what;
    EXPECT_FALSE(slurp("/tmp/fslab-floor-cli-stderr.txt").empty()) << what;
  }
}

TEST_F(FloorCli, BadImagesExitTwo) {
  const fs::path params = writeParams("params.json", kParams);
  const fs::path s = dir_ / "scene", out = dir_ / "img.csv";
  // A truncated PNG.
  const std::string png = slurp(s / "left.png");
  std::ofstream(dir_ / "truncated.png", std::ios::binary).write(png.data(), png.size() / 3);
  // An image of the wrong size.
  cv::imwrite((dir_ / "small.png").string(), cv::Mat(100, 100, CV_8U, cv::Scalar(7)));
  for (const std::string left : {"truncated.png", "small.png", "missing.png"}) {
    EXPECT_EQ(run("floor --rig " + (s / "rig.json").string() + " --left " + (dir_ / left).string() + " --right " +
                  (s / "right.png").string() + " --params " + params.string() + " --out " + out.string()),
              2)
        << left;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_NE(slurp("/tmp/fslab-floor-cli-stderr.txt").find(left), std::string::npos) << left;
  }
}

// The bad-input campaign's rows (issue 13), each refused with exit 2 and a message naming
// the file, where before they crashed, spent gigabytes, or named no file.
TEST_F(FloorCli, HostileInputsExitTwoNamingTheFile) {
  const fs::path params = writeParams("params.json", kParams);
  const fs::path s = dir_ / "scene", out = dir_ / "hostile.csv";
  const std::string err_file = "/tmp/fslab-floor-cli-stderr.txt";
  // A rig whose extra is nested 160 000 levels deep: exit 139 (stack overflow) before.
  nlohmann::json plain = nlohmann::json::parse(slurp(s / "rig.json"));
  plain.erase("extra");
  std::string rig = plain.dump(), deep;
  for (int i = 0; i < 160000; ++i) deep += R"({"a":)";
  rig = rig.substr(0, rig.rfind('}')) + R"(, "extra": )" + deep + "1" + std::string(160000, '}') + "}";
  std::ofstream(s / "deep-rig.json") << rig;
  EXPECT_EQ(run("floor --rig " + (s / "deep-rig.json").string() + " --left " + (s / "left.png").string() +
                " --right " + (s / "right.png").string() + " --out " + out.string()),
            2);
  EXPECT_NE(slurp(err_file).find((s / "deep-rig.json").string() + ": objects and arrays nested more than 256"),
            std::string::npos)
      << slurp(err_file);
  // A 20000 x 20000 16-bit PNG as --left: its size is refused from the header (before:
  // 3.1 GB and 38 s of decoding). The rig's camera is 1536 x 1536.
  std::string png = slurp(s / "left.png");
  for (int i = 0; i < 2; ++i) png.replace(16 + 4 * i, 4, std::string{char(0), char(0), char(0x4E), char(0x20)});
  std::uint32_t c = 0xFFFFFFFFu;  // IHDR's CRC again
  for (std::size_t i = 12; i < 29; ++i) {
    c ^= static_cast<unsigned char>(png[i]);
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  c ^= 0xFFFFFFFFu;
  png.replace(29, 4, std::string{char(c >> 24), char(c >> 16), char(c >> 8), char(c)});
  std::ofstream(dir_ / "bomb.png", std::ios::binary) << png;
  EXPECT_EQ(run("floor --rig " + (s / "rig.json").string() + " --left " + (dir_ / "bomb.png").string() +
                " --right " + (s / "right.png").string() + " --params " + params.string() + " --out " + out.string()),
            2);
  EXPECT_EQ(slurp(err_file), "error: " + (dir_ / "bomb.png").string() +
                                 ": 20000x20000 px = 400000000 pixels, more than the limit of 100000000\n");
  // A rig without a right camera: the message names the rig file.
  nlohmann::json mono = nlohmann::json::parse(slurp(s / "rig.json"));
  mono["cameras"].erase(1);
  mono["cameras"][0].erase("mask");
  std::ofstream(s / "mono-rig.json") << mono.dump();
  EXPECT_EQ(run("floor --rig " + (s / "mono-rig.json").string() + " --left " + (s / "left.png").string() +
                " --right " + (s / "right.png").string() + " --out " + out.string()),
            2);
  EXPECT_EQ(slurp(err_file).rfind("error: " + (s / "mono-rig.json").string() + ": cameras: no camera named 'right'", 0),
            0u)
      << slurp(err_file);
  // A target area neither camera sees: the message names the parameters and the rig.
  const fs::path unseen = writeParams(
      "unseen.json",
      R"({"format": "fslab.floor.v1", "target_area": {"center": [-0.4, 0.0, -40.0], "width": 1.0, "length": 1.0}})");
  EXPECT_EQ(run("floor " + inputs() + " --params " + unseen.string() + " --out " + out.string()), 2);
  EXPECT_EQ(slurp(err_file).rfind("error: " + unseen.string() + " with " + (s / "rig.json").string() +
                                      ": target_area: no part of it is seen by both cameras",
                                  0),
            0u)
      << slurp(err_file);
  EXPECT_FALSE(fs::exists(out));
}

// Reads a heights CSV into (u, v) -> Y of its valid rows, for the rows of frame `frame`
// (-1: a CSV without a frame column).
std::map<std::pair<int, int>, double> validHeights(const fs::path& csv_path, long frame = -1) {
  std::map<std::pair<int, int>, double> out;
  std::istringstream csv(slurp(csv_path));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    long f = -1;
    int u, v, ok;
    double d, x, y;
    const char* rest = line.c_str();
    if (frame >= 0) {
      if (std::sscanf(rest, "%ld,", &f) != 1 || f != frame) continue;
      rest = std::strchr(rest, ',') + 1;
    }
    if (std::sscanf(rest, "%d,%d,%d,%lf,%lf,%lf", &u, &v, &ok, &d, &x, &y) == 6 && ok) out[{u, v}] = y;
  }
  return out;
}

fs::path writeMixedRecording(const fs::path& dir, const fs::path& scene, bool swap) {
  return fslab::testing::writeMixedRecording(dir, cv::imread((scene / "left.png").string(), cv::IMREAD_GRAYSCALE),
                                             cv::imread((scene / "right.png").string(), cv::IMREAD_GRAYSCALE),
                                             swap, 2);
}

// Yamaguchi's mixed capture, measured as the floor-plane rectification paper's floor: every frame of a mixed
// recording gives the heights of the pair it was made from, at half the rows.
TEST_F(FloorCli, MixedRecordingGivesThePairsHeights) {
  const fs::path params = writeParams("params.json", kParams);
  const fs::path s = dir_ / "scene", pair_csv = dir_ / "pair.csv";
  ASSERT_EQ(run("floor " + inputs() + " --params " + params.string() + " --out " + pair_csv.string()), 0);
  const auto pair = validHeights(pair_csv);
  for (bool swap : {false, true}) {
    SCOPED_TRACE(swap ? "recorded with --swap-fields" : "left in the even rows");
    const fs::path rec = writeMixedRecording(dir_ / (swap ? "mixed-swapped" : "mixed"), s, swap);
    const fs::path out = dir_ / "mixed.csv";
    ASSERT_EQ(run("floor --rig " + (s / "rig.json").string() + " --recording " + rec.string() + " --params " +
                  params.string() + " --out " + out.string()),
              0)
        << slurp("/tmp/fslab-floor-cli-stderr.txt");
    EXPECT_EQ(slurp(out).substr(0, slurp(out).find('\n')), "frame,u,v,valid,disparity,X,Y,Z,height_approx,sigma");
    for (long frame : {0L, 1L}) {
      const auto mixed = validHeights(out, frame);
      EXPECT_GT(mixed.size(), pair.size() / 2) << "frame " << frame;
      std::vector<double> diffs;
      for (const auto& [uv, y] : mixed) {
        const auto it = pair.find(uv);
        if (it != pair.end()) diffs.push_back(std::abs(y - it->second));
      }
      ASSERT_GT(diffs.size(), mixed.size() * 9 / 10);
      std::sort(diffs.begin(), diffs.end());
      EXPECT_LT(diffs[diffs.size() / 2], 0.002) << "frame " << frame;
      EXPECT_LT(diffs[diffs.size() * 9 / 10], 0.006) << "frame " << frame;
    }
  }
}

// A frame that matches nothing is never silent: a `low_match` warning on stderr and in the
// report, and exit 0 (a script checks `warnings`). The right image replaced by a flat grey
// one matches nowhere.
TEST_F(FloorCli, UnmatchedFrameWarns) {
  const fs::path params = writeParams("params.json", kParams);
  const fs::path s = dir_ / "scene", out = dir_ / "flat.csv", report = dir_ / "flat.json";
  const cv::Mat right = cv::imread((s / "right.png").string(), cv::IMREAD_GRAYSCALE);
  cv::imwrite((dir_ / "flat.png").string(), cv::Mat(right.size(), CV_8U, cv::Scalar(128)));
  ASSERT_EQ(run("floor --rig " + (s / "rig.json").string() + " --left " + (s / "left.png").string() + " --right " +
                (dir_ / "flat.png").string() + " --params " + params.string() + " --out " + out.string() +
                " --report " + report.string()),
            0);
  const std::string err = slurp("/tmp/fslab-floor-cli-stderr.txt");
  EXPECT_NE(err.find("warning low_match: 0/"), std::string::npos) << err;
  const auto r = nlohmann::json::parse(slurp(report));
  ASSERT_EQ(r["warnings"].size(), 1u) << r["warnings"].dump();
  EXPECT_EQ(r["warnings"][0]["code"], "low_match");
  EXPECT_FALSE(r["warnings"][0].contains("frame"));
  EXPECT_EQ(r["results"]["valid_samples"].get<int>(), 0);
}

// An object taller than max_height is not silent either: box-a (0.15 m) searched to
// +-0.06 m loses its top's matches (the bidirectional check refuses the range's ends),
// and the frame over it warns low_match; searched to the default 0.2 m it does not.
TEST_F(FloorCli, AnObjectAboveTheSearchRangeWarns) {
  const std::string area = R"("target_area": {"center": [-0.9, 0.0, -1.4], "width": 0.6, "length": 0.6})";
  for (const bool short_range : {true, false}) {
    const fs::path params = writeParams("box-a.json", std::string(R"({"format": "fslab.floor.v1", )") + area +
                                                          (short_range ? R"(, "max_height": 0.06})" : "}"));
    const fs::path out = dir_ / "box-a.csv", report = dir_ / "box-a-report.json";
    ASSERT_EQ(run("floor " + inputs() + " --params " + params.string() + " --out " + out.string() + " --report " +
                  report.string()),
              0);
    const auto r = nlohmann::json::parse(slurp(report));
    std::vector<std::string> codes;
    for (const auto& w : r["warnings"]) codes.push_back(w["code"]);
    EXPECT_EQ(codes, short_range ? std::vector<std::string>{"low_match"} : std::vector<std::string>{})
        << r["warnings"].dump();
  }
}

// --frames-out: one row per frame of the recording, its matched share, the pose's rms and
// its warnings; a frame whose right image is flat is flagged, the good one is not.
TEST_F(FloorCli, FramesOutListsEachFramesWarnings) {
  const fs::path params = writeParams("params.json", kParams);
  const fs::path s = dir_ / "scene", rec = dir_ / "rec-flat";
  fs::create_directories(rec / "left");
  fs::create_directories(rec / "right");
  fs::copy_file(s / "left.png", rec / "left/000000.png", fs::copy_options::overwrite_existing);
  fs::copy_file(s / "right.png", rec / "right/000000.png", fs::copy_options::overwrite_existing);
  fs::copy_file(s / "left.png", rec / "left/000001.png", fs::copy_options::overwrite_existing);
  const cv::Mat right = cv::imread((s / "right.png").string(), cv::IMREAD_GRAYSCALE);
  cv::imwrite((rec / "right/000001.png").string(), cv::Mat(right.size(), CV_8U, cv::Scalar(128)));
  std::ofstream(rec / "frames.csv") << "index,t_left_ns,t_right_ns,left,right\n"
                                    << "0,1000,1001,left/000000.png,right/000000.png\n"
                                    << "1,2000,2001,left/000001.png,right/000001.png\n";
  const fs::path out = dir_ / "rec.csv", frames = dir_ / "rec-frames.csv", report = dir_ / "rec.json";
  ASSERT_EQ(run("floor --rig " + (s / "rig.json").string() + " --recording " + rec.string() + " --params " +
                params.string() + " --out " + out.string() + " --frames-out " + frames.string() + " --report " +
                report.string()),
            0)
      << slurp("/tmp/fslab-floor-cli-stderr.txt");
  std::istringstream csv(slurp(frames));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "frame,t_ns,valid_fraction,pose_rms_px,warnings");
  std::getline(csv, line);
  long frame, t;
  double fraction;
  ASSERT_EQ(std::sscanf(line.c_str(), "%ld,%ld,%lf,", &frame, &t, &fraction), 3) << line;
  EXPECT_EQ(frame, 0);
  EXPECT_EQ(t, 1000);
  EXPECT_GT(fraction, 0.75);
  EXPECT_EQ(line.substr(line.size() - 2), ",,") << line;  // no pose refinement, no warnings
  std::getline(csv, line);
  EXPECT_EQ(line, "1,2000,0.000000,,low_match");
  EXPECT_FALSE(std::getline(csv, line));
  const auto r = nlohmann::json::parse(slurp(report));
  ASSERT_EQ(r["warnings"].size(), 1u);
  EXPECT_EQ(r["warnings"][0]["frame"].get<long>(), 1);
  EXPECT_NE(slurp("/tmp/fslab-floor-cli-stderr.txt").find("frame 1: warning low_match"), std::string::npos);
  // Not for a single pair.
  EXPECT_EQ(run("floor " + inputs() + " --out " + out.string() + " --frames-out " + frames.string()), 2);
  // A clock set back between the two frames: both measured, the step named first.
  std::ofstream(rec / "frames.csv") << "index,t_left_ns,t_right_ns,left,right\n"
                                    << "0,5000,5001,left/000000.png,right/000000.png\n"
                                    << "1,2000,2001,left/000001.png,right/000001.png\n";
  ASSERT_EQ(run("floor --rig " + (s / "rig.json").string() + " --recording " + rec.string() + " --params " +
                params.string() + " --out " + out.string() + " --report " + report.string()),
            0)
      << slurp("/tmp/fslab-floor-cli-stderr.txt");
  EXPECT_NE(slurp("/tmp/fslab-floor-cli-stderr.txt").find("frame 1: warning clock_step: t_left_ns went back"),
            std::string::npos)
      << slurp("/tmp/fslab-floor-cli-stderr.txt");
  const auto stepped = nlohmann::json::parse(slurp(report));
  ASSERT_EQ(stepped["warnings"].size(), 3u);  // two clock steps (both columns), then low_match
  EXPECT_EQ(stepped["warnings"][0]["code"], "clock_step");
  EXPECT_EQ(stepped["warnings"][2]["code"], "low_match");
}

// Landmarks on a mixed recording: the markers are found in the fields shown at full size
// and the poses refined from them, frame by frame, as from a pair. The rig starts 2 cm
// off; the refined poses are back within 3 mm of the true ones.
TEST_F(FloorCli, MixedRecordingRefinesThePoseFromLandmarks) {
  const fs::path params = writeParams("params.json", kParams);
  const fs::path s = dir_ / "scene";
  const fs::path rec = writeMixedRecording(dir_ / "mixed-lm", s, true);
  auto rig = nlohmann::json::parse(slurp(s / "rig.json"));
  for (auto& cam : rig["cameras"]) {
    for (int k = 0; k < 3; ++k) cam["pose"]["position"][k] = cam["pose"]["position"][k].get<double>() + 0.02;
    for (const char* key : {"mask"})
      if (cam.contains(key)) cam[key] = (s / cam[key].get<std::string>()).string();
  }
  const fs::path off = dir_ / "rig-off.json", refined = dir_ / "rig-refined.json", out = dir_ / "mixed-lm.csv";
  std::ofstream(off) << rig.dump(2);
  ASSERT_EQ(run("floor --rig " + off.string() + " --recording " + rec.string() + " --landmarks " +
                (s / "landmarks.json").string() + " --params " + params.string() + " --rig-out " +
                refined.string() + " --out " + out.string()),
            0)
      << slurp("/tmp/fslab-floor-cli-stderr.txt");
  const auto truth = nlohmann::json::parse(slurp(s / "rig.json"));
  const auto got = nlohmann::json::parse(slurp(refined));
  for (size_t c = 0; c < 2; ++c) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = got["cameras"][c]["pose"]["position"][k].get<double>() -
                       truth["cameras"][c]["pose"]["position"][k].get<double>();
      d2 += d * d;
    }
    EXPECT_LT(std::sqrt(d2), 0.003) << "camera " << c;
  }
  EXPECT_GT(validHeights(out, 1).size(), validHeights(out, 0).size() / 2);
}

}  // namespace
