// Bidirectional block matching on the floor-rectified pair (the floor-plane rectification paper, section IV.A).
//
// For a left pixel (u, v) the forward match searches the right pixels (u + d, v),
// d in [-D, D], D = round(max_height / height_resolution), for the least patch cost; if
// that cost passes corr_thresh the right pixel is a candidate. The backward match then
// searches, for the candidate right pixel r, the left pixels (r - d', v), d' in [-D, D];
// the pair is accepted only if the best of those is the original left pixel. Disparity
// follows the paper: right = left + disparity, positive above the base plane.
//
// Costs (spec): "ssd" (the paper), "zssd" (mean-removed SSD), both as the mean squared
// difference per patch pixel of 8-bit grey values, accepted below corr_thresh; "zncc",
// zero-mean normalised cross-correlation, accepted at or above corr_thresh. Optional
// subpixel refinement (beyond the paper; off gives the paper's integer disparities): by
// default a least-squares fit of the right patch's shift, gain and offset to the left
// patch (subpixel.h), or a parabola through the costs at d* - 1, d*, d* + 1, which
// stands where the fit cannot run.
//
// The disparity's uncertainty (docs/algorithms.md, "Height uncertainty"); the refined
// fit's is its least-squares sigma (subpixel.h), the rest of this paragraph is the
// parabola's and the integer disparities': near its
// minimum the SSD of a patch of n pixels is C(d) = (1/n) sum (e_i - g_i (d - d0))^2, e the
// two images' noise difference and g the right image's gradient, so the least-squares
// minimum has variance var(e) / sum g^2 = 2 var(e) / (n C''), with C'' the costs' second
// difference at the minimum and var(e) the least cost (the residual) less the patch's
// squared brightness offset b (two cameras' gains differ). That offset is no noise: it
// moves ssd's minimum by b sum(g) / sum(g^2), which is added as a second error term.
// Zero-mean costs have no offset; zncc's cost is that ratio times a constant, so the
// same formula holds. Integer disparities add the rounding's variance 1/12 px^2. The
// pixels are taken as independent: FloorPipeline scales sigma for the correlation the
// rectification's resampling gives them.
//
// Patches never use pixels a camera cannot see: a cost exists only where the whole left
// patch and the whole right patch are valid. Implementation: per row, per disparity,
// running column sums of squared differences (exact integers), a horizontal running sum,
// and box sums of intensities from integral images for the zero-mean costs. Rows are
// split over the available cores. For ssd on a CPU with AVX2 (checked at run time,
// core/util/simd.h; the build stays baseline x86-64) a kernel keeps the column sums disparity-minor, slides the
// box sum along the row with all disparities in registers, and takes the forward and the
// backward argmins of one cost volume in the same pass (keys cost << bits | disparity, so
// one integer min gives the least cost and, on a tie, the first disparity).
#pragma once

#include <opencv2/core.hpp>

#include "core/io/floor_params.h"

namespace fslab {

struct MatchOptions {
  int patch_size = 31;          // px, odd
  int search_range = 10;        // D, px
  MatchCost cost = MatchCost::kSsd;
  double corr_thresh = 50.0;    // ssd/zssd: max mean squared difference; zncc: min correlation
  bool subpixel = true;
  // With subpixel: the least-squares shift with gain and offset (subpixel.h; the default)
  // or the parabola through the costs at d* - 1, d*, d* + 1.
  SubpixelMethod subpixel_method = SubpixelMethod::kRefined;
  int sample = 1;               // match only pixels whose u and v are multiples of this
  // Use the AVX2 SSD kernel when the CPU has AVX2 and the cost is ssd (same results as
  // the portable path, which tests compare it with); false forces the portable path.
  bool vectorised = true;
  // With a sigma output: the disparity's sigma at matched pixels whose u and v are
  // multiples of this (1: every matched pixel).
  int sigma_step = 1;

  static MatchOptions fromFloorParams(const FloorParams& params);
};

// left, right: CV_8UC1 rectified images of one size. left_valid / right_valid: CV_8UC1,
// nonzero where the camera sees the pixel. targets: CV_8UC1, nonzero at the left pixels
// to match (further restricted to the sample grid). Returns CV_32FC1 disparities, NaN
// where a pixel was not matched or not a target. Throws InputError on mismatched sizes
// or types. sigma, when given, becomes CV_32FC2: the disparity's 1-sigma uncertainty in px
// as DisparitySigma's two parts (noise, other) at the matched pixels of the sigma_step
// grid, NaN elsewhere.
cv::Mat matchBidirectional(const cv::Mat& left, const cv::Mat& right, const cv::Mat& left_valid,
                           const cv::Mat& right_valid, const cv::Mat& targets,
                           const MatchOptions& options, cv::Mat* sigma = nullptr);

// The disparity's sigma (px) in two parts: `noise`, from the residual as if the pixels'
// noise were independent (FloorPipeline widens it for the resampling's correlation), and
// `other`, the brightness offset's shift and the rounding of integer disparities. The
// whole sigma is sqrt(noise^2 + other^2) for independent pixels.
struct DisparitySigma {
  double noise = 0, other = 0;
};

// The disparity's sigma (px) from the costs at the best integer disparity and its two
// neighbours (cm or cp infinite where absent), the patch's mean brightness difference b
// and the right patch's gradient summed over its pixels (both 0 for zero-mean costs).
// Without a finite curvature it is the whole search range: the cost curve then does not
// locate the match.
DisparitySigma disparitySigma(const MatchOptions& options, double cm, double c0, double cp, double mean_diff,
                              double gradient_sum);

}  // namespace fslab
