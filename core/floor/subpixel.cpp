#include "core/floor/subpixel.h"

#include "core/util/simd.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>

namespace fslab {

PatchSums::PatchSums(const cv::Mat& left, const cv::Mat& right_padded, int half, bool refine)
    : left_(left), right_(right_padded), half_(half), channels_(refine ? kChannels : 2),
      n_(static_cast<double>(2 * half + 1) * (2 * half + 1)), avx2_(simd::cpuLevel() != simd::Level::kBaseline) {
  for (int ch = 0; ch < channels_; ++ch) {
    const int cols = ch == kL || ch == kLL ? left.cols : right_padded.cols;
    col_[ch].assign(cols, 0);
    prefix_[ch].assign(cols + 1, 0);
  }
  if (refine) {
    for (std::vector<double>* m : {&rr_, &mr_, &mg_, &vrr_, &vrg_, &vgg_, &det_}) m->assign(right_padded.cols, 0.0);
  }
}

namespace {

// The column sums' update for one image row: row `a` added and, unless b is null, row `b`
// removed, every channel in one pass (a^2 - b^2 = (a - b)(a + b)). Written once, inlined
// into each level's wrapper below so that the vectoriser uses that level's multiplies.
// R(x) R(x + 1) and (R(x + 1) - R(x - 1))^2 are 0 where a neighbour is off the padded
// row (padding columns, which no fitted patch reaches).
struct SlideRows {
  const unsigned char *la, *lb, *ra, *rb;  // left and right rows added (a) and removed (b, or null)
  int wl, wr;
  int32_t *cl, *cr, *cll, *crr, *crr1, *cgg;  // cll.. null without refining
};

FSLAB_ALWAYS_INLINE void slideBody(const SlideRows& s) {
  const int wl = s.wl, wr = s.wr;  // locals: the stores below could alias the struct
  const unsigned char* __restrict la = s.la;
  const unsigned char* __restrict ra = s.ra;
  int32_t* __restrict cl = s.cl;
  int32_t* __restrict cr = s.cr;
  if (!s.lb) {
    for (int x = 0; x < wl; ++x) cl[x] += la[x];
    for (int x = 0; x < wr; ++x) cr[x] += ra[x];
    if (!s.cll) return;
    int32_t* __restrict cll = s.cll;
    int32_t* __restrict crr = s.crr;
    int32_t* __restrict crr1 = s.crr1;
    int32_t* __restrict cgg = s.cgg;
    for (int x = 0; x < wl; ++x) cll[x] += la[x] * la[x];
    for (int x = 0; x < wr; ++x) crr[x] += ra[x] * ra[x];
    for (int x = 0; x + 1 < wr; ++x) crr1[x] += ra[x] * ra[x + 1];
    for (int x = 1; x + 1 < wr; ++x) {
      const int g = ra[x + 1] - ra[x - 1];
      cgg[x] += g * g;
    }
    return;
  }
  const unsigned char* __restrict lb = s.lb;
  const unsigned char* __restrict rb = s.rb;
  if (!s.cll) {
    for (int x = 0; x < wl; ++x) cl[x] += la[x] - lb[x];
    for (int x = 0; x < wr; ++x) cr[x] += ra[x] - rb[x];
    return;
  }
  int32_t* __restrict cll = s.cll;
  int32_t* __restrict crr = s.crr;
  int32_t* __restrict crr1 = s.crr1;
  int32_t* __restrict cgg = s.cgg;
  for (int x = 0; x < wl; ++x) {
    const int a = la[x], b = lb[x];
    cl[x] += a - b;
    cll[x] += (a - b) * (a + b);
  }
  for (int x = 0; x < wr; ++x) {
    const int a = ra[x], b = rb[x];
    cr[x] += a - b;
    crr[x] += (a - b) * (a + b);
  }
  for (int x = 0; x + 1 < wr; ++x) crr1[x] += ra[x] * ra[x + 1] - rb[x] * rb[x + 1];
  for (int x = 1; x + 1 < wr; ++x) {
    const int ga = ra[x + 1] - ra[x - 1], gb = rb[x + 1] - rb[x - 1];
    cgg[x] += (ga - gb) * (ga + gb);
  }
}

void slideBaseline(const SlideRows& s) { slideBody(s); }
#ifdef FSLAB_SIMD_X86
FSLAB_TARGET_AVX2 void slideAvx2(const SlideRows& s) { slideBody(s); }
#endif

// The right patches' moments at padded columns [r0, r1) from the prefix sums (exact
// integers in doubles): the means of R and of g, the centred second moments of (R, g)
// and their determinant. Written once, inlined into each level's wrapper.
struct RowMoments {
  const double *pr, *prr, *prr1, *pgg;  // prefix sums
  int half, r0, r1;
  double inv_n;
  double *rr, *mr, *mg, *vrr, *vrg, *vgg, *det;
};

FSLAB_ALWAYS_INLINE void momentsBody(const RowMoments& m) {
  const int h = m.half;
  const double* __restrict pr = m.pr;
  const double* __restrict prr = m.prr;
  const double* __restrict prr1 = m.prr1;
  const double* __restrict pgg = m.pgg;
  double* __restrict rr = m.rr;
  double* __restrict mrs = m.mr;
  double* __restrict mgs = m.mg;
  double* __restrict vrrs = m.vrr;
  double* __restrict vrgs = m.vrg;
  double* __restrict vggs = m.vgg;
  double* __restrict dets = m.det;
  const double inv_n = m.inv_n;
  const int r0 = m.r0, r1 = m.r1;
  for (int r = r0; r < r1; ++r) {
    const double sr = pr[r + h + 1] - pr[r - h], srr = prr[r + h + 1] - prr[r - h];
    const double sg = (pr[r + h + 2] - pr[r - h + 1]) - (pr[r + h] - pr[r - h - 1]);
    // sum R(x) R(x + 1) - sum R(x) R(x - 1) over the patch at r.
    const double srg = (prr1[r + h + 1] - prr1[r - h]) - (prr1[r + h] - prr1[r - h - 1]);
    const double sgg = pgg[r + h + 1] - pgg[r - h];
    const double mr = sr * inv_n, mg = sg * inv_n;
    const double vrr = srr - sr * mr, vrg = srg - sr * mg, vgg = sgg - sg * mg;
    rr[r] = srr;
    mrs[r] = mr;
    mgs[r] = mg;
    vrrs[r] = vrr;
    vrgs[r] = vrg;
    vggs[r] = vgg;
    dets[r] = vrr * vgg - vrg * vrg;
  }
}

void momentsBaseline(const RowMoments& m) { momentsBody(m); }
#ifdef FSLAB_SIMD_X86
// momentsBody four columns at a time (GCC does not vectorise its loop), in the same
// operations and order, so its values are the baseline's bit for bit.
FSLAB_TARGET_AVX2 void momentsAvx2(const RowMoments& m) {
  const int h = m.half, r0 = m.r0, r1 = m.r1;
  const __m256d inv_n = _mm256_set1_pd(m.inv_n);
  int r = r0;
  for (; r + 4 <= r1; r += 4) {
    const __m256d sr = _mm256_sub_pd(_mm256_loadu_pd(m.pr + r + h + 1), _mm256_loadu_pd(m.pr + r - h));
    const __m256d srr = _mm256_sub_pd(_mm256_loadu_pd(m.prr + r + h + 1), _mm256_loadu_pd(m.prr + r - h));
    const __m256d sg = _mm256_sub_pd(_mm256_sub_pd(_mm256_loadu_pd(m.pr + r + h + 2), _mm256_loadu_pd(m.pr + r - h + 1)),
                                     _mm256_sub_pd(_mm256_loadu_pd(m.pr + r + h), _mm256_loadu_pd(m.pr + r - h - 1)));
    const __m256d srg = _mm256_sub_pd(_mm256_sub_pd(_mm256_loadu_pd(m.prr1 + r + h + 1), _mm256_loadu_pd(m.prr1 + r - h)),
                                      _mm256_sub_pd(_mm256_loadu_pd(m.prr1 + r + h), _mm256_loadu_pd(m.prr1 + r - h - 1)));
    const __m256d sgg = _mm256_sub_pd(_mm256_loadu_pd(m.pgg + r + h + 1), _mm256_loadu_pd(m.pgg + r - h));
    const __m256d mr = _mm256_mul_pd(sr, inv_n), mg = _mm256_mul_pd(sg, inv_n);
    const __m256d vrr = _mm256_sub_pd(srr, _mm256_mul_pd(sr, mr));
    const __m256d vrg = _mm256_sub_pd(srg, _mm256_mul_pd(sr, mg));
    const __m256d vgg = _mm256_sub_pd(sgg, _mm256_mul_pd(sg, mg));
    _mm256_storeu_pd(m.rr + r, srr);
    _mm256_storeu_pd(m.mr + r, mr);
    _mm256_storeu_pd(m.mg + r, mg);
    _mm256_storeu_pd(m.vrr + r, vrr);
    _mm256_storeu_pd(m.vrg + r, vrg);
    _mm256_storeu_pd(m.vgg + r, vgg);
    _mm256_storeu_pd(m.det + r, _mm256_sub_pd(_mm256_mul_pd(vrr, vgg), _mm256_mul_pd(vrg, vrg)));
  }
  RowMoments rest = m;
  rest.r0 = r;
  momentsBody(rest);
}
#endif

}  // namespace

void PatchSums::row(int v) {
  if (v == row_) return;
  if (v == row_ + 1) {
    slide(v + half_, v - half_ - 1);
  } else {
    for (int ch = 0; ch < channels_; ++ch) std::fill(col_[ch].begin(), col_[ch].end(), 0);
    for (int y = v - half_; y <= v + half_; ++y) slide(y, -1);
  }
  row_ = v;
  prefixes();
}

void PatchSums::slide(int y_add, int y_sub) {
  const bool refine = channels_ == kChannels;
  SlideRows s{left_.ptr<unsigned char>(y_add),
              y_sub >= 0 ? left_.ptr<unsigned char>(y_sub) : nullptr,
              right_.ptr<unsigned char>(y_add),
              y_sub >= 0 ? right_.ptr<unsigned char>(y_sub) : nullptr,
              left_.cols,
              right_.cols,
              col_[kL].data(),
              col_[kR].data(),
              refine ? col_[kLL].data() : nullptr,
              refine ? col_[kRR].data() : nullptr,
              refine ? col_[kRR1].data() : nullptr,
              refine ? col_[kGG].data() : nullptr};
#ifdef FSLAB_SIMD_X86
  if (avx2_) {
    slideAvx2(s);
    return;
  }
#endif
  slideBaseline(s);
}

// The prefix sums (doubles, exact: integers below 2^53) of the left channels, then of the
// right ones, each pass interleaving its channels (independent running sums); refining,
// the right patches' moments at every column a fit can read.
void PatchSums::prefixes() {
  const int wl = left_.cols, wr = right_.cols;
  if (channels_ == 2) {
    double l = 0, r = 0;
    for (int x = 0; x < wl; ++x) prefix_[kL][x + 1] = l += col_[kL][x];
    for (int x = 0; x < wr; ++x) prefix_[kR][x + 1] = r += col_[kR][x];
    return;
  }
  // Integer running sums (no floating-point latency in the chain), stored as doubles.
  const int32_t *cl = col_[kL].data(), *cll = col_[kLL].data();
  double *pl = prefix_[kL].data(), *pll = prefix_[kLL].data();
  int64_t l = 0, ll = 0;
  for (int x = 0; x < wl; ++x) {
    pl[x + 1] = static_cast<double>(l += cl[x]);
    pll[x + 1] = static_cast<double>(ll += cll[x]);
  }
  const int32_t *cr = col_[kR].data(), *crr = col_[kRR].data(), *crr1 = col_[kRR1].data(), *cgg = col_[kGG].data();
  double *pr = prefix_[kR].data(), *prr = prefix_[kRR].data(), *prr1 = prefix_[kRR1].data(), *pgg = prefix_[kGG].data();
  int64_t r = 0, rr = 0, rr1 = 0, gg = 0;
  for (int x = 0; x < wr; ++x) {
    pr[x + 1] = static_cast<double>(r += cr[x]);
    prr[x + 1] = static_cast<double>(rr += crr[x]);
    prr1[x + 1] = static_cast<double>(rr1 += crr1[x]);
    pgg[x + 1] = static_cast<double>(gg += cgg[x]);
  }
  const RowMoments m{pr,         prr,        prr1,        pgg,         half_,       half_ + 1,  wr - half_ - 1,
                     1.0 / n_,   rr_.data(), mr_.data(),  mg_.data(),  vrr_.data(), vrg_.data(), vgg_.data(),
                     det_.data()};
#ifdef FSLAB_SIMD_X86
  if (avx2_) {
    momentsAvx2(m);
    return;
  }
#endif
  momentsBaseline(m);
}

double PatchSums::meanDiff(int u, int r) const { return (box(kL, u) - box(kR, r)) * (1.0 / n_); }

double PatchSums::gradientSum(int r) const { return col_[kR][r + half_] - col_[kR][r - half_]; }

SubpixelFit PatchSums::refine(int u, int r, int64_t ssd_m, int64_t ssd_0, int64_t ssd_p, bool with_sigma) const {
  SubpixelFit fit;
  const double vrr = vrr_[r], vrg = vrg_[r], vgg = vgg_[r], det = det_[r];
  // A patch without texture along the row (or one whose gradient is its intensity's
  // multiple) does not locate itself.
  if (!(vrr > 0 && vgg > 0 && det > 1e-9 * vrr * vgg)) return fit;
  // sum L(x) R(x + d* + k) = (sum L^2 + sum R^2 - SSD) / 2 at d* + k; sum L g is the
  // difference of k = 1 and k = -1, where sum L^2 cancels. The offset b eliminated, the
  // model is on centred sums with two unknowns (a, c) = (num_a, num_c) / det.
  const double sl = box(kL, u), sll = box(kLL, u);
  const double slr = 0.5 * (sll + rr_[r] - static_cast<double>(ssd_0));
  const double slg = 0.5 * (rr_[r + 1] - rr_[r - 1] - static_cast<double>(ssd_p) + static_cast<double>(ssd_m));
  const double vlr = slr - sl * mr_[r], vlg = slg - sl * mg_[r];
  const double num_a = vlr * vgg - vlg * vrg, num_c = vrr * vlg - vrg * vlr;
  // A gain far from one is no match of the same surface (a dark or saturated patch);
  // a step beyond the neighbours it stood on is no linear step. One division for the
  // shift: the dense match runs this at every pixel.
  if (!(num_a > 0.25 * det && num_a < 4.0 * det)) return fit;
  if (!(2.0 * std::abs(num_c) <= num_a)) return fit;
  fit.ok = true;
  fit.offset = static_cast<float>(2.0 * num_c) / static_cast<float>(num_a);  // stored as float: its division
  if (with_sigma) {
    const double a = num_a / det, c = num_c / det;
    const double vll = sll - sl * sl * (1.0 / n_);
    const double residual = std::max(vll - a * vlr - c * vlg, 0.0) / std::max(n_ - 3.0, 1.0);
    fit.sigma = 2.0 / a * std::sqrt(residual * vrr / det);
  }
  return fit;
}

namespace {

// One match's refinement (PatchSums::refineMatches), the scalar path.
FSLAB_ALWAYS_INLINE void refineOne(const PatchSums& sums, const PatchSums::RowMatches& m, int u, bool with_sigma) {
  const int di = m.di[u];
  if (di < 0) return;
  const int32_t* s = m.ssd + 3 * static_cast<size_t>(u);
  const SubpixelFit fit = sums.refine(u, u + di, s[0], s[1], s[2], with_sigma);
  if (!fit.ok) return;
  m.disp[u] = static_cast<float>(di - m.range + fit.offset);
  if (with_sigma) m.sigma[u] = cv::Vec2f(static_cast<float>(fit.sigma), 0.0f);
}

}  // namespace

void PatchSums::refineMatches(const RowMatches& m) const {
  int u = m.u0;
#ifdef FSLAB_SIMD_X86
  if (avx2_ && m.step == 1) u = refineDenseAvx2(m);
#endif
  for (; u < m.u1; u += m.step) refineOne(*this, m, u, m.sigma && u % m.sigma_step == 0);
  // The vector pass leaves the sigma grid's pixels to the scalar fit, which gives them
  // the same disparity and their sigma.
#ifdef FSLAB_SIMD_X86
  if (avx2_ && m.step == 1 && m.sigma) {
    for (int x = (m.u0 + m.sigma_step - 1) / m.sigma_step * m.sigma_step; x < u; x += m.sigma_step)
      refineOne(*this, m, x, true);
  }
#endif
}

#ifdef FSLAB_SIMD_X86
// refine() four pixels at a time, in the same operations and order (this file keeps
// -ffp-contract=off); returns the first pixel it did not do.
FSLAB_TARGET_AVX2 int PatchSums::refineDenseAvx2(const RowMatches& m) const {
  const int h = half_;
  const double* pl = prefix_[kL].data();
  const double* pll = prefix_[kLL].data();
  const __m256d zero = _mm256_setzero_pd(), half = _mm256_set1_pd(0.5), two = _mm256_set1_pd(2.0);
  const __m256d tiny = _mm256_set1_pd(1e-9), quarter = _mm256_set1_pd(0.25), four = _mm256_set1_pd(4.0);
  const __m256d sign = _mm256_set1_pd(-0.0), all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  const __m128i one = _mm_set1_epi32(1), range = _mm_set1_epi32(m.range);
  int u = m.u0;
  for (; u + 4 <= m.u1; u += 4) {
    const __m128i di = _mm_loadu_si128(reinterpret_cast<const __m128i*>(m.di + u));
    const __m128i skip = _mm_cmplt_epi32(di, _mm_setzero_si128());
    if (_mm_movemask_ps(_mm_castsi128_ps(skip)) == 0xF) continue;
    // Lanes left alone read at index 1 (inside the row) and are masked at the end.
    const __m128i dis = _mm_blendv_epi8(di, one, skip);
    const __m128i r = _mm_add_epi32(_mm_setr_epi32(u, u + 1, u + 2, u + 3), dis);
    // Where the four share a disparity (most of a floor), their columns are consecutive:
    // plain loads; else gathers.
    const bool same = _mm_movemask_epi8(_mm_cmpeq_epi32(dis, _mm_shuffle_epi32(dis, 0))) == 0xFFFF;
    const int r0 = u + _mm_cvtsi128_si32(dis);
    auto gather = [&](const std::vector<double>& a, int shift) FSLAB_TARGET_AVX2 {
      if (same) return _mm256_loadu_pd(a.data() + r0 + shift);
      // The masked form (every lane): the plain one trips GCC 12's -Wmaybe-uninitialized.
      return _mm256_mask_i32gather_pd(zero, a.data() + shift, r, all, 8);
    };
    const __m256d vrr = gather(vrr_, 0), vrg = gather(vrg_, 0), vgg = gather(vgg_, 0), det = gather(det_, 0);
    // ssd[3 u + k] of the four lanes.
    alignas(16) int32_t sk[3][4];
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) sk[k][i] = m.ssd[3 * static_cast<size_t>(u + i) + k];
    const __m256d ssd_m = _mm256_cvtepi32_pd(_mm_load_si128(reinterpret_cast<const __m128i*>(sk[0])));
    const __m256d ssd_0 = _mm256_cvtepi32_pd(_mm_load_si128(reinterpret_cast<const __m128i*>(sk[1])));
    const __m256d ssd_p = _mm256_cvtepi32_pd(_mm_load_si128(reinterpret_cast<const __m128i*>(sk[2])));
    const __m256d sl = _mm256_sub_pd(_mm256_loadu_pd(pl + u + h + 1), _mm256_loadu_pd(pl + u - h));
    const __m256d sll = _mm256_sub_pd(_mm256_loadu_pd(pll + u + h + 1), _mm256_loadu_pd(pll + u - h));
    const __m256d slr = _mm256_mul_pd(half, _mm256_sub_pd(_mm256_add_pd(sll, gather(rr_, 0)), ssd_0));
    const __m256d slg = _mm256_mul_pd(
        half, _mm256_add_pd(_mm256_sub_pd(_mm256_sub_pd(gather(rr_, 1), gather(rr_, -1)), ssd_p), ssd_m));
    const __m256d vlr = _mm256_sub_pd(slr, _mm256_mul_pd(sl, gather(mr_, 0)));
    const __m256d vlg = _mm256_sub_pd(slg, _mm256_mul_pd(sl, gather(mg_, 0)));
    const __m256d num_a = _mm256_sub_pd(_mm256_mul_pd(vlr, vgg), _mm256_mul_pd(vlg, vrg));
    const __m256d num_c = _mm256_sub_pd(_mm256_mul_pd(vrr, vlg), _mm256_mul_pd(vrg, vlr));
    __m256d ok = _mm256_and_pd(_mm256_cmp_pd(vrr, zero, _CMP_GT_OQ), _mm256_cmp_pd(vgg, zero, _CMP_GT_OQ));
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(det, _mm256_mul_pd(_mm256_mul_pd(tiny, vrr), vgg), _CMP_GT_OQ));
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(num_a, _mm256_mul_pd(quarter, det), _CMP_GT_OQ));
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(num_a, _mm256_mul_pd(four, det), _CMP_LT_OQ));
    ok = _mm256_and_pd(ok, _mm256_cmp_pd(_mm256_mul_pd(two, _mm256_andnot_pd(sign, num_c)), num_a, _CMP_LE_OQ));
    // Four 64-bit masks as four 32-bit ones, without the lanes left alone.
    const __m128i ok32 = _mm_andnot_si128(
        skip, _mm_castps_si128(_mm_shuffle_ps(_mm_castpd_ps(_mm256_castpd256_pd128(ok)),
                                              _mm_castpd_ps(_mm256_extractf128_pd(ok, 1)), _MM_SHUFFLE(2, 0, 2, 0))));
    if (_mm_movemask_ps(_mm_castsi128_ps(ok32)) == 0) continue;
    const __m128 q = _mm_div_ps(_mm256_cvtpd_ps(_mm256_mul_pd(two, num_c)), _mm256_cvtpd_ps(num_a));
    const __m256d d = _mm256_add_pd(_mm256_cvtepi32_pd(_mm_sub_epi32(dis, range)), _mm256_cvtps_pd(q));
    float* out = m.disp + u;
    _mm_storeu_ps(out, _mm_blendv_ps(_mm_loadu_ps(out), _mm256_cvtpd_ps(d), _mm_castsi128_ps(ok32)));
  }
  return u;
}
#endif

}  // namespace fslab
