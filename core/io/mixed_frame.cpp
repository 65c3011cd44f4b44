#include "core/io/mixed_frame.h"

#include <algorithm>

#include "core/util/error.h"

namespace fslab {

FieldLayout fieldLayout(bool left, bool swap_fields) {
  return FieldLayout{2, (left != swap_fields) ? 0 : 1};
}

RigCamera fieldCamera(const RigCamera& camera, FieldLayout layout) {
  RigCamera f = camera;
  f.height = layout.rows(camera.height);
  return f;
}

Fields splitMixedFrame(const cv::Mat& mixed, bool swap_fields) {
  cv::Mat even(FieldLayout{2, 0}.rows(mixed.rows), mixed.cols, mixed.type());
  cv::Mat odd(FieldLayout{2, 1}.rows(mixed.rows), mixed.cols, mixed.type());
  for (int r = 0; r < mixed.rows; ++r) mixed.row(r).copyTo((r % 2 ? odd : even).row(r / 2));
  if (swap_fields) return {odd, even};
  return {even, odd};
}

void checkMixedFrame(const cv::Mat& mixed, const std::string& what) {
  if (mixed.empty()) throw InputError(what + ": empty image");
  if (mixed.rows % 2 != 0) {
    throw InputError(what + ": a mixed frame needs an even number of rows (two fields), got " +
                     std::to_string(mixed.rows));
  }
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

cv::Mat makeMixedFrame(const cv::Mat& left, const cv::Mat& right, bool swap_fields) {
  if (left.size() != right.size() || left.type() != right.type() || left.rows % 2 != 0) {
    throw InputError("makeMixedFrame: two images of one size and type with an even number of rows needed");
  }
  cv::Mat mixed(left.size(), left.type());
  const int left_offset = fieldLayout(true, swap_fields).row_offset;
  for (int r = 0; r < left.rows; ++r) ((r % 2 == left_offset) ? left : right).row(r).copyTo(mixed.row(r));
  return mixed;
}

cv::Mat fieldToFullFrame(const cv::Mat& field, FieldLayout layout, int full_rows) {
  if (field.empty()) throw InputError("fieldToFullFrame: empty field");
  cv::Mat full(full_rows, field.cols, field.type());
  for (int v = 0; v < full_rows; ++v) {
    const double r = std::clamp(layout.imageRow(v), 0.0, double(field.rows - 1));
    const int r0 = static_cast<int>(r);
    const int r1 = std::min(r0 + 1, field.rows - 1);
    const double t = r - r0;
    cv::Mat out = full.row(v);  // written in place: same size and type
    if (t == 0.0) {
      field.row(r0).copyTo(out);
    } else {
      cv::addWeighted(field.row(r0), 1.0 - t, field.row(r1), t, 0.0, out, field.depth());
    }
  }
  return full;
}

}  // namespace fslab
