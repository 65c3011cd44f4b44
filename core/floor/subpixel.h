// Patch sums of the rectified pair along a row, and the refined subpixel estimator
// (docs/algorithms.md, "Subpixel refinement"; beyond the floor-plane rectification paper).
//
// The refinement fits, over the patch W of left pixel (u, v) with integer disparity d*,
//   L(x) = a R(x + d*) + b + c g(x),   g(x) = R(x + d* + 1) - R(x + d* - 1),
// by least squares: one Lucas-Kanade (Gauss-Newton) step of the shift from d*, with the
// right camera's gain a and offset b estimated per patch. Since R(x + d* + t) ~ R(x + d*)
// + t g(x) / 2, the shift is t = 2 c / a. Every sum it needs is an exact integer: box sums
// over W of L, L^2 (left), R, R^2, R(x) R(x + 1) and g^2 (right), and the cross sums
// sum L(x) R(x + d* + k), k = -1, 0, 1, taken from the matcher's SSD at those
// disparities (SSD = sum L^2 + sum R^2 - 2 sum L R). So the estimate costs O(1) per pixel
// beside the matching, and the sampled and the dense match, the portable path and the
// AVX2 kernel give it bit for bit alike.
//
// Its sigma is the least-squares one: the residual's variance per pixel (noise of both
// images, their resampling's differences) times the normal equations' inverse for c,
// scaled by 2 / a. Like the parabola's, it takes the pixels as independent
// (FloorPipeline widens it for the resampling's correlation, heights.h).
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace fslab {

// The refined shift t (px, to add to d*) and its 1-sigma for independent pixels (when
// asked for: 0 otherwise); ok
// false where the fit does not locate the patch (no texture along the row, a gain that
// is not positive, a shift beyond a pixel): the caller keeps the parabola's value there.
struct SubpixelFit {
  bool ok = false;
  double offset = 0, sigma = 0;
};

// Column sums over a patch's rows of the left image and of the right image padded by the
// matcher (right_padded column r is right pixel r - range), slid down one row at a time,
// with the row's prefix sums for box sums. Only the channels asked for are kept: the
// intensities always (the ssd sigma's brightness offset), the squares, products and
// gradients when refining, with the right patches' moments at every column (computed
// per row, vectorised, so that a fit costs a few operations per pixel).
class PatchSums {
 public:
  PatchSums(const cv::Mat& left, const cv::Mat& right_padded, int half, bool refine);

  // Moves to row v: slid from row v - 1, else summed afresh.
  void row(int v);

  // Mean of the left patch at u less that of the right patch at padded column r.
  double meanDiff(int u, int r) const;
  // The right patch's horizontal gradient at padded column r summed over the patch: its
  // rows' last pixel less their first.
  double gradientSum(int r) const;

  // The refined shift of left pixel u against the right patch at padded column r (the
  // integer disparity d*), from the exact SSDs at d* - 1, d*, d* + 1. Needs `refine`.
  SubpixelFit refine(int u, int r, int64_t ssd_m, int64_t ssd_0, int64_t ssd_p, bool with_sigma) const;

  // The row's matches to refine, left pixels u = u0, u0 + step, ... < u1: di[u] the
  // integer disparity's index (padded column u + di[u]; -1: leave u alone), ssd[3 u + k]
  // the exact SSD at index di[u] - 1 + k (all three present where di[u] >= 0). Where a fit
  // locates the patch, disp[u] becomes di[u] - range + its shift and, at the multiples of
  // sigma_step when sigma is given, sigma[u] its (noise, 0). Dense rows (step 1) run four
  // pixels at a time on AVX2, with the scalar fit's values bit for bit.
  struct RowMatches {
    int u0, u1, step, range;
    const int32_t* di;
    const int32_t* ssd;
    float* disp;
    int sigma_step;
    cv::Vec2f* sigma;  // or null
  };
  void refineMatches(const RowMatches& m) const;

 private:
  enum Channel { kL, kR, kLL, kRR, kRR1, kGG, kChannels };  // kL, kLL left; the rest right
  void slide(int y_add, int y_sub);  // y_sub < 0: add row y_add only
  int refineDenseAvx2(const RowMatches& m) const;
  void prefixes();
  double box(Channel ch, int centre) const {
    const std::vector<double>& p = prefix_[ch];
    return p[centre + half_ + 1] - p[centre - half_];
  }

  const cv::Mat& left_;
  const cv::Mat& right_;
  const int half_;
  const int channels_;                 // kL and kR only without refining, else all
  const double n_;
  const bool avx2_;                    // the column sums' update compiled for AVX2 runs
  std::vector<int32_t> col_[kChannels];   // left channels over the left's columns, right over right_'s
  std::vector<double> prefix_[kChannels];  // exact: integers below 2^53
  // Refining, per padded right column (row()): the patch's sum R^2, the means of R and
  // g, the centred second moments of (R, g) and their determinant.
  std::vector<double> rr_, mr_, mg_, vrr_, vrg_, vgg_, det_;
  int row_ = -2;
};

}  // namespace fslab
