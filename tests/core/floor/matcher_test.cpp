// The bidirectional matcher against a direct transcription of the floor-plane rectification paper, section IV.A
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

// The refined fit gives the same disparity and sigma in a dense match (four pixels at a
// time on AVX2) as in a sampled one (one at a time), on every cost, with a shift that
// varies along the rows (disparities that differ between neighbours) and a darker right
// image.
TEST(Matcher, RefinedDenseEqualsSampled) {
  const cv::Mat left = randomTexture(240, 120, 11);
  cv::Mat right = shifted(left, [](int u, int v) { return u < 120 ? 0.3 + 0.004 * u : -1.7 + 0.01 * v; });
  right.convertTo(right, CV_8U, 0.95, 3.0);
  const cv::Mat valid(left.size(), CV_8U, cv::Scalar(255));
  for (MatchCost cost : {MatchCost::kSsd, MatchCost::kZssd, MatchCost::kZncc}) {
    SCOPED_TRACE(std::string(matchCostName(cost)));
    MatchOptions o;
    o.patch_size = 15;
    o.search_range = 5;
    o.cost = cost;
    o.corr_thresh = cost == MatchCost::kZncc ? 0.5 : 400;
    o.sigma_step = 3;
    cv::Mat dense_sigma, sampled_sigma;
    const cv::Mat dense = matchBidirectional(left, right, valid, valid, valid, o, &dense_sigma);
    o.sample = 3;
    const cv::Mat sampled = matchBidirectional(left, right, valid, valid, valid, o, &sampled_sigma);
    int compared = 0;
    for (int v = 0; v < left.rows; v += 3)
      for (int u = 0; u < left.cols; u += 3) {
        const float a = dense.at<float>(v, u), b = sampled.at<float>(v, u);
        ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << u << "," << v << ": " << a << " " << b;
        const cv::Vec2f sa = dense_sigma.at<cv::Vec2f>(v, u), sb = sampled_sigma.at<cv::Vec2f>(v, u);
        ASSERT_TRUE((sa[0] == sb[0] && sa[1] == sb[1]) || (std::isnan(sa[0]) && std::isnan(sb[0]))) << u << "," << v;
        compared += std::isfinite(a) && a != std::round(a);
      }
    EXPECT_GT(compared, 1000);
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
  struct Case { int patch, range, sample; bool subpixel; double thresh; SubpixelMethod method; };
  constexpr SubpixelMethod kRefined = SubpixelMethod::kRefined, kParabola = SubpixelMethod::kParabola;
  for (const Case& k : {Case{31, 10, 1, true, 50, kRefined}, Case{31, 10, 1, true, 50, kParabola},
                        Case{31, 10, 1, false, 50, kRefined}, Case{11, 5, 1, true, 120, kRefined},
                        Case{9, 15, 3, true, 400, kRefined}, Case{9, 15, 3, true, 400, kParabola},
                        Case{15, 3, 1, true, 1e9, kRefined}, Case{3, 12, 1, false, 30, kParabola}}) {
    MatchOptions o;
    o.patch_size = k.patch;
    o.search_range = k.range;
    o.sample = k.sample;
    o.subpixel = k.subpixel;
    o.subpixel_method = k.method;
    o.corr_thresh = k.thresh;
    o.vectorised = false;
    cv::Mat portable_sigma, fast_sigma;
    const cv::Mat portable = matchBidirectional(left, right, lvalid, rvalid, targets, o, &portable_sigma);
    o.vectorised = true;
    const cv::Mat fast = matchBidirectional(left, right, lvalid, rvalid, targets, o, &fast_sigma);
    // The sigmas too, NaN where there is none.
    const cv::Mat ps = portable_sigma.reshape(1), fs = fast_sigma.reshape(1);
    for (int v = 0; v < ps.rows; ++v)
      for (int u = 0; u < ps.cols; ++u) {
        const float a = ps.at<float>(v, u), b = fs.at<float>(v, u);
        ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b)))
            << "sigma, patch " << k.patch << " at " << u / 2 << "," << v;
      }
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

namespace fslab {
namespace {

// Noise added to a texture (grey levels, Gaussian, one value per pixel, 8-bit rounded).
cv::Mat withNoise(const cv::Mat& image, double sigma, double gain, unsigned seed) {
  cv::Mat f;
  image.convertTo(f, CV_32F, gain);
  cv::Mat n(image.size(), CV_32F);
  cv::RNG(seed).fill(n, cv::RNG::NORMAL, 0, sigma);
  cv::Mat out;
  cv::Mat(f + n).convertTo(out, CV_8U);
  return out;
}

struct Spread {
  double error_mean = 0, error_sd = 0, error_rms = 0, sigma_rms = 0, other_rms = 0;
  int n = 0;
};

// Over matched pixels a patch apart (independent patches): the rms of the disparity's
// error against `truth` and the rms of the matcher's sigma (its noise part, and the rest).
Spread spread(const cv::Mat& left, const cv::Mat& right, double truth, const MatchOptions& o) {
  const cv::Mat all(left.size(), CV_8U, cv::Scalar(255));
  cv::Mat sigma;
  const cv::Mat d = matchBidirectional(left, right, all, all, all, o, &sigma);
  EXPECT_EQ(sigma.type(), CV_32FC2);
  Spread s;
  for (int v = o.patch_size; v < d.rows - o.patch_size; v += o.patch_size)
    for (int u = o.patch_size; u < d.cols - o.patch_size; u += o.patch_size) {
      if (!std::isfinite(d.at<float>(v, u))) continue;
      const cv::Vec2f sg = sigma.at<cv::Vec2f>(v, u);
      const double e = d.at<float>(v, u) - truth;
      s.error_mean += e;
      s.error_rms += e * e;
      s.sigma_rms += sg[0] * sg[0];
      s.other_rms += sg[1] * sg[1];
      ++s.n;
    }
  s.error_mean /= s.n;
  s.error_sd = std::sqrt(std::max(0.0, s.error_rms / s.n - s.error_mean * s.error_mean));
  s.error_rms = std::sqrt(s.error_rms / s.n);
  s.sigma_rms = std::sqrt(s.sigma_rms / s.n);
  s.other_rms = std::sqrt(s.other_rms / s.n);
  return s;
}

// The least-squares sigma 2 var(e) / (n C'') against the spread of real matches: a smooth
// texture shifted by 0.25 px, independent noise of 3 grey levels in both images. The
// predicted rms and the errors' spread about their mean (the parabola's own bias at a
// quarter pixel is no noise) agree within 15 % for ssd and zssd, 25 % for zncc; the
// refined fit's least-squares sigma (subpixel.h) within 15 % for all three (0.053 px
// against a spread of 0.058-0.059 px).
TEST(MatcherSigma, PredictsTheSpreadOfNoisyMatches) {
  cv::Mat texture(800, 800, CV_32F);
  cv::RNG(5).fill(texture, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(texture, texture, cv::Size(0, 0), 2.5);
  cv::normalize(texture, texture, 30, 225, cv::NORM_MINMAX);
  cv::Mat clean;
  texture.convertTo(clean, CV_8U);
  const cv::Mat left = withNoise(clean, 3.0, 1.0, 1);
  const cv::Mat right = withNoise(shifted(clean, [](int, int) { return 0.25; }), 3.0, 1.0, 2);
  for (SubpixelMethod method : {SubpixelMethod::kParabola, SubpixelMethod::kRefined}) {
    for (MatchCost cost : {MatchCost::kSsd, MatchCost::kZssd, MatchCost::kZncc}) {
      SCOPED_TRACE(std::string(matchCostName(cost)) + ", " + std::string(subpixelMethodName(method)));
      MatchOptions o;
      o.patch_size = 15;
      o.search_range = 4;
      o.cost = cost;
      o.subpixel_method = method;
      o.corr_thresh = cost == MatchCost::kZncc ? 0.5 : 200;
      const Spread s = spread(left, right, 0.25, o);
      std::printf("%s, %s: %d matches, error mean %.4f px, sd %.4f px; sigma rms %.4f px, other %.4f px\n",
                  std::string(matchCostName(cost)).c_str(), std::string(subpixelMethodName(method)).c_str(), s.n,
                  s.error_mean, s.error_sd, s.sigma_rms, s.other_rms);
      ASSERT_GT(s.n, 2000);
      // zncc's cost is the others' only up to its patches' normalisation: ~20 % low here.
      EXPECT_NEAR(std::hypot(s.sigma_rms, s.other_rms) / s.error_sd, 1.0, cost == MatchCost::kZncc ? 0.25 : 0.15);
      // No offset between the images: ssd's other part is the noise's own offset, small.
      EXPECT_LT(s.other_rms, 0.5 * s.sigma_rms);
    }
  }
}

// A brightness offset between the cameras moves ssd's minimum: the part beside the
// noise grows with it, and the whole sigma still covers the error. Integer disparities
// hold the rounding, 1/sqrt(12) px.
TEST(MatcherSigma, OffsetAndRoundingAreInTheOtherPart) {
  const cv::Mat clean = randomTexture(620, 620, 9);
  const cv::Mat left = withNoise(clean, 2.0, 1.0, 3);
  cv::Mat right = withNoise(shifted(clean, [](int, int) { return 0.25; }), 2.0, 1.0, 4);
  MatchOptions o;
  o.patch_size = 15;
  o.search_range = 4;
  o.corr_thresh = 400;
  o.subpixel_method = SubpixelMethod::kParabola;  // the refined fit estimates the offset (next test)
  const Spread even = spread(left, right, 0.25, o);
  cv::Mat brighter;
  right.convertTo(brighter, CV_8U, 1.0, 8.0);
  const Spread offset = spread(left, brighter, 0.25, o);
  EXPECT_GT(offset.other_rms, 5 * even.other_rms);
  EXPECT_GT(std::hypot(offset.sigma_rms, offset.other_rms), 0.7 * offset.error_rms);
  o.subpixel = false;
  const Spread integer = spread(left, right, 0.25, o);
  EXPECT_NEAR(integer.other_rms, 1 / std::sqrt(12.0), 0.01);
  EXPECT_THROW(
      {
        o.sigma_step = 0;
        cv::Mat s;
        const cv::Mat all(left.size(), CV_8U, cv::Scalar(255));
        matchBidirectional(left, right, all, all, all, o, &s);
      },
      InputError);
}

}  // namespace
}  // namespace fslab
