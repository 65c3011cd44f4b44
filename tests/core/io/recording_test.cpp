// readRecording on hand-edited frames.csv files: each row that breaks the recording
// folder's rules (spec, "Recording folder") is refused with the file, the line and the
// problem; the rows a writer produces are read as written.
#include "core/io/recording.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/input_error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using testing::errorOf;

class RecordingReader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(FSLAB_BINARY_DIR) / "io_recording_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  // frames.csv with the stereo header and `rows`.
  std::string readWith(const std::string& rows, const char* header = "index,t_left_ns,t_right_ns,left,right") {
    std::ofstream(dir_ / "frames.csv") << header << "\n" << rows;
    return errorOf([&] { readRecording(dir_); });
  }
  std::string csv() const { return (dir_ / "frames.csv").string(); }
  fs::path dir_;
};

const char* kGood =
    "0,1000,1001,left/000000.png,right/000000.png\n"
    "1,2000,2002,left/000001.png,right/000001.png\n"
    "5,2000,3000,left/000005.png,right/000005.png\n";  // a gap; equal times are kept

TEST_F(RecordingReader, ReadsTheRowsAWriterWrites) {
  ASSERT_EQ(readWith(kGood), "");
  const Recording rec = readRecording(dir_);
  ASSERT_EQ(rec.frames.size(), 3u);
  EXPECT_EQ(rec.frames[2].index, 5);
  EXPECT_EQ(rec.frames[2].t_left_ns, 2000);
  EXPECT_EQ(rec.frames[2].t_right_ns, 3000);
  EXPECT_EQ(rec.frames[1].left, dir_ / "left/000001.png");
  EXPECT_EQ(rec.frames[1].right, dir_ / "right/000001.png");
}

TEST_F(RecordingReader, RefusesRepeatedAndDecreasingIndices) {
  EXPECT_EQ(readWith(std::string(kGood) + "5,4000,4000,left/a.png,right/a.png\n"),
            csv() + ": line 5: index: 5 appears twice (also line 4)");
  EXPECT_EQ(readWith("3,1,1,l.png,r.png\n2,2,2,l.png,r.png\n"),
            csv() + ": line 3: index: 2 after 3 on line 2 (indices increase)");
}

TEST_F(RecordingReader, RefusesIndicesOutOfRange) {
  EXPECT_EQ(readWith("-1,1,1,l.png,r.png\n"), csv() + ": line 2: index: -1 is not in 0..999999999999999");
  EXPECT_EQ(readWith("9200000000000000000,1,1,l.png,r.png\n"),
            csv() + ": line 2: index: 9200000000000000000 is not in 0..999999999999999");
  EXPECT_EQ(readWith("99999999999999999999,1,1,l.png,r.png\n"),
            csv() + ": line 2: index: not an integer: '99999999999999999999'");
  EXPECT_EQ(readWith("999999999999999,1,1,l.png,r.png\n"), "");
}

TEST_F(RecordingReader, RefusesNegativeTime) {
  EXPECT_EQ(readWith("0,-5,1,l.png,r.png\n"),
            csv() + ": line 2: t_left_ns: -5 is negative (ns since the Unix epoch)");
  EXPECT_EQ(readWith("0,10,m.png\n1,-9,m.png\n", "index,t_ns,mixed"),
            csv() + ": line 3: t_ns: -9 is negative (ns since the Unix epoch)");
}

// A clock set back while recording (NTP) or a camera's clock that restarted after a loss:
// the frames are kept in their recorded order and each step is named, as a warning.
TEST_F(RecordingReader, KeepsFramesAcrossAClockStepAndNamesIt) {
  ASSERT_EQ(readWith("0,2000,2000,l.png,r.png\n1,1999,2001,l.png,r.png\n2,3000,1000,l.png,r.png\n"
                     "3,3001,1001,l.png,r.png\n"),
            "");
  const Recording rec = readRecording(dir_);
  ASSERT_EQ(rec.frames.size(), 4u);
  EXPECT_EQ(rec.frames[1].t_left_ns, 1999);
  ASSERT_EQ(rec.clock_steps.size(), 2u);
  EXPECT_EQ(rec.clock_steps[0].index, 1);
  EXPECT_EQ(rec.clock_steps[0].column, "t_left_ns");
  EXPECT_EQ(rec.clock_steps[0].from_ns, 2000);
  EXPECT_EQ(rec.clock_steps[0].to_ns, 1999);
  EXPECT_EQ(rec.clock_steps[1].index, 2);
  EXPECT_EQ(rec.clock_steps[1].column, "t_right_ns");
  EXPECT_DOUBLE_EQ(rec.clock_steps[1].seconds(), -1001e-9);
  const std::vector<Warning> w = recordingWarnings(rec);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[1].code, "clock_step");
  EXPECT_EQ(w[1].frame, 2);
  EXPECT_EQ(warningLine(w[1]).rfind("frame 2: warning clock_step: t_right_ns went back 0.000 s (from 2001 to 1000 ns)", 0),
            0u)
      << warningLine(w[1]);

  ASSERT_EQ(readWith("0,10,m.png\n1,9,m.png\n", "index,t_ns,mixed"), "");
  const Recording mixed = readRecording(dir_);
  ASSERT_EQ(mixed.clock_steps.size(), 1u);
  EXPECT_EQ(mixed.clock_steps[0].column, "t_ns");
  // A steady clock: no steps, no warnings.
  ASSERT_EQ(readWith("0,10,10,l.png,r.png\n1,10,11,l.png,r.png\n"), "");
  EXPECT_TRUE(readRecording(dir_).clock_steps.empty());
}

TEST_F(RecordingReader, RefusesImagePathsOutsideTheFolder) {
  EXPECT_EQ(readWith("0,1,1,/etc/passwd,r.png\n"),
            csv() + ": line 2: left: '/etc/passwd' is absolute; image paths are relative to the folder");
  EXPECT_EQ(readWith("0,1,1,l.png,../../etc/passwd\n"),
            csv() + ": line 2: right: '../../etc/passwd' leaves the recording folder ('..')");
  EXPECT_EQ(readWith("0,1,left/../../x.png\n", "index,t_ns,mixed"),
            csv() + ": line 2: mixed: 'left/../../x.png' leaves the recording folder ('..')");
  EXPECT_EQ(readWith("0,1,1,,r.png\n"), csv() + ": line 2: left: empty image path");
  // A name that merely starts with dots is inside the folder.
  EXPECT_EQ(readWith("0,1,1,left/..hidden.png,r.png\n"), "");
}

// --frames A:B for shards: frames.csv indices, B not included, either end open.
TEST(FrameRange, ParsesHalfOpenRangesOfIndices) {
  const FrameRange r = parseFrameRange("10:20", "--frames");
  EXPECT_FALSE(r.contains(9));
  EXPECT_TRUE(r.contains(10));
  EXPECT_TRUE(r.contains(19));
  EXPECT_FALSE(r.contains(20));
  EXPECT_EQ(r.text(), "10:20");
  EXPECT_TRUE(parseFrameRange("5:", "--frames").contains(999'999));
  EXPECT_FALSE(parseFrameRange(":5", "--frames").contains(5));
  EXPECT_TRUE(parseFrameRange(":", "--frames").contains(0));
}

TEST(FrameRange, RefusesWhatIsNotARange) {
  EXPECT_EQ(errorOf([] { parseFrameRange("10", "--frames"); }),
            "--frames 10: expected A:B (frames.csv indices, B not included; either may be left out)");
  EXPECT_EQ(errorOf([] { parseFrameRange("1:2:3", "--frames"); }),
            "--frames 1:2:3: expected A:B (frames.csv indices, B not included; either may be left out)");
  for (const char* bad : {"-1:5", "+1:5", "a:5", "1.5:5", " 1:5", "1e3:5"}) {
    EXPECT_EQ(errorOf([&] { parseFrameRange(bad, "--frames"); }),
              std::string("--frames ") + bad + ": A must be a whole number from 0 to 999999999999999")
        << bad;
  }
  EXPECT_EQ(errorOf([] { parseFrameRange("0:99999999999999999999", "--frames"); }),
            "--frames 0:99999999999999999999: B must be a whole number from 0 to 999999999999999");
  EXPECT_EQ(errorOf([] { parseFrameRange("7:7", "--frames"); }), "--frames 7:7: B must be after A (B is not included)");
  EXPECT_EQ(errorOf([] { parseFrameRange("8:7", "--frames"); }), "--frames 8:7: B must be after A (B is not included)");
}

TEST_F(RecordingReader, SelectsTheFramesOfARangeAndNamesAnEmptyOne) {
  ASSERT_EQ(readWith(kGood), "");  // indices 0, 1, 5
  Recording rec = readRecording(dir_);
  selectFrames(&rec, parseFrameRange("1:6", "--frames"), "--frames");
  ASSERT_EQ(rec.frames.size(), 2u);
  EXPECT_EQ(rec.frames[0].index, 1);
  EXPECT_EQ(rec.frames[1].index, 5);
  // Shards that cover the indices once, put together, are the whole recording.
  std::vector<long> together;
  for (const char* shard : {":1", "1:5", "5:"}) {
    Recording part = readRecording(dir_);
    selectFrames(&part, parseFrameRange(shard, "--frames"), "--frames");
    for (const RecordingFrame& f : part.frames) together.push_back(f.index);
  }
  EXPECT_EQ(together, (std::vector<long>{0, 1, 5}));

  Recording gap = readRecording(dir_);
  EXPECT_EQ(errorOf([&] { selectFrames(&gap, parseFrameRange("2:5", "--frames"), "--frames"); }),
            "--frames 2:5: " + csv() + " has no frame in it (its frames are 0 to 5)");
}

}  // namespace
}  // namespace fslab
