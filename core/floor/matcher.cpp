#include "core/floor/matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "core/floor/subpixel.h"
#include "core/util/error.h"
#include "core/util/parallel.h"
#include "core/util/simd.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace fslab {

MatchOptions MatchOptions::fromFloorParams(const FloorParams& params) {
  MatchOptions o;
  o.patch_size = params.patch_size;
  o.search_range = params.searchRangePx();
  o.cost = params.cost;
  o.corr_thresh = params.corr_thresh;
  o.subpixel = params.subpixel;
  o.subpixel_method = params.subpixel_method;
  o.sample = params.sample;
  return o;
}

DisparitySigma disparitySigma(const MatchOptions& o, double cm, double c0, double cp, double mean_diff,
                              double gradient_sum) {
  const double n = static_cast<double>(o.patch_size) * o.patch_size;
  double curvature = 0, residual = c0;
  if (std::isfinite(cm) && std::isfinite(cp) && cm - 2.0 * c0 + cp > 0.0) {
    curvature = cm - 2.0 * c0 + cp;
    residual = c0 - (cm - cp) * (cm - cp) / (8.0 * curvature);  // the parabola's least value
  } else {
    // At an end of the search range: the one side's slope as a parabola's.
    const double side = std::max(std::isfinite(cm) ? cm - c0 : 0.0, std::isfinite(cp) ? cp - c0 : 0.0);
    curvature = 2.0 * side;
  }
  if (!(curvature > 0.0)) return {0.0, static_cast<double>(o.search_range)};
  const double noise = std::max(residual - mean_diff * mean_diff, 0.0);
  // The offset b moves the minimum by b sum(g) / sum(g^2), sum(g^2) = n C'' / 2.
  const double offset_shift = mean_diff * gradient_sum * 2.0 / (n * curvature);
  const double rounding = o.subpixel ? 0.0 : 1.0 / 12.0;
  return {std::sqrt(2.0 * noise / (n * curvature)), std::sqrt(offset_shift * offset_shift / 2.0 + rounding)};
}

namespace {

constexpr float kNoCost = std::numeric_limits<float>::infinity();

// Everything a row's matching reads, shared by all rows.
struct MatchContext {
  const MatchOptions& opt;
  int w, h, half, range, ndisp;
  cv::Mat left, right_padded;          // right padded by `range` zero columns each side
  cv::Mat left_bad_sum, right_bad_sum;  // integral images of invalid pixels (CV_32S)
  cv::Mat left_sum, left_sqsum, right_sum, right_sqsum;  // CV_64F integrals (zero-mean costs)
  const cv::Mat& targets;
  cv::Mat left_valid, right_valid;     // CV_8UC1, nonzero where seen
  cv::Mat* sigma;                      // CV_32FC2 output (DisparitySigma), or null

  static double box(const cv::Mat& integral, int u, int v, int half) {
    using T = double;
    const int x0 = u - half, y0 = v - half, x1 = u + half + 1, y1 = v + half + 1;
    if (integral.depth() == CV_32S) {
      return static_cast<T>(integral.at<int>(y1, x1) - integral.at<int>(y0, x1) -
                            integral.at<int>(y1, x0) + integral.at<int>(y0, x0));
    }
    return integral.at<double>(y1, x1) - integral.at<double>(y0, x1) - integral.at<double>(y1, x0) +
           integral.at<double>(y0, x0);
  }
};

// The rule's constants, taken once per row from the options.
struct MatchRule {
  explicit MatchRule(const MatchContext& c)
      : zncc(c.opt.cost == MatchCost::kZncc), accept(zncc ? 1.0 - c.opt.corr_thresh : c.opt.corr_thresh),
        subpixel(c.opt.subpixel), range(c.range), ndisp(c.ndisp) {}
  bool zncc;      // accept costs at or below `accept` (1 - ncc), else below it
  double accept;
  bool subpixel;
  int range, ndisp;
};

// The decision's arithmetic on one column: plain scalars (L in decideMatch). Costs are
// float, the decision's arithmetic is double.
struct OneColumn {
  using Mask = bool;
  using Int = int;
  using Cost = float;
  using Real = double;
  static bool any(bool m) { return m; }
  static double real(float x) { return x; }
  static double real(int x) { return x; }
  static bool isFinite(float x) { return std::isfinite(x); }
  static double select(bool m, double a, double b) { return m ? a : b; }
  static double clamp(double x, double lo, double hi) { return std::clamp(x, lo, hi); }
  static void store(bool m, float* out, double x) {
    if (m) *out = static_cast<float>(x);
  }
};

// The match decision (section IV.A), one source for every path: the portable matcher and
// the AVX2 kernel's sampled columns decide one column at a time (L = OneColumn), its dense
// rows eight (L = EightColumns, AVX2). Per lane: a candidate (a target with a forward
// best disparity index `best` of cost c0) is a match if c0 passes corr_thresh (a
// cost below it; zncc's 1 - ncc at or below 1 - corr_thresh) and back_best(), the
// backward best disparity index of its right pixel, is `best` too. With subpixel, the
// parabola through the costs at best - 1, best, best + 1 (neighbour(side, lanes): the
// cost at best + side in those lanes, infinite where absent) moves the disparity by up
// to half a pixel. Writes the disparity of the matched lanes to `out`, leaves the others.
// Always inline, so that the AVX2 caller's target reaches the lanes' operations.
// (Lane values by reference: an AVX2 value passed by value to a function compiled for the
// baseline would change its calling convention.)
template <class L, class BackBest, class Neighbour>
FSLAB_ALWAYS_INLINE void decideMatch(const MatchRule& rule, const typename L::Mask& candidate,
                                     const typename L::Int& best, const typename L::Cost& c0,
                                     const BackBest& back_best, const Neighbour& neighbour, float* out) {
  using Mask = typename L::Mask;
  using Real = typename L::Real;
  const Real c0r = L::real(c0), accept(rule.accept);
  Mask ok = rule.zncc ? candidate & (c0r <= accept) : candidate & (c0r < accept);
  if (!L::any(ok)) return;
  ok = ok & (back_best() == best);
  Real disp = L::real(best - rule.range);
  if (rule.subpixel) {
    Mask sub = ok & (best > 0) & (best < rule.ndisp - 1);
    if (L::any(sub)) {
      const typename L::Cost cm = neighbour(-1, sub), cp = neighbour(+1, sub);
      sub = sub & L::isFinite(cm) & L::isFinite(cp);
      const Real cmr = L::real(cm), cpr = L::real(cp);
      const Real denom = cmr - Real(2.0) * c0r + cpr;
      const Real offset = L::clamp(Real(0.5) * (cmr - cpr) / denom, Real(-0.5), Real(0.5));
      disp = disp + L::select(sub & (denom > Real(0.0)), offset, Real(0.0));
    }
  }
  L::store(ok, out, disp);
}

// The first column at or after `from` on the sigma grid.
int firstOnGrid(int from, int step) { return (from + step - 1) / step * step; }

bool refines(const MatchOptions& o) { return o.subpixel && o.subpixel_method == SubpixelMethod::kRefined; }

PatchSums patchSums(const MatchContext& c) { return PatchSums(c.left, c.right_padded, c.half, refines(c.opt)); }

// The refined subpixel estimate (subpixel.h) of row v's matches at the multiples of u_step:
// replaces the parabola's disparity and, on the sigma grid, its sigma wherever the fit
// locates the patch (the parabola's stand elsewhere: an end of the search range, a
// neighbour's patch not seen, no texture along the row). best(u): the forward best
// disparity index of left pixel u; ssd(u, di): the exact integer SSD there, -1 if none.
// di and ssd: the caller's buffers (w and 3 w).
template <class Best, class Ssd>
void refineRow(const MatchContext& c, PatchSums& sums, int v, int u_step, cv::Mat* disparity, const Best& best,
               const Ssd& ssd, std::vector<int32_t>& di, std::vector<int32_t>& ssd3) {
  float* disp = disparity->ptr<float>(v);
  cv::Vec2f* sigma = c.sigma && v % c.opt.sigma_step == 0 ? c.sigma->ptr<cv::Vec2f>(v) : nullptr;
  sums.row(v);
  di.assign(c.w, -1);
  ssd3.resize(3 * static_cast<size_t>(c.w));
  const int u0 = firstOnGrid(c.half, u_step), u1 = c.w - c.half;
  for (int u = u0; u < u1; u += u_step) {
    if (!std::isfinite(disp[u])) continue;
    const int b = best(u);
    if (b < 1 || b > c.ndisp - 2) continue;
    int32_t* s = ssd3.data() + 3 * static_cast<size_t>(u);
    s[0] = ssd(u, b - 1);
    s[1] = ssd(u, b);
    s[2] = ssd(u, b + 1);
    if (s[0] >= 0 && s[1] >= 0 && s[2] >= 0) di[u] = b;
  }
  sums.refineMatches({u0, u1, u_step, c.range, di.data(), ssd3.data(), disp, c.opt.sigma_step, sigma});
}

// Per-row state: column sums of squared differences for each disparity.
class RowMatcher {
 public:
  explicit RowMatcher(const MatchContext& c)
      : c_(c), colsum_(c.ndisp * c.w, 0), cost_(c.ndisp * c.w, kNoCost), prefix_(c.w + 1, 0) {}

  // Column sums for row v from scratch (rows v - half .. v + half).
  void initColumnSums(int v) {
    std::fill(colsum_.begin(), colsum_.end(), 0);
    for (int y = v - c_.half; y <= v + c_.half; ++y) addRow(y, +1);
  }
  // Moves the column sums from row v - 1 to row v.
  void advanceColumnSums(int v) {
    addRow(v + c_.half, +1);
    addRow(v - c_.half - 1, -1);
  }

  // Costs of row v for every u and d (kNoCost where a patch is not fully valid).
  void computeCosts(int v) {
    const int w = c_.w, half = c_.half, range = c_.range;
    const double n = static_cast<double>(c_.opt.patch_size) * c_.opt.patch_size;
    left_ok_.assign(w, 0);
    right_ok_.assign(w, 0);
    for (int u = half; u < w - half; ++u) {
      left_ok_[u] = MatchContext::box(c_.left_bad_sum, u, v, half) == 0;
      right_ok_[u] = MatchContext::box(c_.right_bad_sum, u, v, half) == 0;
    }
    const bool zero_mean = c_.opt.cost != MatchCost::kSsd;
    if (zero_mean) {
      ls_.assign(w, 0); lss_.assign(w, 0); rs_.assign(w, 0); rss_.assign(w, 0);
      for (int u = half; u < w - half; ++u) {
        ls_[u] = MatchContext::box(c_.left_sum, u, v, half);
        lss_[u] = MatchContext::box(c_.left_sqsum, u, v, half);
        rs_[u] = MatchContext::box(c_.right_sum, u, v, half);
        rss_[u] = MatchContext::box(c_.right_sqsum, u, v, half);
      }
    }
    if (refines(c_.opt)) ssd_.assign(static_cast<size_t>(c_.ndisp) * w, -1);
    if (!zero_mean) {
      computeSsdCosts(n);
      return;
    }
    for (int di = 0; di < c_.ndisp; ++di) {
      const int d = di - range;
      const int* cs = colsum_.data() + static_cast<size_t>(di) * w;
      float* cost = cost_.data() + static_cast<size_t>(di) * w;
      prefix_[0] = 0;
      for (int u = 0; u < w; ++u) prefix_[u + 1] = prefix_[u] + cs[u];
      for (int u = 0; u < w; ++u) {
        const int r = u + d;
        if (u < half || u >= w - half || r < half || r >= w - half || !left_ok_[u] || !right_ok_[r]) {
          cost[u] = kNoCost;
          continue;
        }
        const double ssd = static_cast<double>(prefix_[u + half + 1] - prefix_[u - half]);
        if (!ssd_.empty()) ssd_[static_cast<size_t>(di) * w + u] = prefix_[u + half + 1] - prefix_[u - half];
        switch (c_.opt.cost) {
          case MatchCost::kSsd:
            cost[u] = static_cast<float>(ssd / n);
            break;
          case MatchCost::kZssd: {
            const double dm = ls_[u] - rs_[r];
            cost[u] = static_cast<float>(std::max(0.0, ssd - dm * dm / n) / n);
            break;
          }
          case MatchCost::kZncc: {
            // sum(LR) from sum((L-R)^2) = sum(L^2) + sum(R^2) - 2 sum(LR).
            const double slr = 0.5 * (lss_[u] + rss_[r] - ssd);
            const double cov = slr - ls_[u] * rs_[r] / n;
            const double varl = lss_[u] - ls_[u] * ls_[u] / n;
            const double varr = rss_[r] - rs_[r] * rs_[r] / n;
            const double denom = std::sqrt(std::max(varl, 0.0) * std::max(varr, 0.0));
            // Cost 1 - ncc so that smaller is better for every cost.
            cost[u] = denom > 1e-9 ? static_cast<float>(1.0 - cov / denom) : kNoCost;
            break;
          }
        }
      }
    }
  }

  // SSD costs of a row: box sums from prefix sums, then patches that touch an unseen
  // pixel are set to kNoCost — branch-free loops the compiler vectorises.
  void computeSsdCosts(double n) {
    const int w = c_.w, half = c_.half, range = c_.range;
    const float inv_n = static_cast<float>(1.0 / n);
    // bad_right_[x + range]: the right patch at x is unusable (x may be out of the image).
    bad_right_.assign(w + 2 * range, 1);
    for (int u = half; u < w - half; ++u) bad_right_[u + range] = !right_ok_[u];
    for (int u = 0; u < w; ++u) bad_left_[u] = (u < half || u >= w - half || !left_ok_[u]) ? 1 : 0;
    for (int di = 0; di < c_.ndisp; ++di) {
      const int* cs = colsum_.data() + static_cast<size_t>(di) * w;
      float* cost = cost_.data() + static_cast<size_t>(di) * w;
      prefix_[0] = 0;
      for (int u = 0; u < w; ++u) prefix_[u + 1] = prefix_[u] + cs[u];
      const unsigned char* bad_r = bad_right_.data() + di;  // bad_right_[u + d + range]
      for (int u = half; u < w - half; ++u) {
        const float box = static_cast<float>(prefix_[u + half + 1] - prefix_[u - half]) * inv_n;
        cost[u] = (bad_left_[u] | bad_r[u]) ? kNoCost : box;
      }
      if (!ssd_.empty()) {
        int32_t* exact = ssd_.data() + static_cast<size_t>(di) * w;
        for (int u = half; u < w - half; ++u)
          exact[u] = (bad_left_[u] | bad_r[u]) ? -1 : prefix_[u + half + 1] - prefix_[u - half];
      }
      for (int u = 0; u < half; ++u) cost[u] = kNoCost;
      for (int u = std::max(half, w - half); u < w; ++u) cost[u] = kNoCost;
    }
  }

  // Forward and backward argmins of a row over all disparities (first minimum wins, as
  // a scan in increasing disparity finds it).
  void argmins() {
    const int w = c_.w, range = c_.range;
    fwd_cost_.assign(w, kNoCost);
    fwd_di_.assign(w, -1);
    back_cost_.assign(w, kNoCost);
    back_di_.assign(w, -1);
    for (int di = 0; di < c_.ndisp; ++di) {
      const float* cost = cost_.data() + static_cast<size_t>(di) * w;
      for (int u = 0; u < w; ++u) {
        const bool better = cost[u] < fwd_cost_[u];
        fwd_cost_[u] = better ? cost[u] : fwd_cost_[u];
        fwd_di_[u] = better ? di : fwd_di_[u];
      }
      // Right pixel r is compared with left pixel l = r - d.
      const int d = di - range;
      const int r0 = std::max(0, d), r1 = std::min(w, w + d);
      const float* shifted = cost - d;  // shifted[r] = cost[r - d]
      for (int r = r0; r < r1; ++r) {
        const bool better = shifted[r] < back_cost_[r];
        back_cost_[r] = better ? shifted[r] : back_cost_[r];
        back_di_[r] = better ? di : back_di_[r];
      }
    }
  }

  // Decides the matches of row v at the given columns (decideMatch).
  void decide(int v, int u_begin, int u_step, cv::Mat* disparity) {
    const int w = c_.w, range = c_.range;
    const auto* tgt = c_.targets.ptr<unsigned char>(v);
    float* out = disparity->ptr<float>(v);
    argmins();
    const MatchRule rule(c_);
    for (int u = u_begin; u < w; u += u_step) {
      if (!tgt[u]) continue;
      // Forward: the best right pixel for left pixel u; backward: the best left pixel
      // of that right pixel, r = u + d.
      const int best = fwd_di_[u];
      decideMatch<OneColumn>(
          rule, best >= 0, best, fwd_cost_[u], [&] { return back_di_[u + best - range]; },
          [&](int side, bool) { return cost_[static_cast<size_t>(best + side) * w + u]; }, &out[u]);
    }
    if (c_.sigma && v % c_.opt.sigma_step == 0) sigmaRow(v, *disparity);
    if (refines(c_.opt)) {
      refineRow(
          c_, sums_, v, u_step, disparity, [&](int u) { return fwd_di_[u]; },
          [&](int u, int di) { return ssd_[static_cast<size_t>(di) * w + u]; }, refine_di_, refine_ssd_);
    }
  }

 private:
  void sigmaRow(int v, const cv::Mat& disparity) {
    const bool ssd = c_.opt.cost == MatchCost::kSsd;
    if (ssd) sums_.row(v);
    const float* disp = disparity.ptr<float>(v);
    cv::Vec2f* out = c_.sigma->ptr<cv::Vec2f>(v);
    const int w = c_.w, ndisp = c_.ndisp, step = c_.opt.sigma_step;
    for (int u = firstOnGrid(c_.half, step); u < w - c_.half; u += step) {
      if (!std::isfinite(disp[u])) continue;
      const int best = fwd_di_[u];
      const float cm = best > 0 ? cost_[static_cast<size_t>(best - 1) * w + u] : kNoCost;
      const float cp = best < ndisp - 1 ? cost_[static_cast<size_t>(best + 1) * w + u] : kNoCost;
      const DisparitySigma s = ssd ? disparitySigma(c_.opt, cm, fwd_cost_[u], cp, sums_.meanDiff(u, u + best),
                                                    sums_.gradientSum(u + best))
                                   : disparitySigma(c_.opt, cm, fwd_cost_[u], cp, 0.0, 0.0);
      out[u] = cv::Vec2f(static_cast<float>(s.noise), static_cast<float>(s.other));
    }
  }

  void addRow(int y, int sign) {
    const int w = c_.w;
    const unsigned char* l = c_.left.ptr<unsigned char>(y);
    const unsigned char* rp = c_.right_padded.ptr<unsigned char>(y);
    for (int di = 0; di < c_.ndisp; ++di) {
      int* cs = colsum_.data() + static_cast<size_t>(di) * w;
      const unsigned char* r = rp + di;  // rp[u + d + range] with d = di - range
      for (int u = 0; u < w; ++u) {
        const int diff = static_cast<int>(l[u]) - static_cast<int>(r[u]);
        cs[u] += sign * diff * diff;
      }
    }
  }

  const MatchContext& c_;
  std::vector<int> colsum_;
  std::vector<float> cost_;
  std::vector<int> prefix_;
  std::vector<unsigned char> left_ok_, right_ok_, bad_right_;
  std::vector<unsigned char> bad_left_ = std::vector<unsigned char>(c_.w, 1);
  std::vector<float> fwd_cost_, back_cost_;
  std::vector<int> fwd_di_, back_di_;
  std::vector<double> ls_, lss_, rs_, rss_;
  std::vector<int32_t> ssd_;  // refining: the exact SSD per disparity and column, -1 where no cost
  PatchSums sums_ = patchSums(c_);
  std::vector<int32_t> refine_di_, refine_ssd_;  // refineRow's buffers
};

#ifdef FSLAB_SIMD_X86
#define FSLAB_SSD_AVX2 1
using simd::cpuHasAvx2;

// Number of low key bits that hold the disparity index.
int keyBits(int ndisp) {
  int bits = 0;
  while ((1 << bits) < ndisp) ++bits;
  return bits;
}

// The decision's arithmetic on eight columns (L = EightColumns in decideMatch): int and
// float lanes in one AVX2 register, double lanes in two (columns 0-3, 4-7), masks as
// 32-bit lanes of all ones; the operators keep the one-column arithmetic's operations
// and rounding lane by lane.
struct Mask8 {
  __m256i m;
};
struct Int8 {
  FSLAB_TARGET_AVX2 Int8(int x) : v(_mm256_set1_epi32(x)) {}  // implicit: a constant in every lane
  FSLAB_TARGET_AVX2 explicit Int8(__m256i x) : v(x) {}
  __m256i v;
};
// Costs with their absent lanes (keys of no cost) flagged: those stand for infinity.
struct Cost8 {
  __m256 v;
  __m256i absent;
};
// isFinite's answer on Cost8 lanes: a mask kept negated, for one andnot.
struct Finite8 {
  __m256i absent;
};
struct Real8 {
  FSLAB_TARGET_AVX2 explicit Real8(double x) : lo(_mm256_set1_pd(x)), hi(lo) {}
  FSLAB_TARGET_AVX2 Real8(__m256d l, __m256d h) : lo(l), hi(h) {}
  __m256d lo, hi;
};

FSLAB_TARGET_AVX2 inline Mask8 operator&(const Mask8& a, const Mask8& b) { return {_mm256_and_si256(a.m, b.m)}; }
FSLAB_TARGET_AVX2 inline Mask8 operator&(const Mask8& a, const Finite8& b) { return {_mm256_andnot_si256(b.absent, a.m)}; }
FSLAB_TARGET_AVX2 inline Mask8 operator==(const Int8& a, const Int8& b) { return {_mm256_cmpeq_epi32(a.v, b.v)}; }
FSLAB_TARGET_AVX2 inline Mask8 operator>(const Int8& a, const Int8& b) { return {_mm256_cmpgt_epi32(a.v, b.v)}; }
FSLAB_TARGET_AVX2 inline Mask8 operator<(const Int8& a, const Int8& b) { return {_mm256_cmpgt_epi32(b.v, a.v)}; }
FSLAB_TARGET_AVX2 inline Int8 operator-(const Int8& a, const Int8& b) { return Int8(_mm256_sub_epi32(a.v, b.v)); }
#define FSLAB_REAL8_OP(op, intrinsic)                                               \
  FSLAB_TARGET_AVX2 inline Real8 operator op(const Real8& a, const Real8& b) {      \
    return {intrinsic(a.lo, b.lo), intrinsic(a.hi, b.hi)};                          \
  }
FSLAB_REAL8_OP(+, _mm256_add_pd)
FSLAB_REAL8_OP(-, _mm256_sub_pd)
FSLAB_REAL8_OP(*, _mm256_mul_pd)
FSLAB_REAL8_OP(/, _mm256_div_pd)
#undef FSLAB_REAL8_OP
// Two 4 x 64-bit masks as one 8 x 32-bit mask (lanes in order after permute 0xD8).
FSLAB_TARGET_AVX2 inline Mask8 packMasks(__m256d lo, __m256d hi) {
  const __m256i packed = _mm256_packs_epi32(_mm256_castpd_si256(lo), _mm256_castpd_si256(hi));
  return {_mm256_permute4x64_epi64(packed, 0xD8)};
}
FSLAB_TARGET_AVX2 inline Mask8 operator<(const Real8& a, const Real8& b) {
  return packMasks(_mm256_cmp_pd(a.lo, b.lo, _CMP_LT_OQ), _mm256_cmp_pd(a.hi, b.hi, _CMP_LT_OQ));
}
FSLAB_TARGET_AVX2 inline Mask8 operator<=(const Real8& a, const Real8& b) {
  return packMasks(_mm256_cmp_pd(a.lo, b.lo, _CMP_LE_OQ), _mm256_cmp_pd(a.hi, b.hi, _CMP_LE_OQ));
}
FSLAB_TARGET_AVX2 inline Mask8 operator>(const Real8& a, const Real8& b) {
  return packMasks(_mm256_cmp_pd(a.lo, b.lo, _CMP_GT_OQ), _mm256_cmp_pd(a.hi, b.hi, _CMP_GT_OQ));
}

struct EightColumns {
  using Mask = Mask8;
  using Int = Int8;
  using Cost = Cost8;
  using Real = Real8;
  FSLAB_TARGET_AVX2 static bool any(const Mask8& x) { return !_mm256_testz_si256(x.m, x.m); }
  FSLAB_TARGET_AVX2 static Real8 real(const Cost8& x) {
    return {_mm256_cvtps_pd(_mm256_castps256_ps128(x.v)), _mm256_cvtps_pd(_mm256_extractf128_ps(x.v, 1))};
  }
  FSLAB_TARGET_AVX2 static Real8 real(const Int8& x) {
    return {_mm256_cvtepi32_pd(_mm256_castsi256_si128(x.v)), _mm256_cvtepi32_pd(_mm256_extracti128_si256(x.v, 1))};
  }
  static Finite8 isFinite(const Cost8& x) { return {x.absent}; }
  FSLAB_TARGET_AVX2 static Real8 select(const Mask8& x, const Real8& a, const Real8& b) {
    const __m256d lo = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(x.m)));
    const __m256d hi = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(x.m, 1)));
    return {_mm256_blendv_pd(b.lo, a.lo, lo), _mm256_blendv_pd(b.hi, a.hi, hi)};
  }
  // std::clamp's value wherever x is a number (the decision clamps finite offsets only).
  FSLAB_TARGET_AVX2 static Real8 clamp(const Real8& x, const Real8& lo, const Real8& hi) {
    return {_mm256_min_pd(_mm256_max_pd(x.lo, lo.lo), hi.lo), _mm256_min_pd(_mm256_max_pd(x.hi, lo.hi), hi.hi)};
  }
  FSLAB_TARGET_AVX2 static void store(const Mask8& x, float* out, const Real8& value) {
    const __m256 f = _mm256_set_m128(_mm256_cvtpd_ps(value.hi), _mm256_cvtpd_ps(value.lo));
    _mm256_storeu_ps(out, _mm256_blendv_ps(_mm256_loadu_ps(out), f, _mm256_castsi256_ps(x.m)));
  }
};

// The ssd matcher on AVX2 for up to 8 * NV disparities. Column sums are stored
// disparity-minor ([u][8 NV] int32), so a column's update and the box sum's slide along
// the row each take NV vector operations for all disparities. Each cost becomes a key
// (ssd << bits) | di — or INT_MAX where a patch is not fully valid — so that one integer
// min over disparities gives the least cost and, on a tie, the lowest disparity, as the
// portable path's scan in increasing disparity does. The backward argmin runs in the
// same pass: lane j of a rolling state holds the best key so far of right pixel
// r = u + j - range; after column u, lane 0 is complete and the state moves down a lane.
template <int NV>
class SsdRowKernel {
 public:
  static constexpr int kLanes = 8 * NV;

  explicit SsdRowKernel(const MatchContext& c)
      : c_(c),
        bits_(keyBits(c.ndisp)),
        pad_(c.range + kLanes),
        colsum_(static_cast<size_t>(c.w) * kLanes, 0),
        keys_(c_.opt.subpixel || c.sigma ? static_cast<size_t>(c.w) * kLanes : 0),
        fwd_(c.w, kInvalid),
        back_(c.w + 2 * pad_, kInvalid),
        mask_left_(c.w, kInvalid),
        mask_right_(c.w + 2 * pad_, kInvalid),
        inv_n_(static_cast<float>(1.0 / (static_cast<double>(c.opt.patch_size) * c.opt.patch_size))) {
    for (int j = 0; j < kLanes; ++j) lane_di_[j] = j < c.ndisp ? j : kInvalid;
  }

  // Whether the keys fit in int32 for these options.
  static bool fits(const MatchContext& c) {
    const long long n = static_cast<long long>(c.opt.patch_size) * c.opt.patch_size;
    return c.ndisp <= kLanes && (n * 255 * 255) < (1LL << (31 - keyBits(c.ndisp)));
  }

  FSLAB_TARGET_AVX2 void initColumnSums(int v) {
    std::fill(colsum_.begin(), colsum_.end(), 0);
    std::fill(bad_left_.begin(), bad_left_.end(), 0);
    std::fill(bad_right_.begin(), bad_right_.end(), 0);
    for (int y = v - c_.half; y <= v + c_.half; ++y) updateColumns(y, -1);
  }
  FSLAB_TARGET_AVX2 void advanceColumnSums(int v) { updateColumns(v + c_.half, v - c_.half - 1); }

  // Forward and backward best keys of row v.
  FSLAB_TARGET_AVX2 void rowKeys(int v) {
    rowMasks(v);
    const int w = c_.w, half = c_.half, range = c_.range, bits = bits_;
    const __m256i invalid = _mm256_set1_epi32(kInvalid);
    const __m256i down = _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 0);
    __m256i lane_di[NV], box[NV], state[NV];
    for (int k = 0; k < NV; ++k) {
      lane_di[k] = load(lane_di_ + 8 * k);
      box[k] = _mm256_setzero_si256();
      state[k] = invalid;
      for (int x = 0; x <= 2 * half; ++x) box[k] = _mm256_add_epi32(box[k], load(col(x) + 8 * k));
    }
    std::fill(back_.begin(), back_.end(), kInvalid);
    // Local pointers: the stores below must not make the compiler reload them.
    const int32_t* __restrict cs = colsum_.data();
    const int32_t* __restrict mask_left = mask_left_.data();
    const int32_t* __restrict mask_right = mask_right_.data();
    int32_t* __restrict keys = keys_.empty() ? nullptr : keys_.data();
    int32_t* __restrict fwd = fwd_.data();
    int32_t* __restrict back = back_.data() + pad_ - range;  // back[u] is right pixel u - range
    for (int u = half; u < w - half; ++u) {
      __m256i key[NV];
      const __m256i left_bad = _mm256_set1_epi32(mask_left[u]);
      const int32_t* enter = cs + static_cast<size_t>(u + half) * kLanes;
      const int32_t* leave = cs + static_cast<size_t>(u - half - 1) * kLanes;
      for (int k = 0; k < NV; ++k) {
        if (u > half) box[k] = _mm256_add_epi32(box[k], _mm256_sub_epi32(load(enter + 8 * k), load(leave + 8 * k)));
        const __m256i bad = _mm256_or_si256(left_bad, load(mask_right + u + 8 * k));
        key[k] = _mm256_or_si256(_mm256_or_si256(_mm256_slli_epi32(box[k], bits), lane_di[k]), bad);
        if (keys) store(keys + static_cast<size_t>(u) * kLanes + 8 * k, key[k]);
        state[k] = _mm256_min_epi32(state[k], key[k]);
      }
      __m256i m = key[0];
      for (int k = 1; k < NV; ++k) m = _mm256_min_epi32(m, key[k]);
      m = _mm256_min_epi32(m, _mm256_permute2x128_si256(m, m, 1));
      m = _mm256_min_epi32(m, _mm256_shuffle_epi32(m, 0x4E));
      m = _mm256_min_epi32(m, _mm256_shuffle_epi32(m, 0xB1));
      fwd[u] = _mm256_cvtsi256_si32(m);
      back[u] = _mm256_cvtsi256_si32(state[0]);
      __m256i moved[NV];
      for (int k = 0; k < NV; ++k) moved[k] = _mm256_permutevar8x32_epi32(state[k], down);
      for (int k = 0; k + 1 < NV; ++k) state[k] = _mm256_blend_epi32(moved[k], moved[k + 1], 0x80);
      state[NV - 1] = _mm256_blend_epi32(moved[NV - 1], invalid, 0x80);
    }
    // The right pixels whose last candidate was the row's last left pixel.
    alignas(32) int32_t rest[kLanes];
    for (int k = 0; k < NV; ++k) store(rest + 8 * k, state[k]);
    for (int j = 0; j < c_.ndisp; ++j) back_[pad_ + w - half + j - range] = rest[j];
  }

  // Decides the matches of row v at the given columns (section IV.A).
  void decide(int v, int u_step, cv::Mat* disparity) {
    if (u_step == 1) decideDense(v, disparity); else decideRange(v, 0, c_.w, u_step, disparity);
    if (c_.sigma && v % c_.opt.sigma_step == 0) sigmaRow(v, *disparity);
    if (refines(c_.opt)) {
      const int32_t di_mask = (1 << bits_) - 1;
      refineRow(
          c_, sums_, v, u_step, disparity, [&](int u) { return fwd_[u] == kInvalid ? -1 : fwd_[u] & di_mask; },
          [&](int u, int di) {
            const int32_t key = keys_[static_cast<size_t>(u) * kLanes + di];
            return key == kInvalid ? -1 : key >> bits_;
          },
          refine_di_, refine_ssd_);
    }
  }

 private:
  void sigmaRow(int v, const cv::Mat& disparity) {
    sums_.row(v);
    const int32_t di_mask = (1 << bits_) - 1;
    const float* disp = disparity.ptr<float>(v);
    cv::Vec2f* out = c_.sigma->ptr<cv::Vec2f>(v);
    const int w = c_.w, ndisp = c_.ndisp, step = c_.opt.sigma_step;
    for (int u = firstOnGrid(c_.half, step); u < w - c_.half; u += step) {
      if (!std::isfinite(disp[u])) continue;
      const int best = fwd_[u] & di_mask;
      const int32_t* k = keys_.data() + static_cast<size_t>(u) * kLanes;
      const float cm = best > 0 ? costOf(k[best - 1]) : kNoCost;
      const float cp = best < ndisp - 1 ? costOf(k[best + 1]) : kNoCost;
      const DisparitySigma s = disparitySigma(c_.opt, cm, costOf(fwd_[u]), cp, sums_.meanDiff(u, u + best),
                                              sums_.gradientSum(u + best));
      out[u] = cv::Vec2f(static_cast<float>(s.noise), static_cast<float>(s.other));
    }
  }
  float costOf(int32_t key) const { return key == kInvalid ? kNoCost : static_cast<float>(key >> bits_) * inv_n_; }

  // Decides the matches of row v at u = u_begin, u_begin + u_step, ... (decideMatch).
  void decideRange(int v, int u_begin, int u_end, int u_step, cv::Mat* disparity) const {
    const int w = c_.w, half = c_.half, range = c_.range;
    const int32_t di_mask = (1 << bits_) - 1;
    const auto* tgt = c_.targets.ptr<unsigned char>(v);
    float* out = disparity->ptr<float>(v);
    const MatchRule rule(c_);
    for (int u = u_begin; u < u_end; u += u_step) {
      if (!tgt[u] || u < half || u >= w - half) continue;
      const int32_t fk = fwd_[u];
      const int best = fk == kInvalid ? -1 : fk & di_mask;
      decideMatch<OneColumn>(
          rule, best >= 0, best, costOf(fk),
          [&] {
            const int32_t bk = back_[pad_ + u + best - range];
            return bk == kInvalid ? -1 : bk & di_mask;
          },
          [&](int side, bool) { return costOf(keys_[static_cast<size_t>(u) * kLanes + best + side]); }, &out[u]);
    }
  }

  // decideRange for every column (u_step 1), eight columns at a time (decideMatch on
  // EightColumns; matcher_test compares the paths' disparities).
  FSLAB_TARGET_AVX2 void decideDense(int v, cv::Mat* disparity) const {
    const int w = c_.w, half = c_.half, range = c_.range;
    const auto* tgt = c_.targets.ptr<unsigned char>(v);
    float* out = disparity->ptr<float>(v);
    MatchRule rule(c_);
    rule.zncc = false;  // the kernel runs for ssd only (avx2Vectors), which the compiler then knows
    const __m256i invalid = _mm256_set1_epi32(kInvalid), di_mask = _mm256_set1_epi32((1 << bits_) - 1);
    const __m256i last = _mm256_set1_epi32(c_.ndisp - 1);
    const int32_t* back = back_.data() + pad_ - range;
    // costOf on eight keys, absent ones flagged (constants in registers: `out` may alias
    // the members).
    const __m128i bits = _mm_cvtsi32_si128(bits_);
    const __m256 inv_n = _mm256_set1_ps(inv_n_);
    auto costs = [=](__m256i keys) FSLAB_TARGET_AVX2 {
      return Cost8{_mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_sra_epi32(keys, bits)), inv_n),
                   _mm256_cmpeq_epi32(keys, invalid)};
    };
    int u = half;
    for (; u + 8 <= w - half; u += 8) {
      const __m256i fk = load(fwd_.data() + u);
      // Targets with a forward cost.
      const Mask8 candidate{_mm256_andnot_si256(_mm256_cmpeq_epi32(fk, invalid),
                                                _mm256_cmpgt_epi32(load8(tgt + u), _mm256_setzero_si256()))};
      // The backward best and the neighbours' keys by scalar loads (faster here than
      // gathers), at best clamped to a disparity, so that lanes without a match read
      // inside the row too.
      alignas(32) int32_t best_of[8];
      store(best_of, _mm256_min_epi32(_mm256_and_si256(fk, di_mask), last));
      auto back_best = [&]() FSLAB_TARGET_AVX2 {
        alignas(32) int32_t bk[8];
        for (int i = 0; i < 8; ++i) bk[i] = back[u + i + best_of[i]];
        return Int8(_mm256_and_si256(load(bk), di_mask));
      };
      auto neighbour = [&](int side, const Mask8& lanes) FSLAB_TARGET_AVX2 {
        alignas(32) int32_t k[8];
        for (int i = 0; i < 8; ++i) k[i] = keys_[static_cast<size_t>(u + i) * kLanes + best_of[i] + side];
        return costs(_mm256_or_si256(load(k), _mm256_andnot_si256(lanes.m, invalid)));
      };
      decideMatch<EightColumns>(rule, candidate, Int8(_mm256_and_si256(fk, di_mask)), costs(fk), back_best, neighbour,
                                out + u);
    }
    decideRange(v, u, w - half, 1, disparity);
  }

  static constexpr int32_t kInvalid = std::numeric_limits<int32_t>::max();

  FSLAB_TARGET_AVX2 static __m256i load(const int32_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  }
  FSLAB_TARGET_AVX2 static void store(int32_t* p, __m256i x) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), x);
  }
  FSLAB_TARGET_AVX2 static __m256i load8(const unsigned char* p) {
    return _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
  }
  int32_t* col(int u) { return colsum_.data() + static_cast<size_t>(u) * kLanes; }

  // Adds row y_add's squared differences to the column sums and, if y_sub >= 0, removes
  // row y_sub's: (a - b)^2 - (c - e)^2 = (a - b - c + e)(a - b + c - e), one multiply.
  FSLAB_TARGET_AVX2 void updateColumns(int y_add, int y_sub) {
    const int w = c_.w;
    countInvalid(c_.left_valid, y_add, y_sub, bad_left_.data());
    countInvalid(c_.right_valid, y_add, y_sub, bad_right_.data());
    const unsigned char* la = c_.left.ptr<unsigned char>(y_add);
    const unsigned char* ra = c_.right_padded.ptr<unsigned char>(y_add);
    if (y_sub < 0) {
      for (int u = 0; u < w; ++u) {
        const __m256i l = _mm256_set1_epi32(la[u]);
        int32_t* cs = col(u);
        for (int k = 0; k < NV; ++k) {
          const __m256i d = _mm256_sub_epi32(l, load8(ra + u + 8 * k));
          store(cs + 8 * k, _mm256_add_epi32(load(cs + 8 * k), _mm256_mullo_epi32(d, d)));
        }
      }
      return;
    }
    const unsigned char* ls = c_.left.ptr<unsigned char>(y_sub);
    const unsigned char* rs = c_.right_padded.ptr<unsigned char>(y_sub);
    for (int u = 0; u < w; ++u) {
      const __m256i l_add = _mm256_set1_epi32(la[u]), l_sub = _mm256_set1_epi32(ls[u]);
      int32_t* cs = col(u);
      for (int k = 0; k < NV; ++k) {
        const __m256i da = _mm256_sub_epi32(l_add, load8(ra + u + 8 * k));
        const __m256i ds = _mm256_sub_epi32(l_sub, load8(rs + u + 8 * k));
        const __m256i delta = _mm256_mullo_epi32(_mm256_sub_epi32(da, ds), _mm256_add_epi32(da, ds));
        store(cs + 8 * k, _mm256_add_epi32(load(cs + 8 * k), delta));
      }
    }
  }

  // Per column, the number of invalid pixels in the patch's rows (like the column sums).
  FSLAB_TARGET_AVX2 void countInvalid(const cv::Mat& valid, int y_add, int y_sub, int32_t* __restrict count) const {
    const unsigned char* __restrict a = valid.ptr<unsigned char>(y_add);
    if (y_sub < 0) {
      for (int u = 0; u < c_.w; ++u) count[u] += a[u] == 0;
      return;
    }
    const unsigned char* __restrict s = valid.ptr<unsigned char>(y_sub);
    for (int u = 0; u < c_.w; ++u) count[u] += static_cast<int32_t>(a[u] == 0) - static_cast<int32_t>(s[u] == 0);
  }

  // mask_left_[u], mask_right_[x + range] for u, x in [half, w - half): 0 where the left
  // patch at u (the right patch at x) is fully valid, INT_MAX otherwise (OR-ed into the
  // keys; x outside that range stays INT_MAX). Branch-free, both sums in one loop.
  void rowMasks(int) {
    const int w = c_.w, half = c_.half;
    const int32_t* __restrict cl = bad_left_.data();
    const int32_t* __restrict cr = bad_right_.data();
    int32_t* __restrict ml = mask_left_.data();
    int32_t* __restrict mr = mask_right_.data() + c_.range;
    int32_t bad_l = 0, bad_r = 0;
    for (int x = 0; x < 2 * half; ++x) bad_l += cl[x], bad_r += cr[x];
    for (int u = half; u < w - half; ++u) {
      bad_l += cl[u + half];
      bad_r += cr[u + half];
      ml[u] = -static_cast<int32_t>(bad_l != 0) & kInvalid;
      mr[u] = -static_cast<int32_t>(bad_r != 0) & kInvalid;
      bad_l -= cl[u - half];
      bad_r -= cr[u - half];
    }
  }

  const MatchContext& c_;
  const int bits_, pad_;
  std::vector<int32_t> colsum_, keys_, fwd_, back_, mask_left_, mask_right_;
  std::vector<int32_t> bad_left_ = std::vector<int32_t>(c_.w, 0), bad_right_ = std::vector<int32_t>(c_.w, 0);
  alignas(32) int32_t lane_di_[kLanes];
  const float inv_n_;
  PatchSums sums_ = patchSums(c_);
  std::vector<int32_t> refine_di_, refine_ssd_;  // refineRow's buffers
};

// Runs the AVX2 kernel over the sampled rows [i0, i1).
template <int NV>
void matchRowsAvx2(const MatchContext& c, int v_first, int step, int i0, int i1, cv::Mat* disparity) {
  SsdRowKernel<NV> k(c);
  for (int i = i0; i < i1; ++i) {
    const int v = v_first + i * step;
    if (step == 1 && i > i0) k.advanceColumnSums(v); else k.initColumnSums(v);
    k.rowKeys(v);
    k.decide(v, step, disparity);
  }
}

// How many 8-lane vectors the AVX2 kernel needs for these options (0: not usable).
int avx2Vectors(const MatchContext& c) {
  if (!c.opt.vectorised || c.opt.cost != MatchCost::kSsd || !cpuHasAvx2()) return 0;
  const int nv = (c.ndisp + 7) / 8;
  switch (nv) {
    case 1: return SsdRowKernel<1>::fits(c) ? 1 : 0;
    case 2: return SsdRowKernel<2>::fits(c) ? 2 : 0;
    case 3: return SsdRowKernel<3>::fits(c) ? 3 : 0;
    case 4: return SsdRowKernel<4>::fits(c) ? 4 : 0;
    default: return 0;
  }
}
#endif  // FSLAB_SSD_AVX2

void checkInputs(const cv::Mat& left, const cv::Mat& right, const cv::Mat& left_valid,
                 const cv::Mat& right_valid, const cv::Mat& targets, const MatchOptions& o) {
  if (left.empty() || right.empty()) throw InputError("matching: an image is empty");
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1)
    throw InputError("matching: images must be 8-bit grey");
  if (left.size() != right.size() || left_valid.size() != left.size() ||
      right_valid.size() != left.size() || targets.size() != left.size())
    throw InputError("matching: the rectified images and masks differ in size");
  if (o.patch_size < 3 || o.patch_size % 2 == 0)
    throw InputError("patch_size: must be odd and >= 3");
  if (o.search_range < 1) throw InputError("search range: must be >= 1 px");
  if (o.sample < 1) throw InputError("sample: must be >= 1");
  if (!std::isfinite(o.corr_thresh)) throw InputError("corr_thresh: must be finite");
}

}  // namespace

cv::Mat matchBidirectional(const cv::Mat& left, const cv::Mat& right, const cv::Mat& left_valid,
                           const cv::Mat& right_valid, const cv::Mat& targets,
                           const MatchOptions& options, cv::Mat* sigma) {
  checkInputs(left, right, left_valid, right_valid, targets, options);
  const int w = left.cols, h = left.rows;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  cv::Mat disparity(h, w, CV_32FC1);  // NaN-filled below, each row band by its own thread
  if (sigma) {
    if (options.sigma_step < 1) throw InputError("sigma_step: must be >= 1");
    sigma->create(h, w, CV_32FC2);
  }
  const int half = options.patch_size / 2;
  if (w < options.patch_size || h < options.patch_size) {
    disparity.setTo(kNaN);
    if (sigma) sigma->setTo(kNaN);
    return disparity;
  }

  MatchContext c{options, w, h, half, options.search_range, 2 * options.search_range + 1,
                 left, {}, {}, {}, {}, {}, {}, {}, targets, left_valid, right_valid, sigma};
  // Extra zero columns on the right for the AVX2 kernel's disparity lanes past ndisp.
  cv::copyMakeBorder(right, c.right_padded, 0, 0, c.range, c.range + 32, cv::BORDER_CONSTANT, 0);
#ifdef FSLAB_SSD_AVX2
  const int nv = avx2Vectors(c);
#else
  const int nv = 0;
#endif
  if (nv == 0) {  // the AVX2 kernel counts invalid pixels itself
    cv::integral(left_valid == 0, c.left_bad_sum, CV_32S);
    cv::integral(right_valid == 0, c.right_bad_sum, CV_32S);
  }
  if (options.cost != MatchCost::kSsd) {
    cv::integral(left, c.left_sum, c.left_sqsum, CV_64F, CV_64F);
    cv::integral(right, c.right_sum, c.right_sqsum, CV_64F, CV_64F);
  }

  const int step = options.sample;
  const int v_first = ((half + step - 1) / step) * step;  // first sampled row with a full patch
  const int v_end = h - half;
  if (v_first >= v_end) {
    disparity.setTo(kNaN);
    if (sigma) sigma->setTo(kNaN);
    return disparity;
  }
  const int nrows = (v_end - v_first + step - 1) / step;
  // Four row bands per thread, so that a core that another process holds delays the
  // result less; dense bands at least a patch tall (each starts its column sums afresh).
  const int max_stripes = step == 1 ? nrows / (2 * half + 1) : nrows;
  const int nstripes = std::max(1, std::min(4 * cv::getNumThreads(), max_stripes));
  parallelFor(cv::Range(0, nstripes), [&](const cv::Range& stripes) {
    for (int s = stripes.start; s < stripes.end; ++s) {
      const int i0 = static_cast<int>(static_cast<long long>(nrows) * s / nstripes);
      const int i1 = static_cast<int>(static_cast<long long>(nrows) * (s + 1) / nstripes);
      const int row0 = s == 0 ? 0 : v_first + i0 * step, row1 = s + 1 == nstripes ? h : v_first + i1 * step;
      disparity.rowRange(row0, row1).setTo(kNaN);
      if (sigma) sigma->rowRange(row0, row1).setTo(kNaN);
#ifdef FSLAB_SSD_AVX2
      switch (nv) {
        case 1: matchRowsAvx2<1>(c, v_first, step, i0, i1, &disparity); continue;
        case 2: matchRowsAvx2<2>(c, v_first, step, i0, i1, &disparity); continue;
        case 3: matchRowsAvx2<3>(c, v_first, step, i0, i1, &disparity); continue;
        case 4: matchRowsAvx2<4>(c, v_first, step, i0, i1, &disparity); continue;
        default: break;
      }
#endif
      RowMatcher m(c);
      for (int i = i0; i < i1; ++i) {
        const int v = v_first + i * step;
        // Dense: slide the column sums down one row; sampled: rows are far apart.
        if (step == 1 && i > i0) m.advanceColumnSums(v); else m.initColumnSums(v);
        m.computeCosts(v);
        m.decide(v, 0, step, &disparity);
      }
    }
  }, nstripes);
  return disparity;
}

}  // namespace fslab
