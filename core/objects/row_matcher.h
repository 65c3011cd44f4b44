// Template matching along the rows of a rectified pair (Yamaguchi's chapter, section 3.2).
//
// Disparity convention of the latitude-longitude rectification (correction.h): the right
// pixel matching left pixel (u, v) is (u - d, v), d in [0, max_disparity].
// Costs over a patch_size^2 patch: "ssd" (mean squared difference per pixel of 8-bit
// grey values, accepted below corr_thresh), "zssd" (the same after removing each patch's
// mean) and "zncc" (zero-mean normalised cross-correlation, accepted at or above
// corr_thresh). The zero-mean costs ignore a brightness change of a region, such as a
// shadow that both cameras see, or a gain difference between the cameras.
// Winner-take-all in both directions from one pass over the disparities; a left pixel's
// match is kept when the right pixel's own best disparity agrees within lr_tolerance
// (left-right check) and, with subpixel, refined by the parabola through the costs at
// d - 1, d, d + 1. Best disparities at the top of the range are rejected (the true one
// may lie beyond it). Patches never use pixels a camera does not see.
// Implementation: row by row, all disparities per row, with exact integer running sums
// of L * R per disparity (vertical, sliding down a row band and kept in cache; then
// horizontal over the patch's taps, unrolled for patches 3..15); patch
// sums of L and L^2 by box filters; the cost and winner-take-all loops are branch-free
// so that they vectorise. The band matcher is compiled for AVX-512, AVX2 and the
// baseline (core/util/simd.h, chosen at run time; no FMA, so all give the same
// disparities). Row bands run in parallel on OpenCV's thread pool.
#pragma once

#include <opencv2/core.hpp>

#include "core/io/floor_params.h"  // MatchCost

namespace fslab {

struct RowMatchOptions {
  int patch_size = 9;
  int max_disparity = 112;
  MatchCost cost = MatchCost::kZncc;
  double corr_thresh = 0.6;
  bool subpixel = true;
  double lr_tolerance = 1.0;
};

// left, right: CV_8UC1 of one size; *_valid: CV_8UC1, nonzero where seen. Returns
// CV_32FC1 disparities, NaN where no match. Throws InputError on mismatched inputs.
cv::Mat matchRows(const cv::Mat& left, const cv::Mat& right, const cv::Mat& left_valid,
                  const cv::Mat& right_valid, const RowMatchOptions& options);

}  // namespace fslab
