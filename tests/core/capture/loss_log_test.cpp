// The loss log of a recording, fed events and pairs with known times: a camera lost and
// not back (pairs before it, the pairs still queued when the loss was noticed, the
// periods missed up to the end), a camera that came back (the gap from the last pair
// before to the first after, in frame periods), a second loss before any pair came back,
// an unknown frame rate, and the JSON session.json keeps.
#include <gtest/gtest.h>

#include "core/capture/loss_log.h"
#include "core/capture/recording_writer.h"

namespace fslab {
namespace {

constexpr std::int64_t kStart = 1'800'000'000'000'000'000;  // ns since the epoch
constexpr std::int64_t kPeriod = 33'333'333;                  // 30 fps
constexpr double kFps = 1e9 / kPeriod;

StereoFrame pairAt(std::int64_t t) {
  StereoFrame f;
  f.t_left_ns = t;
  f.t_right_ns = t + 1000;
  return f;
}

SourceEvent event(SourceEvent::Kind kind, std::int64_t t, const std::string& role = "right") {
  return {kind, role + " camera (Aravis-Fake-GV02)", "a message", t, role};
}

// Pairs k = first..last-1 at kStart + 100 ms + k periods.
std::int64_t tOf(long k) { return kStart + 100'000'000 + k * kPeriod; }
void feed(LossLog& log, long first, long last) {
  for (long k = first; k < last; ++k) log.pair(pairAt(tOf(k)));
}

TEST(LossLog, NoLossIsComplete) {
  LossLog log(kStart, kFps);
  feed(log, 0, 30);
  EXPECT_EQ(log.outcome(), RecordingOutcome::Complete);
  const auto j = log.toJson(tOf(40));
  EXPECT_EQ(j["outcome"], "complete");
  EXPECT_TRUE(j["gaps"].empty());
  EXPECT_TRUE(log.describe(tOf(40), true).empty());
}

TEST(LossLog, ACameraNotBackNamesItWhenAndThePairsBefore) {
  LossLog log(kStart, kFps);
  feed(log, 0, 60);
  // Noticed 1 s after its last frame; two pairs made before were still queued.
  const std::int64_t noticed = tOf(61) + 1'000'000'000;
  log.event(event(SourceEvent::Kind::CameraLost, noticed));
  EXPECT_EQ(log.outcome(), RecordingOutcome::CameraLost);
  feed(log, 60, 62);
  EXPECT_EQ(log.pairs(), 62);
  const std::int64_t end = kStart + 30'000'000'000;
  EXPECT_NEAR(log.awaySeconds(end), (end - noticed) / 1e9, 1e-9);

  ASSERT_EQ(log.gaps().size(), 1u);
  const CameraGap& g = log.gaps()[0];
  EXPECT_EQ(g.role, "right");
  EXPECT_EQ(g.pairs_before, 62);
  EXPECT_EQ(g.from_ns, tOf(61));
  EXPECT_FALSE(g.back());
  // Periods after the last pair up to the end: floor((end - from) / period).
  EXPECT_EQ(log.pairsMissed(g, end), (end - tOf(61)) / kPeriod);

  const auto j = log.toJson(end);
  EXPECT_EQ(j["outcome"], "camera_lost");
  EXPECT_NEAR(j["frame_rate"].get<double>(), 30.0, 1e-6);
  const auto& gj = j["gaps"][0];
  EXPECT_EQ(gj["role"], "right");
  EXPECT_EQ(gj["camera"], "right camera (Aravis-Fake-GV02)");
  EXPECT_EQ(gj["pairs_before"], 62);
  EXPECT_EQ(gj["lost_at"], isoTimeUtc(noticed));
  EXPECT_NEAR(gj["lost_after_s"].get<double>(), (noticed - kStart) / 1e9, 1e-9);
  EXPECT_NEAR(gj["from_s"].get<double>(), (tOf(61) - kStart) / 1e9, 1e-9);
  EXPECT_TRUE(gj["back_at"].is_null());
  EXPECT_TRUE(gj["to"].is_null());
  EXPECT_NEAR(gj["duration_s"].get<double>(), (end - tOf(61)) / 1e9, 1e-9);
  EXPECT_EQ(gj["pairs_missed"], (end - tOf(61)) / kPeriod);

  const auto lines = log.describe(end, true);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("right camera (Aravis-Fake-GV02) lost at 3.13 s (" + isoTimeUtc(noticed) + ")"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[0].find("did not come back: 62 pairs before it (the last at 2.13 s)"), std::string::npos)
      << lines[0];
  EXPECT_NE(log.describe(end, false)[0].find("not back yet"), std::string::npos);
}

TEST(LossLog, ACameraBackLeavesAGapFromTheLastPairToTheFirstAfter) {
  LossLog log(kStart, kFps);
  feed(log, 0, 60);
  log.event(event(SourceEvent::Kind::CameraLost, tOf(89)));
  log.event(event(SourceEvent::Kind::CameraBack, tOf(200)));
  EXPECT_EQ(log.outcome(), RecordingOutcome::Gaps);
  EXPECT_EQ(log.awaySeconds(tOf(300)), 0.0);
  // Back, no pair yet: the gap runs to now.
  EXPECT_EQ(log.pairsMissed(log.gaps()[0], tOf(203)), 203 - 59);
  feed(log, 205, 230);  // pairs resume at frame 205: frames 60..204 were missed
  const CameraGap& g = log.gaps()[0];
  EXPECT_EQ(g.to_ns, tOf(205));
  EXPECT_EQ(g.pairs_before, 60);
  EXPECT_EQ(log.pairsMissed(g, tOf(400)), 205 - 60);
  const auto j = log.toJson(tOf(230));
  EXPECT_EQ(j["outcome"], "gaps");
  EXPECT_EQ(j["gaps"][0]["pairs_missed"], 145);
  EXPECT_NEAR(j["gaps"][0]["duration_s"].get<double>(), (tOf(205) - tOf(59)) / 1e9, 1e-9);
  EXPECT_NEAR(j["gaps"][0]["to_s"].get<double>(), (tOf(205) - kStart) / 1e9, 1e-9);
  EXPECT_NEAR(j["gaps"][0]["back_after_s"].get<double>(), (tOf(200) - kStart) / 1e9, 1e-9);
  const std::string line = log.describe(tOf(230), true)[0];
  EXPECT_NE(line.find("back at 6.77 s: a gap of 4.87 s from 2.07 s to 6.93 s, 145 pairs missed, 60 pairs before it"),
            std::string::npos)
      << line;
}

TEST(LossLog, LostAgainBeforeAPairCameBackIsTheSameGap) {
  LossLog log(kStart, kFps);
  feed(log, 0, 10);
  log.event(event(SourceEvent::Kind::CameraLost, tOf(40)));
  log.event(event(SourceEvent::Kind::CameraBack, tOf(50)));
  log.event(event(SourceEvent::Kind::CameraLost, tOf(80)));
  EXPECT_EQ(log.outcome(), RecordingOutcome::CameraLost);
  log.event(event(SourceEvent::Kind::CameraBack, tOf(120)));
  feed(log, 125, 130);
  ASSERT_EQ(log.gaps().size(), 1u);
  EXPECT_EQ(log.pairsMissed(log.gaps()[0], 0), 125 - 10);
  // A later loss of the other camera is a gap of its own.
  log.event(event(SourceEvent::Kind::CameraLost, tOf(160), "left"));
  ASSERT_EQ(log.gaps().size(), 2u);
  EXPECT_EQ(log.gaps()[1].role, "left");
  EXPECT_EQ(log.gaps()[1].pairs_before, 15);
  EXPECT_EQ(log.outcome(), RecordingOutcome::CameraLost);
}

TEST(LossLog, LostBeforeAnyPairCountsFromTheStartAndAnUnknownRateGivesNoCount) {
  LossLog log(kStart, 0);
  log.event(event(SourceEvent::Kind::CameraLost, kStart + 1'500'000'000, "mixed"));
  ASSERT_EQ(log.gaps().size(), 1u);
  EXPECT_EQ(log.gaps()[0].from_ns, kStart);
  EXPECT_EQ(log.gaps()[0].pairs_before, 0);
  const auto j = log.toJson(kStart + 4'000'000'000);
  EXPECT_TRUE(j["frame_rate"].is_null());
  EXPECT_TRUE(j["gaps"][0]["pairs_missed"].is_null());
  EXPECT_EQ(j["gaps"][0]["role"], "mixed");
  const std::string line = log.describe(kStart + 4'000'000'000, true)[0];
  EXPECT_NE(line.find("0 pairs before it, none after"), std::string::npos) << line;
  EXPECT_EQ(line.find("pairs missed"), std::string::npos) << line;
  // Warnings are not losses.
  log.event({SourceEvent::Kind::Warning, "", "something", kStart, ""});
  EXPECT_EQ(log.gaps().size(), 1u);
}

}  // namespace
}  // namespace fslab
