// fslab-cli cameras and record, run as the user runs them: exit codes (spec: 2 for bad
// arguments or input) and a recording copied through `record --source recording:DIR`
// that must equal its source exactly.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/capture/recording_writer.h"
#include "core/capture/replay_source.h"
#include "core/io/recording.h"
#include "core/util/atomic_file.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;

#ifdef FSLAB_CLI
int cli(const std::string& args, const fs::path& out = "/dev/null") {
  const std::string cmd = std::string(FSLAB_CLI) + " " + args + " >" + out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path tmp(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("fslab_cli_capture_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

TEST(CliRecord, BadArgumentsAndInputExitWith2) {
  const fs::path out = tmp("bad");
  EXPECT_EQ(cli("record --source webcam:0 --frames 3 --out " + out.string()), 2);
  EXPECT_EQ(cli("record --source aravis:onlyone --frames 3 --out " + out.string()), 2);
  EXPECT_EQ(cli("record --source synthetic:floor --out " + out.string()), 2);  // neither --frames nor --seconds
  EXPECT_EQ(cli("record --source synthetic:floor --frames 2 --seconds 1 --out " + out.string()), 2);
  EXPECT_EQ(cli("record --source recording:/nonexistent/rec --frames 2 --out " + out.string()), 2);
  EXPECT_EQ(cli("record --source synthetic:no-such-scene --frames 2 --out " + out.string()), 2);
  EXPECT_EQ(cli("record --source synthetic:floor --frames 2 --rig /nonexistent/rig.json --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliRecord, ACameraThatIsNotThereExitsWith2NamingIt) {
  const fs::path out = tmp("nocam"), log = tmp("nocam.log");
  EXPECT_EQ(cli("record --source aravis:No-Such-Cam-1,No-Such-Cam-2 --frames 1 --out " + out.string(), log), 2);
  EXPECT_NE(readFile(log).find("No-Such-Cam-1"), std::string::npos);
  EXPECT_EQ(cli("record --source v4l2:/dev/video97,/dev/video98 --frames 1 --out " + out.string(), log), 2);
  EXPECT_NE(readFile(log).find("/dev/video97"), std::string::npos);
  fs::remove(log);
}

// A recording of `n` random 40x30 pairs, 40 ms apart.
void writeSmallRecording(const fs::path& dir, long n) {
  cv::RNG rng(11);
  CaptureSettings s;
  s.source = "synthetic:test";
  s.timestamps = "device";
  RecordingWriter w(dir, s, nullptr);
  for (long i = 0; i < n; ++i) {
    StereoFrame f;
    f.index = i;
    f.left.create(30, 40, CV_8UC1);
    f.right.create(30, 40, CV_8UC1);
    rng.fill(f.left, cv::RNG::UNIFORM, 0, 256);
    rng.fill(f.right, cv::RNG::UNIFORM, 0, 256);
    f.t_left_ns = 1'700'000'000'000'000'000 + i * 40'000'001;
    f.t_right_ns = f.t_left_ns + 1234;
    w.push(f);
  }
}

TEST(CliRecord, RecordingAReplayCopiesItExactly) {
  const fs::path src = tmp("src"), out = tmp("out");
  writeSmallRecording(src, 6);
  ASSERT_EQ(cli("record --source recording:" + src.string() + " --frames 4 --out " + out.string()), 0);
  const Recording a = readRecording(src), b = readRecording(out);
  ASSERT_EQ(b.frames.size(), 4u);
  EXPECT_EQ(b.session["source"], "recording:" + src.string());
  EXPECT_EQ(b.session["timestamps"], "recording");
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(b.frames[i].index, a.frames[i].index);
    EXPECT_EQ(b.frames[i].t_left_ns, a.frames[i].t_left_ns);
    EXPECT_EQ(b.frames[i].t_right_ns, a.frames[i].t_right_ns);
    EXPECT_EQ(cv::norm(cv::imread(a.frames[i].left.string(), cv::IMREAD_UNCHANGED),
                       cv::imread(b.frames[i].left.string(), cv::IMREAD_UNCHANGED), cv::NORM_INF),
              0.0);
  }
  // The output folder now holds a recording: recording into it again is refused.
  EXPECT_EQ(cli("record --source recording:" + src.string() + " --frames 1 --out " + out.string()), 2);
  fs::remove_all(src);
  fs::remove_all(out);
}

// Issue 13, row 13: `--frames 99999999999999999999` recorded without end (CLI11 took
// the overflow as the largest long). Every numeric option of record refuses a number out
// of its range, one that overflows, and inf/nan, with exit 2 naming the option, before
// anything is opened or written.
TEST(CliRecord, NumbersOutOfRangeAreRefusedNamingTheOption) {
  const fs::path out = tmp("range"), log = tmp("range.log");
  const std::string base = "record --source synthetic:floor --out " + out.string() + " ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--frames 99999999999999999999", "--frames"},  {"--frames -3", "--frames"},
      {"--frames 0", "--frames"},                      {"--frames 1.5", "--frames"},
      {"--frames 1000000001", "--frames"},             {"--seconds inf", "--seconds"},
      {"--seconds nan", "--seconds"},                  {"--seconds -1", "--seconds"},
      {"--seconds 1e400", "--seconds"},                {"--seconds 0", "--seconds"},
      {"--frames 2 --width 4294967297", "--width"},    {"--frames 2 --height -1", "--height"},
      {"--frames 2 --offset-x 99999999999999999999", "--offset-x"},
      {"--frames 2 --offset-y 65536", "--offset-y"},   {"--frames 2 --fps inf", "--fps"},
      {"--frames 2 --fps -5", "--fps"},                {"--frames 2 --exposure-us nan", "--exposure-us"},
      {"--frames 2 --gain inf", "--gain"},             {"--frames 2 --packet-size 99999999999999999999", "--packet-size"},
      {"--frames 2 --tolerance-ms -0.5", "--tolerance-ms"},
      {"--frames 2 --queue 0", "--queue"},             {"--frames 2 --queue 18446744073709551617", "--queue"},
      {"--frames 2 --lost-timeout inf", "--lost-timeout"}, {"--frames 2 --lost-timeout -1", "--lost-timeout"}};
  for (const auto& [args, option] : cases) {
    EXPECT_EQ(cli(base + args, log), 2) << args;
    const std::string msg = readFile(log);
    EXPECT_NE(msg.find(option + ": "), std::string::npos) << args << ": " << msg;
    EXPECT_TRUE(msg.find("out of range") != std::string::npos || msg.find("is not a") != std::string::npos)
        << args << ": " << msg;
  }
  EXPECT_FALSE(fs::exists(out));
  // The edges of the ranges are taken.
  const fs::path src = tmp("range_src");
  writeSmallRecording(src, 3);
  EXPECT_EQ(cli("record --source recording:" + src.string() + " --out " + out.string() +
                    " --frames 2 --queue 1 --lost-timeout 0 --gain -1 --width 65535 --fps 0 --tolerance-ms 0",
                log),
            0)
      << readFile(log);
  // With a queue of 1 a loaded machine's writer may drop a pair (counted in session.json):
  // what was written is what the folder holds.
  const Recording rec = readRecording(out);
  EXPECT_EQ(rec.frames.size(), rec.session["frames_written"].get<std::size_t>());
  EXPECT_GE(rec.frames.size(), 1u);
  EXPECT_LE(rec.frames.size(), 2u);
  EXPECT_EQ(rec.session["capture_stats"]["outcome"], "complete");
  fs::remove_all(src);
  fs::remove_all(out);
  fs::remove(log);
}

TEST(CliCameras, ListsAsJson) {
  const fs::path log = tmp("cams.json");
  ASSERT_EQ(cli("cameras --json", log), 0);
  const auto j = nlohmann::json::parse(readFile(log));
  EXPECT_TRUE(j["aravis"].is_array());
  EXPECT_TRUE(j["v4l2"].is_array());
  fs::remove(log);
}
#endif

}  // namespace
}  // namespace fslab
