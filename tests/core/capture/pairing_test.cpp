// Stereo pairing by timestamp: every case below has a known right answer (which frames
// pair, which are dropped, the skew).
#include "core/capture/pairing.h"

#include <gtest/gtest.h>

namespace fslab {
namespace {

MonoFrame frameAt(std::int64_t t_ns, int tag) {
  MonoFrame f;
  f.t_ns = t_ns;
  f.image = cv::Mat(1, 1, CV_8UC1, cv::Scalar(tag));
  return f;
}

constexpr std::int64_t kMs = 1'000'000;

TEST(StereoPairer, PairsFramesWithinToleranceAndReportsSkew) {
  StereoPairer p({2 * kMs, 16});
  // Right lags by 0.3, 0.1, 1.2 ms.
  const std::int64_t lag[] = {300'000, 100'000, 1'200'000};
  for (int i = 0; i < 3; ++i) {
    p.push(Side::Left, frameAt(i * 33 * kMs, i));
    p.push(Side::Right, frameAt(i * 33 * kMs + lag[i], 100 + i));
  }
  for (int i = 0; i < 3; ++i) {
    auto pair = p.next();
    ASSERT_TRUE(pair);
    EXPECT_EQ(pair->first.image.at<uchar>(0), i);
    EXPECT_EQ(pair->second.image.at<uchar>(0), 100 + i);
  }
  EXPECT_FALSE(p.next());
  EXPECT_EQ(p.pairs(), 3);
  EXPECT_EQ(p.unpaired(Side::Left), 0);
  EXPECT_EQ(p.skewMaxNs(), 1'200'000);
  EXPECT_DOUBLE_EQ(p.skewMeanNs(), 1'600'000.0 / 3);
}

TEST(StereoPairer, DropsTheFrameWhosePartnerIsMissing) {
  StereoPairer p({2 * kMs, 16});
  // Left frame 1 never arrives: right frame 1 is unpaired; 0 and 2 pair.
  p.push(Side::Left, frameAt(0, 0));
  p.push(Side::Left, frameAt(66 * kMs, 2));
  p.push(Side::Right, frameAt(0, 10));
  p.push(Side::Right, frameAt(33 * kMs, 11));
  p.push(Side::Right, frameAt(66 * kMs, 12));
  auto a = p.next(), b = p.next();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->second.image.at<uchar>(0), 10);
  EXPECT_EQ(b->first.image.at<uchar>(0), 2);
  EXPECT_EQ(b->second.image.at<uchar>(0), 12);
  EXPECT_EQ(p.unpaired(Side::Right), 1);
  EXPECT_EQ(p.unpaired(Side::Left), 0);
  EXPECT_EQ(p.pairs(), 2);
}

TEST(StereoPairer, FramesOutsideToleranceNeverPair) {
  StereoPairer p({1 * kMs, 16});
  p.push(Side::Left, frameAt(0, 0));
  p.push(Side::Right, frameAt(3 * kMs, 1));  // 3 ms apart: left is older, dropped
  EXPECT_FALSE(p.next());
  EXPECT_EQ(p.unpaired(Side::Left), 1);
  p.push(Side::Left, frameAt(3 * kMs + 500'000, 2));
  auto pair = p.next();
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->first.image.at<uchar>(0), 2);
  EXPECT_EQ(p.skewMaxNs(), 500'000);
}

TEST(StereoPairer, WaitsForALateCameraThenBoundsWhatWaits) {
  StereoPairer p({2 * kMs, 4});
  // The right camera delivers later than the left (latency) but the same instants.
  for (int i = 0; i < 3; ++i) p.push(Side::Left, frameAt(i * 10 * kMs, i));
  for (int i = 0; i < 3; ++i) p.push(Side::Right, frameAt(i * 10 * kMs, i));
  EXPECT_EQ(p.pairs(), 3);
  // Now the right camera goes silent: only 4 left frames wait, older ones are dropped.
  for (int i = 3; i < 13; ++i) p.push(Side::Left, frameAt(i * 10 * kMs, i));
  EXPECT_EQ(p.unpaired(Side::Left), 6);
  p.flush();
  EXPECT_EQ(p.unpaired(Side::Left), 10);
}

TEST(StereoPairer, KeepsTimeOrderForAFrameDeliveredLate) {
  StereoPairer p({1 * kMs, 16});
  p.push(Side::Left, frameAt(20 * kMs, 2));
  p.push(Side::Left, frameAt(10 * kMs, 1));
  p.push(Side::Right, frameAt(10 * kMs, 11));
  p.push(Side::Right, frameAt(20 * kMs, 12));
  auto a = p.next(), b = p.next();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->first.image.at<uchar>(0), 1);
  EXPECT_EQ(b->first.image.at<uchar>(0), 2);
}

TEST(FramesMissedBetween, CountsGapsAndGigeWrap) {
  EXPECT_EQ(framesMissedBetween(10, 11, true), 0u);
  EXPECT_EQ(framesMissedBetween(10, 14, true), 3u);
  // GigE block ids skip 0: 65535 -> 1 is consecutive, 65534 -> 2 misses 65535 and 1.
  EXPECT_EQ(framesMissedBetween(65535, 1, true), 0u);
  EXPECT_EQ(framesMissedBetween(65534, 2, true), 2u);
  // A counter that restarts (camera reconnected) is not a gap.
  EXPECT_EQ(framesMissedBetween(500, 3, true), 0u);
  EXPECT_EQ(framesMissedBetween(500, 3, false), 0u);
}

TEST(FramesMissedBetween, AGigeIdFarAheadIsADiscontinuityNotLostFrames) {
  // Seen live: a few broken frames at stream start, then "65 400 missed".
  EXPECT_EQ(framesMissedBetween(134, 65535, true), 0u);
  EXPECT_EQ(framesMissedBetween(1, 40000, true), 0u);
  // Up to half the id range ahead is still a gap (a long outage, counted).
  EXPECT_EQ(framesMissedBetween(1, 30000, true), 29998u);
  // Wider counters (V4L2 sequence, GenTL 64-bit ids) have no such range.
  EXPECT_EQ(framesMissedBetween(1, 40000, false), 39998u);
}

TEST(FramesMissedBetween, ALateFrameIsNoGapAcrossTheWrapEither) {
  // Just after the wrap a late frame from before it arrives: not 65 000 missed frames.
  EXPECT_TRUE(isLateFrame(5, 65530, true));
  EXPECT_EQ(framesMissedBetween(5, 65530, true), 0u);
  EXPECT_TRUE(isLateFrame(10, 9, false));
  EXPECT_TRUE(isLateFrame(10, 10, true));  // a repeated id
  EXPECT_FALSE(isLateFrame(10, 11, true));
  // Far back is a restarted counter, which becomes the new last id.
  EXPECT_FALSE(isLateFrame(500, 3, true));
  EXPECT_FALSE(isLateFrame(5, 30000, true));
  EXPECT_EQ(framesMissedBetween(5, 30000, true), 29994u);
  // 64-bit counters (USB3 Vision, V4L2 sequence) do not wrap.
  EXPECT_FALSE(isLateFrame(5, 65530, false));
}

}  // namespace
}  // namespace fslab
