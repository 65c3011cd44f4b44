// Recording folders: what the writer writes, readRecording and the replay source give
// back exactly (pixels, timestamps, indices); a recording cut off while being written is
// readable up to its last complete row; a full queue drops frames and says so.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/capture/loss_log.h"
#include "core/capture/recording_writer.h"
#include "core/capture/replay_source.h"
#include "core/io/recording.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("fslab_capture_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

StereoFrame randomFrame(long index, int type, cv::RNG& rng) {
  StereoFrame f;
  f.index = index;
  f.left.create(48, 64, type);
  f.right.create(48, 64, type);
  rng.fill(f.left, cv::RNG::UNIFORM, 0, type == CV_16UC1 ? 65536 : 256);
  rng.fill(f.right, cv::RNG::UNIFORM, 0, type == CV_16UC1 ? 65536 : 256);
  // Odd values that a float round trip would not keep.
  f.t_left_ns = 1'765'000'000'123'456'789LL + index * 33'333'333;
  f.t_right_ns = f.t_left_ns + 97 * (index % 5) - 201;
  return f;
}

CaptureSettings stereoSettings() {
  CaptureSettings s;
  s.source = "synthetic:test";
  s.timestamps = "device";
  return s;
}

void expectSame(const cv::Mat& a, const cv::Mat& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.type(), b.type());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

class RecordingRoundTrip : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(RecordingRoundTrip, ReplayReproducesFramesAndTimestampsExactly) {
  const auto [format, type] = GetParam();
  const fs::path dir = freshDir("rt_" + format + std::to_string(type));
  cv::RNG rng(7);
  std::vector<StereoFrame> frames;
  {
    RecordingOptions opt;
    opt.image_format = format;
    opt.queue_capacity = 100;
    RecordingWriter w(dir, stereoSettings(), {{"software_version", "test"}}, opt);
    for (long i = 0; i < 12; ++i) {
      frames.push_back(randomFrame(i * 2, type, rng));  // gaps in the index are kept
      ASSERT_TRUE(w.push(frames.back()));
    }
    w.finish({{"pairs", 12}});
    EXPECT_EQ(w.written(), 12);
    EXPECT_EQ(w.dropped(), 0);
  }
  const Recording rec = readRecording(dir);
  ASSERT_EQ(rec.frames.size(), 12u);
  EXPECT_FALSE(rec.mixed);
  EXPECT_EQ(rec.session["source"], "synthetic:test");
  EXPECT_EQ(rec.session["timestamps"], "device");
  EXPECT_EQ(rec.session["frames_written"], 12);
  EXPECT_EQ(rec.frames[3].left, dir / ("left/000006." + format));

  auto replay = makeReplaySource(dir, {});
  replay->start();
  for (const auto& f : frames) {
    PopResult r = replay->pop(std::chrono::milliseconds(100));
    ASSERT_EQ(r.status, PopStatus::Frame);
    EXPECT_EQ(r.frame.index, f.index);
    EXPECT_EQ(r.frame.t_left_ns, f.t_left_ns);
    EXPECT_EQ(r.frame.t_right_ns, f.t_right_ns);
    expectSame(r.frame.left, f.left);
    expectSame(r.frame.right, f.right);
  }
  EXPECT_EQ(replay->pop(std::chrono::milliseconds(10)).status, PopStatus::End);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Formats, RecordingRoundTrip,
                         ::testing::Values(std::make_tuple(std::string("png"), CV_8UC1),
                                           std::make_tuple(std::string("png"), CV_16UC1),
                                           std::make_tuple(std::string("pgm"), CV_8UC1),
                                           std::make_tuple(std::string("pgm"), CV_16UC1)));

TEST(Recording, MixedRecordingKeepsTheRawFrameAndReplaysItsFields) {
  const fs::path dir = freshDir("mixed");
  cv::Mat mixed(10, 8, CV_8UC1);
  for (int r = 0; r < mixed.rows; ++r) mixed.row(r).setTo(r);
  {
    CaptureSettings s;
    s.source = "v4l2-mixed:/dev/video0";
    s.mixed = true;
    s.swap_fields = true;
    RecordingWriter w(dir, s, nullptr);
    StereoFrame f;
    f.index = 0;
    f.mixed = mixed;
    f.t_left_ns = f.t_right_ns = 42;
    w.push(f);
  }
  const Recording rec = readRecording(dir);
  ASSERT_TRUE(rec.mixed);
  ASSERT_EQ(rec.frames.size(), 1u);
  EXPECT_EQ(rec.frames[0].t_ns, 42);
  auto replay = makeReplaySource(dir, {});
  replay->start();
  PopResult r = replay->pop(std::chrono::milliseconds(100));
  ASSERT_EQ(r.status, PopStatus::Frame);
  expectSame(r.frame.mixed, mixed);
  // session.json says swap_fields: the left field is the odd rows.
  EXPECT_EQ(r.frame.left.at<uchar>(0, 0), 1);
  EXPECT_EQ(r.frame.right.at<uchar>(2, 0), 4);
  fs::remove_all(dir);
}

TEST(Recording, ACutOffRecordingIsReadableUpToItsLastRow) {
  const fs::path dir = freshDir("cut");
  cv::RNG rng(3);
  {
    RecordingWriter w(dir, stereoSettings(), nullptr);
    for (long i = 0; i < 5; ++i) w.push(randomFrame(i, CV_8UC1, rng));
  }
  // What a writer stopped mid-frame leaves: the next frame's image half written under
  // its temporary name, and its row partly appended without the newline.
  {
    std::ofstream part(dir / "left/000005.png.part", std::ios::binary);
    part << "\x89PNG\r\n";
    std::ofstream csv(dir / "frames.csv", std::ios::app | std::ios::binary);
    csv << "5,1765000000290123456,17650000";
  }
  const Recording rec = readRecording(dir);
  ASSERT_EQ(rec.frames.size(), 5u);
  auto replay = makeReplaySource(dir, {});
  replay->start();
  int n = 0;
  while (replay->pop(std::chrono::milliseconds(10)).status == PopStatus::Frame) ++n;
  EXPECT_EQ(n, 5);
  fs::remove_all(dir);
}

// The host's clock set back 5 s while recording (an NTP step): the recording stays
// readable, the step is named, and a realtime replay neither fast-forwards the frames
// after the step nor waits for the lost 5 s: it keeps their 60 ms spacing.
TEST(Recording, ARealtimeReplayKeepsItsPaceAcrossAClockStepBack) {
  const fs::path dir = freshDir("clock_step");
  cv::RNG rng(5);
  const std::int64_t t0 = 1'765'000'000'000'000'000LL, step = 60'000'000;
  const std::int64_t times[] = {t0, t0 + step, t0 - 5'000'000'000LL, t0 - 5'000'000'000LL + step,
                                t0 - 5'000'000'000LL + 2 * step};
  {
    RecordingWriter w(dir, stereoSettings(), nullptr);
    for (long i = 0; i < 5; ++i) {
      StereoFrame f = randomFrame(i, CV_8UC1, rng);
      f.t_left_ns = f.t_right_ns = times[i];
      w.push(f);
    }
  }
  const Recording rec = readRecording(dir);
  ASSERT_EQ(rec.frames.size(), 5u);
  ASSERT_EQ(rec.clock_steps.size(), 2u);  // both columns, at frame 2
  EXPECT_EQ(rec.clock_steps[0].index, 2);
  EXPECT_NEAR(rec.clock_steps[0].seconds(), -5.06, 1e-9);
  auto replay = makeReplaySource(dir, {.realtime = true});
  replay->start();
  std::vector<std::chrono::steady_clock::time_point> at;
  for (int tries = 0; tries < 400 && at.size() < 5; ++tries) {
    const PopResult r = replay->pop(std::chrono::milliseconds(20));
    if (r.status == PopStatus::Frame) at.push_back(std::chrono::steady_clock::now());
    if (r.status == PopStatus::End) break;
  }
  ASSERT_EQ(at.size(), 5u);
  auto ms = [&](int a, int b) { return std::chrono::duration<double, std::milli>(at[b] - at[a]).count(); };
  EXPECT_GE(ms(0, 1), 50);  // paced before the step,
  EXPECT_LT(ms(1, 2), 50);  // the step's frame at once,
  EXPECT_GE(ms(2, 3), 50);  // and paced after it again,
  EXPECT_GE(ms(3, 4), 50);
  EXPECT_LT(ms(0, 4), 2000);  // not 5 s late
  fs::remove_all(dir);
}

// What a recording lost, as its writer kept it in session.json, is what readers warn of
// before measuring: the right camera away 0.5 s and back, then the left one lost for good.
TEST(Recording, ItsLossesAreWarnedOfWhenRead) {
  const fs::path dir = freshDir("losses");
  cv::RNG rng(7);
  {
    RecordingWriter w(dir, stereoSettings(), nullptr);
    LossLog log(w.startNs(), 10.0);
    const std::int64_t t0 = w.startNs();
    auto at = [&](double s) { return t0 + static_cast<std::int64_t>(s * 1e9); };
    for (long i = 0; i < 12; ++i) {
      StereoFrame f = randomFrame(i, CV_8UC1, rng);
      f.t_left_ns = f.t_right_ns = at(0.1 * i + (i >= 5 ? 0.5 : 0.0));
      if (i == 5) log.event({SourceEvent::Kind::CameraBack, "right camera (fake-2)", "back", at(0.85), "right"});
      w.push(f);
      log.pair(f);
      if (i == 4) log.event({SourceEvent::Kind::CameraLost, "right camera (fake-2)", "gone", at(0.45), "right"});
    }
    log.event({SourceEvent::Kind::CameraLost, "left camera (fake-1)", "gone", at(1.7), "left"});
    w.finish(log.toJson(at(2.0)));
  }
  const std::vector<Warning> w = recordingWarnings(readRecording(dir));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].code, "camera_gap");
  EXPECT_EQ(w[0].message.rfind("the right camera (fake-2) was lost 0.45 s into the recording (", 0), 0u) << w[0].message;
  EXPECT_NE(w[0].message.find("came back: no pairs for 0.60 s (5 pairs missed)"), std::string::npos) << w[0].message;
  EXPECT_EQ(w[1].code, "camera_lost");
  EXPECT_NE(w[1].message.find("did not come back: 12 pairs before it, none after; the recording is incomplete"),
            std::string::npos)
      << w[1].message;
  // A recording that lost nothing says nothing.
  const fs::path clean = freshDir("no_losses");
  {
    RecordingWriter writer(clean, stereoSettings(), nullptr);
    LossLog log(writer.startNs(), 10.0);
    for (long i = 0; i < 3; ++i) writer.push(randomFrame(i, CV_8UC1, rng));
    writer.finish(log.toJson(writer.startNs()));
  }
  EXPECT_TRUE(recordingWarnings(readRecording(clean)).empty());
  fs::remove_all(dir);
  fs::remove_all(clean);
}

TEST(Recording, AFullQueueDropsNewFramesAndCountsThem) {
  const fs::path dir = freshDir("full");
  cv::RNG rng(5);
  long accepted = 0, refused = 0;
  {
    RecordingOptions opt;
    opt.queue_capacity = 1;
    opt.png_compression = 9;  // slow on purpose
    RecordingWriter w(dir, stereoSettings(), nullptr, opt);
    for (long i = 0; i < 40; ++i) {
      StereoFrame f = randomFrame(i, CV_8UC1, rng);
      f.left = cv::Mat(600, 800, CV_8UC1);
      f.right = cv::Mat(600, 800, CV_8UC1);
      rng.fill(f.left, cv::RNG::UNIFORM, 0, 256);
      rng.fill(f.right, cv::RNG::UNIFORM, 0, 256);
      (w.push(f) ? accepted : refused)++;
    }
    w.finish();
    EXPECT_EQ(w.dropped(), refused);
    EXPECT_EQ(w.written(), accepted);
  }
  EXPECT_GT(refused, 0);
  const Recording rec = readRecording(dir);
  ASSERT_EQ(static_cast<long>(rec.frames.size()), accepted);
  // The rows that are there are whole frames, in order; the gaps show in the index.
  for (std::size_t i = 1; i < rec.frames.size(); ++i) EXPECT_GT(rec.frames[i].index, rec.frames[i - 1].index);
  for (const auto& f : rec.frames) EXPECT_FALSE(cv::imread(f.right.string(), cv::IMREAD_UNCHANGED).empty());
  EXPECT_EQ(rec.session["frames_dropped_by_writer"], refused);
  fs::remove_all(dir);
}

TEST(Recording, RefusesAFolderThatHoldsSomething) {
  const fs::path dir = freshDir("busy");
  fs::create_directories(dir);
  writeFileAtomic(dir / "x.txt", "x");
  EXPECT_THROW(RecordingWriter(dir, stereoSettings(), nullptr), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fslab
