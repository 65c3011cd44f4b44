#include "core/capture/mixed.h"

#include "core/util/error.h"

namespace fslab::capture {

std::pair<cv::Mat, cv::Mat> splitMixedFrame(const cv::Mat& mixed, bool swap_fields) {
  cv::Mat even((mixed.rows + 1) / 2, mixed.cols, mixed.type());
  cv::Mat odd(mixed.rows / 2, mixed.cols, mixed.type());
  for (int r = 0; r < mixed.rows; ++r) mixed.row(r).copyTo((r % 2 ? odd : even).row(r / 2));
  if (swap_fields) return {odd, even};
  return {even, odd};
}

cv::Mat interleaveFields(const cv::Mat& left, const cv::Mat& right, bool swap_fields) {
  const cv::Mat& even = swap_fields ? right : left;
  const cv::Mat& odd = swap_fields ? left : right;
  if (even.cols != odd.cols || even.type() != odd.type() ||
      (even.rows != odd.rows && even.rows != odd.rows + 1))
    throw InputError("interleaveFields: the two fields differ in size or type");
  cv::Mat mixed(even.rows + odd.rows, even.cols, even.type());
  for (int r = 0; r < mixed.rows; ++r) (r % 2 ? odd : even).row(r / 2).copyTo(mixed.row(r));
  return mixed;
}

}  // namespace fslab::capture
