#include "core/objects/mixed_frame.h"

#include "core/util/error.h"

namespace fslab {

FieldLayout fieldLayout(bool left, bool swap_fields) {
  return FieldLayout{2, (left != swap_fields) ? 0 : 1};
}

Fields splitMixedFrame(const cv::Mat& mixed, bool swap_fields, const std::string& what) {
  if (mixed.empty()) throw InputError(what + ": empty image");
  if (mixed.rows % 2 != 0) {
    throw InputError(what + ": a mixed frame needs an even number of rows (two fields), got " +
                     std::to_string(mixed.rows));
  }
  Fields f;
  f.left.create(mixed.rows / 2, mixed.cols, mixed.type());
  f.right.create(mixed.rows / 2, mixed.cols, mixed.type());
  const int left_offset = fieldLayout(true, swap_fields).row_offset;
  for (int r = 0; r < mixed.rows / 2; ++r) {
    mixed.row(2 * r + left_offset).copyTo(f.left.row(r));
    mixed.row(2 * r + 1 - left_offset).copyTo(f.right.row(r));
  }
  return f;
}

cv::Mat makeMixedFrame(const cv::Mat& left, const cv::Mat& right, bool swap_fields) {
  if (left.size() != right.size() || left.type() != right.type() || left.rows % 2 != 0) {
    throw InputError("makeMixedFrame: two images of one size and type with an even number of rows needed");
  }
  cv::Mat mixed(left.size(), left.type());
  const int left_offset = fieldLayout(true, swap_fields).row_offset;
  for (int r = 0; r < left.rows; ++r) {
    ((r % 2 == left_offset) ? left : right).row(r).copyTo(mixed.row(r));
  }
  return mixed;
}

}  // namespace fslab
