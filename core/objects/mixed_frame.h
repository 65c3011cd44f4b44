// The mixed frame of seed 001, section 2.2 (Fig. 3): one image holding the left camera's
// field in rows 0, 2, 4, ... and the right camera's in rows 1, 3, 5, ... (spec, "Command
// line"); swap_fields exchanges them. A field keeps every other full-frame row, so
// field row r is full-frame row 2r + offset (correction.h, FieldLayout).
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "core/objects/correction.h"

namespace fslab {

struct Fields {
  cv::Mat left, right;  // each rows / 2 high
};

// The layout of the left or the right camera's field.
FieldLayout fieldLayout(bool left, bool swap_fields);

// Splits a mixed frame. Throws InputError (naming `what`) for an empty frame or an odd
// number of rows.
Fields splitMixedFrame(const cv::Mat& mixed, bool swap_fields, const std::string& what = "mixed frame");

// Interleaves two full images of one size into a mixed frame: the left camera's
// even rows into the left field's rows, the right camera's odd rows into the right's.
cv::Mat makeMixedFrame(const cv::Mat& left, const cv::Mat& right, bool swap_fields = false);

}  // namespace fslab
