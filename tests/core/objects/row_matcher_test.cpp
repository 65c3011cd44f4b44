// Row matching: a random texture shifted by a known (fractional) disparity is matched at
// that disparity by every cost; ZNCC and ZSSD also through a brightness change of the
// right image, SSD does not pass its threshold there; occluded pixels fail the
// left-right check.
#include "core/objects/row_matcher.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace fslab {
namespace {

// Left = smooth random texture; right(u, v) = left(u + d, v) (right = left - d convention).
void shiftedPair(double d, cv::Mat* left, cv::Mat* right) {
  cv::Mat base(200, 300, CV_32FC1);
  cv::RNG rng(5);
  rng.fill(base, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(base, base, {0, 0}, 1.5);
  cv::normalize(base, base, 10, 245, cv::NORM_MINMAX);
  cv::Mat mx(base.size(), CV_32FC1), my(base.size(), CV_32FC1);
  for (int v = 0; v < base.rows; ++v) {
    for (int u = 0; u < base.cols; ++u) {
      mx.at<float>(v, u) = static_cast<float>(u + d);
      my.at<float>(v, u) = static_cast<float>(v);
    }
  }
  cv::Mat shifted;
  cv::remap(base, shifted, mx, my, cv::INTER_CUBIC, cv::BORDER_REFLECT);
  base.convertTo(*left, CV_8UC1);
  shifted.convertTo(*right, CV_8UC1);
}

struct Case {
  MatchCost cost;
  double thresh;
};

class RowMatcherTest : public ::testing::TestWithParam<Case> {};

TEST_P(RowMatcherTest, RecoversAKnownSubpixelDisparity) {
  cv::Mat l, r;
  shiftedPair(12.3, &l, &r);
  const cv::Mat valid(l.size(), CV_8UC1, cv::Scalar(255));
  RowMatchOptions o;
  o.cost = GetParam().cost;
  o.corr_thresh = GetParam().thresh;
  o.max_disparity = 32;
  const cv::Mat d = matchRows(l, r, valid, valid, o);
  int n = 0;
  double sum_err = 0;
  for (int v = 10; v < 190; ++v) {
    for (int u = 50; u < 290; ++u) {
      const float x = d.at<float>(v, u);
      if (!std::isfinite(x)) continue;
      ++n;
      sum_err += std::abs(x - 12.3);
      EXPECT_NEAR(x, 12.3, 0.5) << u << "," << v;
    }
  }
  EXPECT_GT(n, 0.95 * 180 * 240);
  EXPECT_LT(sum_err / n, 0.15);  // subpixel, not integer
}

INSTANTIATE_TEST_SUITE_P(Costs, RowMatcherTest,
                         ::testing::Values(Case{MatchCost::kSsd, 100}, Case{MatchCost::kZssd, 100},
                                           Case{MatchCost::kZncc, 0.8}));

TEST(RowMatcher, ZeroMeanCostsIgnoreABrightnessChange) {
  cv::Mat l, r;
  shiftedPair(7.0, &l, &r);
  cv::Mat darker;
  r.convertTo(darker, CV_8UC1, 0.6, -5);  // a shadow over the whole right image
  const cv::Mat valid(l.size(), CV_8UC1, cv::Scalar(255));
  auto matched = [&](MatchCost cost, double thresh) {
    RowMatchOptions o;
    o.cost = cost;
    o.corr_thresh = thresh;
    o.max_disparity = 16;
    const cv::Mat d = matchRows(l, darker, valid, valid, o);
    int good = 0;
    for (int v = 10; v < 190; ++v)
      for (int u = 30; u < 290; ++u) good += std::abs(d.at<float>(v, u) - 7.0f) < 0.5f;
    return good / (180.0 * 260.0);
  };
  EXPECT_GT(matched(MatchCost::kZncc, 0.8), 0.95);
  EXPECT_LT(matched(MatchCost::kSsd, 100), 0.05);
}

TEST(RowMatcher, UnseenPixelsAreNeverMatched) {
  cv::Mat l, r;
  shiftedPair(5.0, &l, &r);
  cv::Mat lv(l.size(), CV_8UC1, cv::Scalar(255)), rv = lv.clone();
  rv.colRange(100, 140).setTo(0);  // the right camera does not see these columns
  RowMatchOptions o;
  o.max_disparity = 16;
  const cv::Mat d = matchRows(l, r, lv, rv, o);
  // No match uses a right patch that touches columns 100..139, and the pixels whose true
  // match does are (nearly all) left without one.
  int lost = 0, total = 0;
  for (int v = 10; v < 190; v += 5) {
    for (int u = 10; u < 290; ++u) {
      const float x = d.at<float>(v, u);
      const bool true_match_unseen = u - 5 + 4 >= 100 && u - 5 - 4 <= 139;
      if (true_match_unseen) ++total, lost += !std::isfinite(x);
      if (!std::isfinite(x)) continue;
      const int xr = u - static_cast<int>(std::lround(x));
      EXPECT_TRUE(xr + 4 < 100 || xr - 4 > 139) << u << "," << v << " d " << x;
    }
    EXPECT_TRUE(std::isfinite(d.at<float>(v, 200)));
  }
  EXPECT_GT(lost, 0.9 * total);
}

}  // namespace
}  // namespace fslab
