#include "core/floor/subpixel.h"

#include <algorithm>
#include <cmath>

namespace fslab {

SubpixelFit fitShiftGainOffset(const RefinementSums& s) {
  // The offset b eliminated: the model on mean-removed sums, two unknowns (a, c).
  const double n = s.n;
  const double vrr = s.srr - s.sr * s.sr / n, vrg = s.srg - s.sr * s.sg / n, vgg = s.sgg - s.sg * s.sg / n;
  const double vlr = s.slr - s.sl * s.sr / n, vlg = s.slg - s.sl * s.sg / n, vll = s.sll - s.sl * s.sl / n;
  const double det = vrr * vgg - vrg * vrg;
  SubpixelFit fit;
  // A patch without texture along the row (or one whose gradient is its intensity's
  // multiple) does not locate itself.
  if (!(vrr > 0 && vgg > 0 && det > 1e-9 * vrr * vgg)) return fit;
  const double a = (vlr * vgg - vlg * vrg) / det;
  const double c = (vrr * vlg - vrg * vlr) / det;
  // A gain far from one is no match of the same surface (a dark or saturated patch).
  if (!(a > 0.25 && a < 4.0)) return fit;
  const double t = 2.0 * c / a;
  if (!(std::abs(t) <= 1.0)) return fit;  // beyond the neighbours the step stood on
  const double residual = std::max(vll - a * vlr - c * vlg, 0.0) / std::max(n - 3.0, 1.0);
  fit.ok = true;
  fit.offset = t;
  fit.sigma = 2.0 / a * std::sqrt(residual * vrr / det);
  return fit;
}

PatchSums::PatchSums(const cv::Mat& left, const cv::Mat& right_padded, int half, bool refine)
    : left_(left), right_(right_padded), half_(half), channels_(refine ? kChannels : 2),
      n_(static_cast<double>(2 * half + 1) * (2 * half + 1)) {
  for (int ch = 0; ch < channels_; ++ch) {
    const int cols = ch == kL || ch == kLL ? left.cols : right_padded.cols;
    col_[ch].assign(cols, 0);
    prefix_[ch].assign(cols + 1, 0);
  }
}

void PatchSums::row(int v) {
  if (v == row_) return;
  if (v == row_ + 1) {
    add(v + half_, +1);
    add(v - half_ - 1, -1);
  } else {
    for (int ch = 0; ch < channels_; ++ch) std::fill(col_[ch].begin(), col_[ch].end(), 0);
    for (int y = v - half_; y <= v + half_; ++y) add(y, +1);
  }
  row_ = v;
  prefixes();
}

void PatchSums::add(int y, int sign) {
  const unsigned char* l = left_.ptr<unsigned char>(y);
  const unsigned char* r = right_.ptr<unsigned char>(y);
  const int wl = left_.cols, wr = right_.cols;
  int32_t* cl = col_[kL].data();
  int32_t* cr = col_[kR].data();
  for (int x = 0; x < wl; ++x) cl[x] += sign * l[x];
  for (int x = 0; x < wr; ++x) cr[x] += sign * r[x];
  if (channels_ == 2) return;
  int32_t* cll = col_[kLL].data();
  int32_t* crr = col_[kRR].data();
  int32_t* crr1 = col_[kRR1].data();
  int32_t* cgg = col_[kGG].data();
  for (int x = 0; x < wl; ++x) cll[x] += sign * l[x] * l[x];
  for (int x = 0; x < wr; ++x) crr[x] += sign * r[x] * r[x];
  // R(x) R(x + 1) and (R(x + 1) - R(x - 1))^2, 0 where a neighbour is off the padded row
  // (padding columns, which no fitted patch reaches).
  for (int x = 0; x + 1 < wr; ++x) crr1[x] += sign * r[x] * r[x + 1];
  for (int x = 1; x + 1 < wr; ++x) {
    const int g = r[x + 1] - r[x - 1];
    cgg[x] += sign * g * g;
  }
}

void PatchSums::prefixes() {
  for (int ch = 0; ch < channels_; ++ch) {
    const std::vector<int32_t>& c = col_[ch];
    std::vector<int64_t>& p = prefix_[ch];
    for (size_t x = 0; x < c.size(); ++x) p[x + 1] = p[x] + c[x];
  }
}

double PatchSums::meanDiff(int u, int r) const { return static_cast<double>(box(kL, u) - box(kR, r)) * (1.0 / n_); }

double PatchSums::gradientSum(int r) const { return col_[kR][r + half_] - col_[kR][r - half_]; }

SubpixelFit PatchSums::refine(int u, int r, int64_t ssd_m, int64_t ssd_0, int64_t ssd_p) const {
  RefinementSums s;
  const int64_t sll = box(kLL, u);
  // sum L(x) R(x + d* + k) from the SSD at d* + k.
  auto cross = [&](int k, int64_t ssd) { return static_cast<double>(sll + box(kRR, r + k) - ssd) / 2.0; };
  s.n = n_;
  s.sl = static_cast<double>(box(kL, u));
  s.sll = static_cast<double>(sll);
  s.sr = static_cast<double>(box(kR, r));
  s.srr = static_cast<double>(box(kRR, r));
  s.sg = static_cast<double>(box(kR, r + 1) - box(kR, r - 1));
  // sum R(x) R(x + 1) - sum R(x) R(x - 1) over the patch at r.
  s.srg = static_cast<double>(box(kRR1, r) - box(kRR1, r - 1));
  s.sgg = static_cast<double>(box(kGG, r));
  s.slr = cross(0, ssd_0);
  s.slg = cross(+1, ssd_p) - cross(-1, ssd_m);
  return fitShiftGainOffset(s);
}

}  // namespace fslab
