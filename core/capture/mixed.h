// Mixed frames: one camera delivering both views, the left image in rows 0, 2, 4, ...
// and the right image in rows 1, 3, 5, ... (0-based; spec, "Command line").
// swap_fields exchanges the two. A field of a frame with an odd number of rows: the even
// field has one row more.
#pragma once

#include <utility>

#include <opencv2/core.hpp>

namespace fslab::capture {

// {left, right}, each a copy (continuous) of its field's rows.
std::pair<cv::Mat, cv::Mat> splitMixedFrame(const cv::Mat& mixed, bool swap_fields);
// The inverse: interleaves two images of equal width and type (rows: left's >= right's).
cv::Mat interleaveFields(const cv::Mat& left, const cv::Mat& right, bool swap_fields);

}  // namespace fslab::capture
