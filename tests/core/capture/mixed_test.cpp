#include "core/io/mixed_frame.h"

#include <gtest/gtest.h>

namespace fslab {
namespace {

// Row r of the mixed frame holds the value r everywhere: the fields are known exactly.
cv::Mat rowNumbered(int rows, int cols) {
  cv::Mat m(rows, cols, CV_16UC1);
  for (int r = 0; r < rows; ++r) m.row(r).setTo(r);
  return m;
}

TEST(MixedFrameSplit, LeftIsEvenRowsRightIsOddRows) {
  const cv::Mat mixed = rowNumbered(7, 5);
  auto [left, right] = splitMixedFrame(mixed, false);  // odd height: the even field has a row more
  ASSERT_EQ(left.rows, 4);
  ASSERT_EQ(right.rows, 3);
  for (int r = 0; r < left.rows; ++r) EXPECT_EQ(left.at<uint16_t>(r, 3), 2 * r);
  for (int r = 0; r < right.rows; ++r) EXPECT_EQ(right.at<uint16_t>(r, 0), 2 * r + 1);
}

TEST(MixedFrameSplit, SwapFieldsExchangesThem) {
  const cv::Mat mixed = rowNumbered(6, 3);
  auto [left, right] = splitMixedFrame(mixed, true);
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(left.at<uint16_t>(r, 1), 2 * r + 1);
    EXPECT_EQ(right.at<uint16_t>(r, 1), 2 * r);
  }
}

TEST(MixedFrameSplit, InterleaveIsTheInverse) {
  cv::Mat mixed(9, 11, CV_8UC1);
  cv::randu(mixed, 0, 256);
  for (bool swap : {false, true}) {
    auto [l, r] = splitMixedFrame(mixed, swap);
    const cv::Mat back = interleaveFields(l, r, swap);
    EXPECT_EQ(cv::norm(back, mixed, cv::NORM_INF), 0.0);
  }
}

}  // namespace
}  // namespace fslab
