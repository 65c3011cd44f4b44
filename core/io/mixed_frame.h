// The mixed frame of Yamaguchi's chapter, section 2.2 (Fig. 3): one camera delivering both views in
// one image, the left camera's field in rows 0, 2, 4, ... and the right camera's in rows
// 1, 3, 5, ... (0-based; spec, "Command line"); swap_fields exchanges them. A field keeps
// every other full-frame row, so field row r is full-frame row 2r + offset: the rig
// describes the cameras at the full frame's size, and whatever samples a field converts
// full-frame rows with FieldLayout (the objects' correction maps, the floor maps).
// One implementation for capture, replay, floor and objects.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "core/io/rig.h"

namespace fslab {

// Which full-frame rows an image holds: full row = row_step * image row + row_offset.
struct FieldLayout {
  int row_step = 1;    // 1: a whole image; 2: a field of a mixed frame
  int row_offset = 0;  // 0 or 1 for a field

  // The image row of full-frame row v (fractional: the odd field sits half a row lower).
  double imageRow(double v_full) const { return (v_full - row_offset) / row_step; }
  // The rows an image of this layout holds of a full frame of `full_rows` rows.
  int rows(int full_rows) const { return (full_rows - row_offset + row_step - 1) / row_step; }
};

// The layout of the left or the right camera's field.
FieldLayout fieldLayout(bool left, bool swap_fields);

// The rig's camera at the size of its field, for checking a field's size against the rig
// (messages name the camera); its model stays the full frame's.
RigCamera fieldCamera(const RigCamera& camera, FieldLayout layout);

struct Fields {
  cv::Mat left, right;  // each a continuous copy of its field's rows
};

// Splits a mixed frame of any height (with an odd number of rows the field in the even
// rows has one row more; checkMixedFrame refuses those for measurement).
Fields splitMixedFrame(const cv::Mat& mixed, bool swap_fields);

// Throws InputError naming `what` for an empty frame or an odd number of rows — the
// measurements need two fields of one size.
void checkMixedFrame(const cv::Mat& mixed, const std::string& what = "mixed frame");

// The inverse of splitMixedFrame: interleaves two fields of equal width and type (the
// even rows' field has as many rows as the other or one more). Throws InputError otherwise.
cv::Mat interleaveFields(const cv::Mat& left, const cv::Mat& right, bool swap_fields);

// A field shown at the full frame's size, for display and picking: full-frame row v is
// field row layout.imageRow(v), interpolated linearly (clamped at the first and last
// row), so a pixel picked on it is a full-frame pixel. Throws InputError for an empty field.
cv::Mat fieldToFullFrame(const cv::Mat& field, FieldLayout layout, int full_rows);

// What a mixed camera sees of two full images of one size (even number of rows): the
// left camera's field rows from `left`, the right camera's from `right`. Throws InputError.
cv::Mat makeMixedFrame(const cv::Mat& left, const cv::Mat& right, bool swap_fields = false);

}  // namespace fslab
