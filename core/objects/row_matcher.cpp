#include "core/objects/row_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "core/util/parallel.h"
#include "core/util/simd.h"

namespace fslab {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Per-pixel patch statistics of one image: patch fully seen, sum, and 1/sqrt(n^2 var).
struct PatchStats {
  cv::Mat ok;            // CV_8UC1, nonzero where the whole patch is inside and seen
  cv::Mat sumf, sumsqf;  // CV_32FC1, sums of the patch's values and squares
  cv::Mat inv_norm;      // CV_32FC1, 1 / sqrt(n * sumsq - sum^2), 0 for a flat patch
  cv::Mat penalty;       // CV_32FC1, 0 where ok, kBig elsewhere
};

PatchStats patchStats(const cv::Mat& image, const cv::Mat& valid, int r) {
  const int k = 2 * r + 1, n = k * k;
  // Box sums by OpenCV's separable filter; exact for 8-bit data (integers below 2^24).
  cv::Mat img, sq, seen;
  image.convertTo(img, CV_32F);
  cv::multiply(img, img, sq);
  cv::Mat(valid != 0).convertTo(seen, CV_32F, 1.0 / 255);
  PatchStats s;
  cv::boxFilter(img, s.sumf, CV_32F, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::boxFilter(sq, s.sumsqf, CV_32F, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::Mat count;
  cv::boxFilter(seen, count, CV_32F, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
  s.ok = count > n - 0.5f;
  // Patches reaching past the image border are not fully seen.
  s.ok.rowRange(0, r).setTo(0);
  s.ok.rowRange(image.rows - r, image.rows).setTo(0);
  s.ok.colRange(0, r).setTo(0);
  s.ok.colRange(image.cols - r, image.cols).setTo(0);
  cv::Mat var = s.sumsqf * float(n) - s.sumf.mul(s.sumf);
  s.inv_norm = cv::Mat::zeros(image.size(), CV_32FC1);
  for (int y = 0; y < image.rows; ++y) {
    const float* v = var.ptr<float>(y);
    const unsigned char* ok = s.ok.ptr<unsigned char>(y);
    float* inv = s.inv_norm.ptr<float>(y);
    for (int x = 0; x < image.cols; ++x) inv[x] = ok[x] && v[x] > n ? 1.0f / std::sqrt(v[x]) : 0.0f;
  }
  s.penalty = cv::Mat(image.size(), CV_32FC1, cv::Scalar(1e30f));
  s.penalty.setTo(0, s.ok);
  return s;
}

// Costs above this are "no cost" (a patch not fully seen); finite so that the update
// loops stay branch-free and vectorise.
constexpr float kBig = 1e30f;

// One row's costs at one disparity (BandMatcher): inputs and the column range.
struct CostRow {
  const int* col;  // vertical sums of L(., x) R(., x - d) over the patch rows
  int* box;        // scratch for the generic patch size
  float* cost;
  const float *sa, *sb, *qa, *qb, *ia, *ib, *pl, *pr;
  float fn, inv_n;
  int d, r, x0, x1;
};

// kind: 0 zncc, 1 zssd, 2 ssd. R > 0: the patch radius, its taps unrolled; R == 0: c.r.
template <int R>
__attribute__((always_inline)) inline void rowCosts(const CostRow& c, int kind) {
  const int* __restrict cl = c.col;
  const int d = c.d;
  auto patchSum = [&](int x) {
    if constexpr (R > 0) {
      int s = 0;
      for (int t = -R; t <= R; ++t) s += cl[x + t];
      return static_cast<float>(s);
    } else {
      return static_cast<float>(c.box[x]);
    }
  };
  if constexpr (R == 0) {
    for (int x = c.x0; x < c.x1; ++x) c.box[x] = cl[x - c.r];
    for (int t = 1 - c.r; t <= c.r; ++t) {
      for (int x = c.x0; x < c.x1; ++x) c.box[x] += cl[x + t];
    }
  }
  // Locals, so that the stores to `cost` are not taken to alias the inputs.
  float* __restrict cost = c.cost;
  const float* __restrict sa = c.sa;
  const float* __restrict sb = c.sb - d;
  const float* __restrict pl = c.pl;
  const float* __restrict pr = c.pr - d;
  const float fn = c.fn, inv_n = c.inv_n;
  const int x0 = c.x0, x1 = c.x1;
  if (kind == 0) {
    const float* __restrict ia = c.ia;
    const float* __restrict ib = c.ib - d;
    for (int x = x0; x < x1; ++x) {
      const float s = patchSum(x);
      cost[x] = 1.0f - (fn * s - sa[x] * sb[x]) * ia[x] * ib[x] + pl[x] + pr[x];
    }
  } else {
    const float* __restrict qa = c.qa;
    const float* __restrict qb = c.qb - d;
    const bool zssd = kind == 1;
    for (int x = x0; x < x1; ++x) {
      const float s = patchSum(x);
      float ssd = qa[x] + qb[x] - 2.0f * s;
      if (zssd) ssd -= (sa[x] - sb[x]) * (sa[x] - sb[x]) * inv_n;
      cost[x] = ssd * inv_n + pl[x] + pr[x];
    }
  }
}

class BandMatcher : public cv::ParallelLoopBody {
 public:
  BandMatcher(const cv::Mat& left, const cv::Mat& right, const PatchStats& sl, const PatchStats& sr,
              const RowMatchOptions& o, int band, cv::Mat* out)
      : left_(left), right_(right), sl_(sl), sr_(sr), o_(o), band_(band), out_(out) {}

  void operator()(const cv::Range& range) const override {
    // The band matcher for this CPU's instruction set (core/util/simd.h), chosen per range.
    switch (simd::cpuLevel()) {
#ifdef FSLAB_SIMD_X86_64_V4
      case simd::Level::kX86_64_v4:
        for (int b = range.start; b < range.end; ++b) matchBandV4(b);
        return;
#endif
#ifdef FSLAB_SIMD_X86
      case simd::Level::kAvx2:
        for (int b = range.start; b < range.end; ++b) matchBandAvx2(b);
        return;
#endif
      default:
        for (int b = range.start; b < range.end; ++b) matchBand(b);
        return;
    }
  }

 private:
  // matchBand compiled for AVX-512 (x86-64-v4) and AVX2 besides the baseline; no FMA on
  // any (-ffp-contract=off), so the costs are bit-identical on all three.
#ifdef FSLAB_SIMD_X86_64_V4
  FSLAB_TARGET_X86_64_V4 void matchBandV4(int b) const { matchBand(b); }
#endif
#ifdef FSLAB_SIMD_X86
  FSLAB_TARGET_AVX2 void matchBandAvx2(int b) const { matchBand(b); }
#endif

  __attribute__((always_inline)) inline void matchBand(int b) const {
    const int r = o_.patch_size / 2, n = o_.patch_size * o_.patch_size;
    const int W = left_.cols, H = left_.rows, D = o_.max_disparity;
    const int y0 = std::max(r, b * band_), y1 = std::min(H - r, (b + 1) * band_);
    if (y0 >= y1) return;
    const bool zncc = o_.cost == MatchCost::kZncc, zssd = o_.cost == MatchCost::kZssd;
    const float fn = static_cast<float>(n), inv_n = 1.0f / n;
    // Columns where any left patch of the band is seen (the corners of a fisheye
    // rectification are outside every lens); nothing else is computed.
    int seen0 = W, seen1 = 0;
    for (int y = y0; y < y1; ++y) {
      const unsigned char* ok = sl_.ok.ptr<unsigned char>(y);
      for (int x = 0; x < W; ++x) {
        if (ok[x]) seen0 = std::min(seen0, x), seen1 = std::max(seen1, x + 1);
      }
    }
    if (seen0 >= seen1) return;
    // Disparities 0 .. nd - 1. Row by row, all disparities per row: each disparity's
    // vertical sums of L(y, x) R(y, x - d) over the patch rows slide down the band (in
    // L2), and one row's winner-take-all state stays in L1.
    const int nd = std::min(D, W - 1 - 2 * r) + 1;
    if (nd <= 0) return;
    std::vector<int> cols(static_cast<std::size_t>(nd) * W, 0), box(W);
    std::vector<float> prev(W), best(W), before(W), after(W), best_right(W), cost(W);
    std::vector<int> best_d(W), best_right_d(W);
    for (int d = 0; d < nd; ++d) {
      for (int yy = y0 - r; yy <= y0 + r; ++yy) addRow(yy, d, +1, cols.data() + d * W, seen0 - r, seen1 + r);
    }
    for (int y = y0; y < y1; ++y) {
      std::fill(prev.begin(), prev.end(), kBig);
      std::fill(best.begin(), best.end(), kInf);
      std::fill(before.begin(), before.end(), kBig);
      std::fill(after.begin(), after.end(), kBig);
      std::fill(best_right.begin(), best_right.end(), kInf);
      std::fill(best_d.begin(), best_d.end(), -1);
      std::fill(best_right_d.begin(), best_right_d.end(), -1);
      const float* pl = sl_.penalty.ptr<float>(y);
      const float* pr = sr_.penalty.ptr<float>(y);
      const float* sa = sl_.sumf.ptr<float>(y);
      const float* sb = sr_.sumf.ptr<float>(y);
      const float* qa = sl_.sumsqf.ptr<float>(y);
      const float* qb = sr_.sumsqf.ptr<float>(y);
      const float* ia = sl_.inv_norm.ptr<float>(y);
      const float* ib = sr_.inv_norm.ptr<float>(y);
      // This row's seen left patches: outside them every cost is kBig and no match is
      // output, and such costs never beat a right pixel's finite ones (same result).
      const unsigned char* ok = sl_.ok.ptr<unsigned char>(y);
      int row0 = seen0, row1 = seen1;
      while (row0 < row1 && !ok[row0]) ++row0;
      while (row1 > row0 && !ok[row1 - 1]) --row1;
      if (row0 >= row1) row0 = row1 = seen0;
      for (int d = 0; d < nd; ++d) {
        int* col = cols.data() + d * W;
        if (y > y0) slideRow(y + r, y - 1 - r, d, col, seen0 - r, seen1 + r);  // down one row
        const int x0 = std::max(d + r, row0), x1 = std::min(W - r, row1);
        if (x0 >= x1) continue;
        // Costs of this row at disparity d; the patch sum of L * R is the horizontal sum
        // of the vertical sums (exact integers). Common patch sizes have their taps
        // unrolled into the cost loop (one vectorised pass); others sum tap by tap.
        const CostRow c{col, box.data(), cost.data(), sa, sb, qa, qb, ia, ib, pl, pr, fn, inv_n, d, r, x0, x1};
        const int kind = zncc ? 0 : zssd ? 1 : 2;
        switch (r) {
          case 1: rowCosts<1>(c, kind); break;
          case 2: rowCosts<2>(c, kind); break;
          case 3: rowCosts<3>(c, kind); break;
          case 4: rowCosts<4>(c, kind); break;
          case 5: rowCosts<5>(c, kind); break;
          case 6: rowCosts<6>(c, kind); break;
          case 7: rowCosts<7>(c, kind); break;
          default: rowCosts<0>(c, kind); break;
        }
        // Winner-take-all updates, left and right (vectorisable selects).
        float* __restrict bst = best.data();
        float* __restrict bef = before.data();
        float* __restrict aft = after.data();
        float* __restrict prv = prev.data();
        int* __restrict bd = best_d.data();
        const float* __restrict cst = cost.data();
        for (int x = x0; x < x1; ++x) {
          const float cx = cst[x];
          aft[x] = bd[x] == d - 1 ? cx : aft[x];
          const bool better = cx < bst[x];
          bef[x] = better ? prv[x] : bef[x];
          aft[x] = better ? kBig : aft[x];
          bd[x] = better ? d : bd[x];
          bst[x] = better ? cx : bst[x];
          prv[x] = cx;
        }
        float* __restrict bstr = best_right.data() - d;
        int* __restrict bdr = best_right_d.data() - d;
        for (int x = x0; x < x1; ++x) {
          const float cx = cst[x];
          const bool better = cx < bstr[x];
          bdr[x] = better ? d : bdr[x];
          bstr[x] = better ? cx : bstr[x];
        }
      }
      float* out = out_->ptr<float>(y);
      for (int x = 0; x < W; ++x) {
        const int d = best_d[x];
        if (d < 0 || d >= D) continue;
        const float c = best[x];
        if (c >= kBig / 2) continue;
        const bool pass = zncc ? (1.0f - c) >= o_.corr_thresh : c <= o_.corr_thresh;
        if (!pass) continue;
        const int xr = x - d;
        if (std::abs(best_right_d[xr] - d) > o_.lr_tolerance) continue;
        double disparity = d;
        if (o_.subpixel && before[x] < kBig / 2 && after[x] < kBig / 2) {
          const double denom = before[x] - 2.0 * c + after[x];
          if (denom > 0) disparity += std::clamp((before[x] - after[x]) / (2.0 * denom), -0.5, 0.5);
        }
        out[x] = static_cast<float>(disparity);
      }
    }
  }

  // col[x] += L(y_add, x) R(y_add, x - d) - L(y_sub, x) R(y_sub, x - d) in one pass.
  __attribute__((always_inline)) void slideRow(int y_add, int y_sub, int d, int* __restrict col, int begin,
                                               int end) const {
    const unsigned char* __restrict la = left_.ptr<unsigned char>(y_add);
    const unsigned char* __restrict ra = right_.ptr<unsigned char>(y_add) - d;
    const unsigned char* __restrict ls = left_.ptr<unsigned char>(y_sub);
    const unsigned char* __restrict rs = right_.ptr<unsigned char>(y_sub) - d;
    begin = std::max(begin, d);
    end = std::min(end, left_.cols);
    for (int x = begin; x < end; ++x) col[x] += int(la[x]) * int(ra[x]) - int(ls[x]) * int(rs[x]);
  }

  // col[x] += sign * L(yy, x) R(yy, x - d) for x in [d, W).
  __attribute__((always_inline)) void addRow(int yy, int d, int sign, int* col, int begin, int end) const {
    const unsigned char* l = left_.ptr<unsigned char>(yy);
    const unsigned char* rr = right_.ptr<unsigned char>(yy) - d;
    begin = std::max(begin, d);
    end = std::min(end, left_.cols);
    if (sign > 0) {
      for (int x = begin; x < end; ++x) col[x] += int(l[x]) * int(rr[x]);
    } else {
      for (int x = begin; x < end; ++x) col[x] -= int(l[x]) * int(rr[x]);
    }
  }

  const cv::Mat& left_;
  const cv::Mat& right_;
  const PatchStats& sl_;
  const PatchStats& sr_;
  const RowMatchOptions& o_;
  int band_;
  cv::Mat* out_;
};

}  // namespace

cv::Mat matchRows(const cv::Mat& left, const cv::Mat& right, const cv::Mat& left_valid,
                  const cv::Mat& right_valid, const RowMatchOptions& options) {
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1 || left.size() != right.size() ||
      left_valid.size() != left.size() || right_valid.size() != left.size() ||
      left_valid.type() != CV_8UC1 || right_valid.type() != CV_8UC1) {
    throw InputError("matchRows: the rectified images and their masks must be 8-bit grey of one size");
  }
  if (options.patch_size < 3 || options.patch_size % 2 == 0 || options.max_disparity < 1) {
    throw InputError("matchRows: patch_size must be odd >= 3 and max_disparity >= 1");
  }
  const int r = options.patch_size / 2;
  const PatchStats sl = patchStats(left, left_valid, r);
  const PatchStats sr = patchStats(right, right_valid, r);
  cv::Mat out(left.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const int band = 48;
  const int bands = (left.rows + band - 1) / band;
  parallelFor(cv::Range(0, bands), BandMatcher(left, right, sl, sr, options, band, &out));
  return out;
}

}  // namespace fslab
