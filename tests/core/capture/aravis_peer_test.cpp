// The Aravis backend against real GigE Vision peers: two arv-fake-gv-camera-0.8
// processes (Aravis-Fake-GV01 on 127.0.0.1, Aravis-Fake-GV02 on 127.0.0.2) in a private
// network namespace. Their images are known exactly: pixel (x, y) of frame f is
// (x + y + f) % 255 (notes.md), so every recorded image can be checked pixel by pixel.
#include <signal.h>

#include <arv.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/capture/detached_jobs.h"
#include "core/capture/recording_writer.h"
#include "core/capture/source_spec.h"
#include "core/io/recording.h"
#include "core/util/atomic_file.h"
#include "peer_support.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

std::string g_skip_reason;

class PrivateNetwork : public ::testing::Environment {
 public:
  void SetUp() override {
    if (!testing::enterPrivateNetwork(&g_skip_reason)) return;
    if (testing::runCommand({ARV_FAKE_GV_CAMERA, "--help"}) != 0)
      g_skip_reason = ARV_FAKE_GV_CAMERA " not found (package aravis-tools)";
  }
};
const auto* const g_env = ::testing::AddGlobalTestEnvironment(new PrivateNetwork);

const std::string kLeftId = "Aravis-Fake-GV01", kRightId = "Aravis-Fake-GV02";

testing::PeerProcess startCamera(const std::string& address, const std::string& serial, int lost_per_thousand = 0) {
  std::vector<std::string> argv = {ARV_FAKE_GV_CAMERA, "-i", address, "-s", serial};
  if (lost_per_thousand > 0) {
    argv.push_back("-r");
    argv.push_back(std::to_string(lost_per_thousand));
  }
  testing::PeerProcess p(argv, (fs::temp_directory_path() / ("fslab_fake_" + serial + ".log")).string());
  EXPECT_TRUE(p.running());
  EXPECT_TRUE(testing::cameraAnswers("Aravis-Fake-" + serial, 10s)) << serial << " does not answer";
  return p;
}

fs::path freshDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("fslab_peer_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

using testing::fakePatternPhase;

SourceOptions fakeOptions(int width, int height, double fps) {
  SourceOptions o;
  o.aravis.width = width;
  o.aravis.height = height;
  o.aravis.fps = fps;
  o.aravis.pixel_format = "Mono8";
  o.aravis.packet_size = 8192;  // the fake camera does not negotiate
  return o;
}

struct RunLog {
  long pairs = 0;
  std::vector<std::pair<SourceEvent, SteadyClock::time_point>> events;
};

// Pops pairs into `writer` until `stop_when` says so or `limit` passes.
template <typename StopWhen>
RunLog record(FrameSource& src, RecordingWriter& writer, std::chrono::seconds limit, StopWhen stop_when) {
  RunLog run;
  const auto until = SteadyClock::now() + limit;
  while (SteadyClock::now() < until && !stop_when(run)) {
    PopResult p = src.pop(200ms);
    for (auto& e : src.takeEvents()) run.events.emplace_back(e, SteadyClock::now());
    if (p.status == PopStatus::Frame) {
      writer.push(p.frame);
      ++run.pairs;
    }
  }
  return run;
}

// Every recorded image is the fake camera's exact picture; within each camera the
// frames advance (no frame repeated, timestamps increasing); each pair lies within the
// pairing tolerance. (Under load the fake cameras skip periods independently, so the
// two cameras' frame counters do not keep a fixed offset.) Returns the number of rows.
long checkRecording(const fs::path& dir, std::int64_t tolerance_ns) {
  const Recording rec = readRecording(dir);
  int prev_l = -1, prev_r = -1;
  std::int64_t prev_tl = 0, prev_tr = 0;
  for (const auto& f : rec.frames) {
    const int pl = fakePatternPhase(cv::imread(f.left.string(), cv::IMREAD_UNCHANGED));
    const int pr = fakePatternPhase(cv::imread(f.right.string(), cv::IMREAD_UNCHANGED));
    EXPECT_GE(pl, 0) << f.left << " is not a complete fake-camera frame";
    EXPECT_GE(pr, 0) << f.right << " is not a complete fake-camera frame";
    if (pl < 0 || pr < 0) continue;
    if (prev_l >= 0) {
      EXPECT_NE(pl, prev_l) << "row " << f.index << " repeats a left frame";
      EXPECT_NE(pr, prev_r) << "row " << f.index << " repeats a right frame";
      EXPECT_GT(f.t_left_ns, prev_tl);
      EXPECT_GT(f.t_right_ns, prev_tr);
    }
    prev_l = pl;
    prev_r = pr;
    prev_tl = f.t_left_ns;
    prev_tr = f.t_right_ns;
    EXPECT_LE(std::llabs(f.t_left_ns - f.t_right_ns), tolerance_ns) << "row " << f.index;
  }
  return static_cast<long>(rec.frames.size());
}

constexpr std::int64_t kHalfPeriod30 = 16'666'666, kHalfPeriod10 = 50'000'000;

class AravisPeer : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!g_skip_reason.empty()) GTEST_SKIP() << g_skip_reason;
  }
  void TearDown() override {
    // Teardowns of lost cameras may still run; they must end (no hang).
    EXPECT_TRUE(waitForBackgroundJobs(60s));
  }
};

TEST_F(AravisPeer, ListsBothCameras) {
  auto left = startCamera("127.0.0.1", "GV01");
  auto right = startCamera("127.0.0.2", "GV02");
  bool l = false, r = false;
  for (const auto& d : listAravisCameras()) {
    l |= d.id == kLeftId && d.address == "127.0.0.1";
    r |= d.id == kRightId && d.address == "127.0.0.2";
  }
  EXPECT_TRUE(l && r);
}

TEST_F(AravisPeer, RecordsTwoHundredPairsWithExactContent) {
  auto left = startCamera("127.0.0.1", "GV01");
  auto right = startCamera("127.0.0.2", "GV02");
  auto src = openSource(parseSourceSpec("aravis:" + kLeftId + "," + kRightId), fakeOptions(640, 480, 30));
  src->start();
  const fs::path dir = freshDir("200");
  CaptureStats st;
  {
    RecordingWriter writer(dir, src->settings(), {{"software_version", "test"}});
    const RunLog run = record(*src, writer, 60s, [](const RunLog& r) { return r.pairs >= 200; });
    EXPECT_EQ(run.pairs, 200);
    EXPECT_TRUE(run.events.empty());
    st = src->stats();
    src->stop();
    writer.finish(st.toJson());
    EXPECT_EQ(writer.dropped(), 0);
    EXPECT_EQ(writer.written(), 200);
  }
  EXPECT_EQ(checkRecording(dir, kHalfPeriod30), 200);
  EXPECT_EQ(st.incomplete_left + st.incomplete_right, 0);
  EXPECT_EQ(src->settings().timestamps, "device");  // the fake cameras' clock is the host's
  std::printf("200 pairs: skew max %.3f ms, mean %.3f ms; unpaired %ld/%ld; missed %ld/%ld\n",
              st.skew_max_ns / 1e6, st.skew_mean_ns / 1e6, st.unpaired_left, st.unpaired_right, st.missed_left,
              st.missed_right);
  RecordProperty("skew_max_ns", std::to_string(st.skew_max_ns));
  RecordProperty("skew_mean_ns", std::to_string(st.skew_mean_ns));
  fs::remove_all(dir);
}

TEST_F(AravisPeer, DamagedFramesAreCountedAndNeverRecorded) {
  // 5% of the packets lost: most frames damaged. Small frames so that some arrive whole.
  auto left = startCamera("127.0.0.1", "GV01", 50);
  auto right = startCamera("127.0.0.2", "GV02", 50);
  auto src = openSource(parseSourceSpec("aravis:" + kLeftId + "," + kRightId), fakeOptions(256, 128, 30));
  src->start();
  const fs::path dir = freshDir("damaged");
  CaptureStats st;
  {
    RecordingWriter writer(dir, src->settings(), nullptr);
    record(*src, writer, 8s, [](const RunLog& r) { return r.pairs >= 40; });
    st = src->stats();
    src->stop();
    writer.finish(st.toJson());
  }
  std::printf("with 5%% packet loss: complete %ld/%ld, incomplete %ld/%ld, pairs %ld\n", st.frames_left,
              st.frames_right, st.incomplete_left, st.incomplete_right, st.pairs);
  EXPECT_GT(st.incomplete_left, 0);
  EXPECT_GT(st.incomplete_right, 0);
  EXPECT_GT(st.pairs, 0);
  // Every row is a pair of complete pictures.
  EXPECT_EQ(checkRecording(dir, kHalfPeriod30), st.pairs);
  fs::remove_all(dir);
}

TEST_F(AravisPeer, AKilledCameraIsReportedAndReconnects) {
  auto left = startCamera("127.0.0.1", "GV01");
  auto right = startCamera("127.0.0.2", "GV02");
  auto src = openSource(parseSourceSpec("aravis:" + kLeftId + "," + kRightId), fakeOptions(640, 480, 30));
  src->start();
  const fs::path dir = freshDir("killed");
  long before = 0;
  double noticed_s = -1;
  bool back = false;
  {
    RecordingWriter writer(dir, src->settings(), nullptr);
    RunLog r1 = record(*src, writer, 30s, [](const RunLog& r) { return r.pairs >= 60; });
    ASSERT_EQ(r1.pairs, 60);
    before = r1.pairs;
    right.stop(SIGKILL);
    const auto killed = SteadyClock::now();
    RunLog r2 = record(*src, writer, 10s, [](const RunLog& r) { return !r.events.empty(); });
    ASSERT_FALSE(r2.events.empty()) << "the loss was not reported";
    const SourceEvent& lost = r2.events[0].first;
    EXPECT_EQ(lost.kind, SourceEvent::Kind::CameraLost);
    EXPECT_EQ(lost.camera, "right camera (" + kRightId + ")");
    noticed_s = std::chrono::duration<double>(r2.events[0].second - killed).count();
    std::printf("right camera killed: reported after %.2f s: %s\n", noticed_s, lost.message.c_str());
    EXPECT_LT(noticed_s, 2.0);  // issue 5: noticed within 2 s
    before += r2.pairs;         // pairs already in flight when it died

    right = startCamera("127.0.0.2", "GV02");
    RunLog r3 = record(*src, writer, 30s, [&](const RunLog& r) {
      for (auto& [e, t] : r.events) back |= e.kind == SourceEvent::Kind::CameraBack;
      return back && r.pairs >= 30;
    });
    EXPECT_TRUE(back) << "no reconnection";
    EXPECT_GE(r3.pairs, 30);
    const CaptureStats st = src->stats();
    EXPECT_EQ(st.lost_events, 1);
    EXPECT_EQ(st.reconnects, 1);
    // Stopping returns at once; the cameras are released in the background.
    src->stop();
    writer.finish(st.toJson());
    EXPECT_EQ(writer.dropped(), 0);
  }
  // Every frame recorded before the loss, and after it, is complete and intact.
  const Recording rec = readRecording(dir);
  EXPECT_GE(static_cast<long>(rec.frames.size()), before + 30);
  checkRecording(dir, kHalfPeriod30);
  fs::remove_all(dir);
}

#ifdef FSLAB_CLI
// `fslab-cli record` as a script runs it, with the right camera killed mid-recording.
// 320x240 at 20 fps: small enough for a loaded machine.
testing::PeerProcess startRecord(const fs::path& dir, double seconds) {
  return testing::PeerProcess({FSLAB_CLI, "record", "--source", "aravis:" + kLeftId + "," + kRightId, "--width",
                               "320", "--height", "240", "--fps", "20", "--pixel-format", "Mono8",
                               "--packet-size", "8192", "--seconds", std::to_string(seconds), "--out",
                               dir.string()},
                              dir.string() + ".log");
}

long csvRows(const fs::path& dir) {
  std::ifstream in(dir / "frames.csv");
  long rows = -1;  // the header
  for (std::string line; std::getline(in, line);) ++rows;
  return std::max(0L, rows);
}

// Polls until `done` or `limit` passes.
template <typename Done>
bool waitUntil(std::chrono::seconds limit, Done done) {
  const auto until = SteadyClock::now() + limit;
  while (SteadyClock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(50ms);
  }
  return done();
}

constexpr std::int64_t kHalfPeriod20 = 25'000'000;

TEST_F(AravisPeer, TheCliExitsWith1NamingALostCameraAndKeepsThePairsBefore) {
  auto left = startCamera("127.0.0.1", "GV01");
  auto right = startCamera("127.0.0.2", "GV02");
  const fs::path dir = freshDir("cli_lost"), log = dir.string() + ".log";
  testing::PeerProcess rec = startRecord(dir, 6);
  ASSERT_TRUE(waitUntil(20s, [&] { return csvRows(dir) >= 20; })) << readFile(log);
  right.stop(SIGKILL);
  EXPECT_EQ(rec.wait(), 1) << readFile(log);
  const std::string err = readFile(log);
  std::printf("%s", err.c_str());
  EXPECT_NE(err.find("error: right camera (" + kRightId + ") lost at "), std::string::npos) << err;
  EXPECT_NE(err.find("did not come back"), std::string::npos) << err;

  const Recording rec_read = readRecording(dir);
  const long rows = checkRecording(dir, kHalfPeriod20);  // every pair before the loss is intact
  EXPECT_GE(rows, 20);
  const auto& stats = rec_read.session["capture_stats"];
  EXPECT_EQ(stats["outcome"], "camera_lost");
  ASSERT_EQ(stats["gaps"].size(), 1u);
  const auto& gap = stats["gaps"][0];
  EXPECT_EQ(gap["role"], "right");
  EXPECT_EQ(gap["camera"], "right camera (" + kRightId + ")");
  EXPECT_EQ(gap["pairs_before"], rows);  // every row was taken before the loss
  EXPECT_TRUE(gap["back_at"].is_null());
  // From the last row; the loss noticed within 2 s of it (issue 5), and not before it.
  const std::int64_t start_ns = rec_read.session["start_time_ns"];
  EXPECT_NEAR(gap["from_s"].get<double>(), (rec_read.frames.back().t_left_ns - start_ns) / 1e9, 1e-6);
  EXPECT_GT(gap["lost_after_s"].get<double>(), gap["from_s"].get<double>());
  EXPECT_LT(gap["lost_after_s"].get<double>(), gap["from_s"].get<double>() + 2.0);
  EXPECT_EQ(err.find(gap["lost_at"].get<std::string>()) != std::string::npos, true) << "wall time on stderr";
  fs::remove_all(dir);
  fs::remove(log);
}

TEST_F(AravisPeer, TheCliListsTheGapOfACameraThatCameBackAndContinues) {
  auto left = startCamera("127.0.0.1", "GV01");
  auto right = startCamera("127.0.0.2", "GV02");
  const fs::path dir = freshDir("cli_gap"), log = dir.string() + ".log";
  testing::PeerProcess rec = startRecord(dir, 12);
  ASSERT_TRUE(waitUntil(20s, [&] { return csvRows(dir) >= 20; })) << readFile(log);
  right.stop(SIGKILL);
  ASSERT_TRUE(waitUntil(10s, [&] { return readFile(log).find(" lost: ") != std::string::npos; })) << readFile(log);
  right = startCamera("127.0.0.2", "GV02");
  EXPECT_EQ(rec.wait(), 0) << readFile(log);
  const std::string err = readFile(log);
  std::printf("%s", err.c_str());
  EXPECT_NE(err.find("warning: right camera (" + kRightId + ") lost at "), std::string::npos) << err;
  EXPECT_NE(err.find("a gap of"), std::string::npos) << err;

  const Recording r = readRecording(dir);
  checkRecording(dir, kHalfPeriod20);
  const auto& stats = r.session["capture_stats"];
  EXPECT_EQ(stats["outcome"], "gaps");
  ASSERT_EQ(stats["gaps"].size(), 1u);
  const auto& gap = stats["gaps"][0];
  EXPECT_EQ(gap["role"], "right");
  ASSERT_FALSE(gap["to"].is_null()) << "no pair after the camera came back";
  // The gap is between two consecutive rows of frames.csv, and the recording goes on.
  const std::int64_t start_ns = r.session["start_time_ns"];
  const long before = gap["pairs_before"];
  ASSERT_GT(before, 0);
  ASSERT_LT(before, static_cast<long>(r.frames.size()));
  const auto& last = r.frames[before - 1];
  const auto& next = r.frames[before];
  EXPECT_NEAR(gap["from_s"].get<double>(), (last.t_left_ns - start_ns) / 1e9, 1e-6);
  EXPECT_NEAR(gap["to_s"].get<double>(), (next.t_left_ns - start_ns) / 1e9, 1e-6);
  EXPECT_NEAR(gap["duration_s"].get<double>(), (next.t_left_ns - last.t_left_ns) / 1e9, 1e-6);
  EXPECT_GT(gap["duration_s"].get<double>(), 1.0);
  EXPECT_EQ(gap["pairs_missed"], std::lround((next.t_left_ns - last.t_left_ns) * 20 / 1e9) - 1);
  EXPECT_GE(static_cast<long>(r.frames.size()) - before, 20) << "the recording did not continue";
  std::printf("gap %.2f s, %ld pairs missed, %ld rows before, %ld after\n", gap["duration_s"].get<double>(),
              gap["pairs_missed"].get<long>(), before, static_cast<long>(r.frames.size()) - before);
  fs::remove_all(dir);
  fs::remove(log);
}
#endif

TEST_F(AravisPeer, SoftwareTriggerFiresBothCamerasTogether) {
  auto left = startCamera("127.0.0.1", "GV01");
  auto right = startCamera("127.0.0.2", "GV02");
  SourceOptions o = fakeOptions(320, 240, 10);
  o.aravis.software_trigger = true;
  auto src = openSource(parseSourceSpec("aravis:" + kLeftId + "," + kRightId), o);
  src->start();
  const fs::path dir = freshDir("trigger");
  {
    RecordingWriter writer(dir, src->settings(), nullptr);
    const RunLog run = record(*src, writer, 20s, [](const RunLog& r) { return r.pairs >= 20; });
    EXPECT_EQ(run.pairs, 20);
    src->stop();
    writer.finish(src->stats().toJson());
  }
  EXPECT_EQ(src->settings().settings["trigger"], "software");
  EXPECT_EQ(checkRecording(dir, kHalfPeriod10), 20);
  std::printf("software trigger: skew max %.3f ms\n", src->stats().skew_max_ns / 1e6);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fslab
