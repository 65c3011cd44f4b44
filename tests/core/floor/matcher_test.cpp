// The bidirectional matcher against a direct transcription of seed 000 section IV.A
// (loops over patches, no running sums) and against known shifts.
#include "core/floor/matcher.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace fslab {
namespace {

cv::Mat randomTexture(int w, int h, unsigned seed) {
  cv::Mat noise(h, w, CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.2);
  cv::normalize(noise, noise, 20, 235, cv::NORM_MINMAX);
  cv::Mat out;
  noise.convertTo(out, CV_8U);
  return out;
}

// The right image: left content shifted by `disp(u)` px (right(u + d) = left(u)).
cv::Mat shifted(const cv::Mat& left, const std::function<double(int, int)>& disp) {
  cv::Mat mapx(left.size(), CV_32F), mapy(left.size(), CV_32F);
  for (int v = 0; v < left.rows; ++v)
    for (int u = 0; u < left.cols; ++u) {
      mapx.at<float>(v, u) = static_cast<float>(u - disp(u, v));
      mapy.at<float>(v, u) = static_cast<float>(v);
    }
  cv::Mat right;
  cv::remap(left, right, mapx, mapy, cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return right;
}

double patchSsd(const cv::Mat& l, const cv::Mat& r, int ul, int ur, int v, int half) {
  double s = 0;
  for (int y = v - half; y <= v + half; ++y)
    for (int x = -half; x <= half; ++x) {
      const double d = double(l.at<uchar>(y, ul + x)) - double(r.at<uchar>(y, ur + x));
      s += d * d;
    }
  return s / double((2 * half + 1) * (2 * half + 1));
}

// Section IV.A written out directly (integer disparities, ssd).
float referenceMatch(const cv::Mat& l, const cv::Mat& r, int u, int v, const MatchOptions& o) {
  const int half = o.patch_size / 2, D = o.search_range, w = l.cols;
  auto inside = [&](int x) { return x - half >= 0 && x + half < w; };
  int best = 0;
  double best_ssd = INFINITY;
  for (int d = -D; d <= D; ++d) {
    if (!inside(u + d)) continue;
    const double s = patchSsd(l, r, u, u + d, v, half);
    if (s < best_ssd) { best_ssd = s; best = d; }
  }
  if (!(best_ssd < o.corr_thresh)) return NAN;
  const int cand = u + best;
  int back = 0;
  double back_ssd = INFINITY;
  for (int d = -D; d <= D; ++d) {  // left pixel cand - d
    const int lu = cand - d;
    if (!inside(lu)) continue;
    const double s = patchSsd(l, r, lu, cand, v, half);
    if (s < back_ssd) { back_ssd = s; back = d; }
  }
  return back == best ? static_cast<float>(best) : NAN;
}

TEST(Matcher, EqualsDirectTranscriptionOfTheBidirectionalMatch) {
  const cv::Mat left = randomTexture(160, 90, 7);
  // Steps of different heights, and a flat, textureless band that must fail the threshold.
  cv::Mat right = shifted(left, [](int u, int) { return u < 60 ? 0.0 : (u < 110 ? 3.0 : -2.0); });
  right(cv::Rect(0, 60, 160, 30)).setTo(128);
  cv::Mat lcopy = left.clone();
  lcopy(cv::Rect(0, 60, 160, 30)).setTo(128);
  MatchOptions o;
  o.patch_size = 11;
  o.search_range = 5;
  o.corr_thresh = 50;
  o.subpixel = false;
  const cv::Mat valid(left.size(), CV_8U, cv::Scalar(255));
  const cv::Mat disp = matchBidirectional(lcopy, right, valid, valid, valid, o);
  int compared = 0, matched = 0;
  for (int v = 5; v < 85; v += 3) {
    for (int u = 5; u < 155; u += 2) {
      const float ref = referenceMatch(lcopy, right, u, v, o);
      const float got = disp.at<float>(v, u);
      ASSERT_EQ(std::isnan(ref), std::isnan(got)) << u << "," << v;
      if (!std::isnan(ref)) {
        ASSERT_EQ(ref, got) << u << "," << v;
        ++matched;
      }
      ++compared;
    }
  }
  EXPECT_GT(matched, compared / 3);
}

TEST(Matcher, RecoversKnownSubpixelShifts) {
  const cv::Mat left = randomTexture(200, 120, 3);
  const cv::Mat right = shifted(left, [](int u, int) { return u < 100 ? 1.3 : -2.6; });
  const cv::Mat valid(left.size(), CV_8U, cv::Scalar(255));
  for (MatchCost cost : {MatchCost::kSsd, MatchCost::kZssd, MatchCost::kZncc}) {
    MatchOptions o;
    o.patch_size = 15;
    o.search_range = 5;
    o.cost = cost;
    o.corr_thresh = cost == MatchCost::kZncc ? 0.8 : 200;
    const cv::Mat disp = matchBidirectional(left, right, valid, valid, valid, o);
    double err_sum = 0;
    int n = 0;
    for (int v = 10; v < 110; ++v)
      for (int u = 15; u < 185; ++u) {
        if (std::abs(u - 100) < 12) continue;  // patches straddling the step
        const float d = disp.at<float>(v, u);
        ASSERT_FALSE(std::isnan(d)) << matchCostName(cost) << " " << u << "," << v;
        const double truth = u < 100 ? 1.3 : -2.6;
        err_sum += std::abs(d - truth);
        ++n;
      }
    EXPECT_LT(err_sum / n, 0.1) << matchCostName(cost);
  }
}

TEST(Matcher, ZeroMeanCostsTolerateGainDifferences) {
  const cv::Mat left = randomTexture(160, 80, 11);
  cv::Mat right = shifted(left, [](int, int) { return 2.0; });
  right.convertTo(right, CV_8U, 1.15, 0);  // the right camera 15% brighter
  const cv::Mat valid(left.size(), CV_8U, cv::Scalar(255));
  MatchOptions o;
  o.patch_size = 15;
  o.search_range = 4;
  o.subpixel = false;
  auto matched = [&](MatchCost c, double thresh) {
    o.cost = c;
    o.corr_thresh = thresh;
    const cv::Mat d = matchBidirectional(left, right, valid, valid, valid, o);
    int good = 0;
    for (int v = 8; v < 72; ++v)
      for (int u = 12; u < 148; ++u) good += d.at<float>(v, u) == 2.0f;
    return good / double(64 * 136);
  };
  EXPECT_GT(matched(MatchCost::kZssd, 50), 0.99);
  EXPECT_GT(matched(MatchCost::kZncc, 0.9), 0.99);
  EXPECT_LT(matched(MatchCost::kSsd, 50), 0.5);  // plain SSD fails the threshold, as section V.B found
}

TEST(Matcher, NeverUsesInvalidPixelsAndHonoursSample) {
  const cv::Mat left = randomTexture(120, 80, 5);
  const cv::Mat right = shifted(left, [](int, int) { return 1.0; });
  cv::Mat lvalid(left.size(), CV_8U, cv::Scalar(255)), rvalid = lvalid.clone();
  rvalid(cv::Rect(50, 0, 10, 80)).setTo(0);
  MatchOptions o;
  o.patch_size = 9;
  o.search_range = 3;
  o.sample = 4;
  const cv::Mat d = matchBidirectional(left, right, lvalid, rvalid, lvalid, o);
  for (int v = 0; v < 80; ++v)
    for (int u = 0; u < 120; ++u) {
      const float x = d.at<float>(v, u);
      if (u % 4 || v % 4) { EXPECT_TRUE(std::isnan(x)); continue; }
      // A match would need a right patch overlapping the invalid band.
      if (std::isfinite(x)) {
        const int r = u + static_cast<int>(std::lround(x));
        EXPECT_TRUE(r + 4 < 50 || r - 4 >= 60) << u << "," << v;
      }
    }
}

// The AVX2 ssd kernel (used when the CPU has it) and the portable path give the same
// disparities, bit for bit, with unseen pixels, sampling and subpixel on and off.
TEST(Matcher, VectorisedKernelEqualsPortablePath) {
  const cv::Mat left = randomTexture(260, 140, 21);
  cv::Mat right = shifted(left, [](int u, int v) { return u < 90 ? 0.4 : (u < 170 ? 3.7 - 0.01 * v : -6.2); });
  right(cv::Rect(0, 100, 260, 12)).setTo(90);  // a textureless band: ties everywhere
  cv::Mat lvalid(left.size(), CV_8U, cv::Scalar(255)), rvalid = lvalid.clone();
  cv::circle(lvalid, {40, 30}, 9, cv::Scalar(0), cv::FILLED);
  cv::circle(rvalid, {200, 70}, 14, cv::Scalar(0), cv::FILLED);
  rvalid(cv::Rect(0, 0, 260, 3)).setTo(0);
  cv::Mat targets = lvalid.clone();
  targets(cv::Rect(120, 0, 7, 140)).setTo(0);
  struct Case { int patch, range, sample; bool subpixel; double thresh; };
  for (const Case& k : {Case{31, 10, 1, true, 50}, Case{31, 10, 1, false, 50}, Case{11, 5, 1, true, 120},
                        Case{9, 15, 3, true, 400}, Case{15, 3, 1, true, 1e9}, Case{3, 12, 1, false, 30}}) {
    MatchOptions o;
    o.patch_size = k.patch;
    o.search_range = k.range;
    o.sample = k.sample;
    o.subpixel = k.subpixel;
    o.corr_thresh = k.thresh;
    o.vectorised = false;
    const cv::Mat portable = matchBidirectional(left, right, lvalid, rvalid, targets, o);
    o.vectorised = true;
    const cv::Mat fast = matchBidirectional(left, right, lvalid, rvalid, targets, o);
    int matched = 0;
    for (int v = 0; v < left.rows; ++v)
      for (int u = 0; u < left.cols; ++u) {
        const float a = portable.at<float>(v, u), b = fast.at<float>(v, u);
        ASSERT_EQ(std::isnan(a), std::isnan(b)) << "patch " << k.patch << " at " << u << "," << v;
        if (!std::isnan(a)) {
          ASSERT_EQ(a, b) << "patch " << k.patch << " at " << u << "," << v;
          ++matched;
        }
      }
    EXPECT_GT(matched, 100) << "patch " << k.patch;
  }
}

TEST(Matcher, RejectsBadInput) {
  const cv::Mat a(50, 50, CV_8U, cv::Scalar(0)), b(40, 50, CV_8U, cv::Scalar(0));
  MatchOptions o;
  EXPECT_THROW(matchBidirectional(a, b, a, a, a, o), InputError);
  o.patch_size = 10;
  EXPECT_THROW(matchBidirectional(a, a, a, a, a, o), InputError);
  o.patch_size = 9;
  o.corr_thresh = NAN;
  EXPECT_THROW(matchBidirectional(a, a, a, a, a, o), InputError);
}

}  // namespace
}  // namespace fslab
