#include "core/objects/row_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace fslab {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Per-pixel patch statistics of one image: patch fully seen, sum, and 1/sqrt(n^2 var).
struct PatchStats {
  cv::Mat ok;        // CV_8UC1
  cv::Mat sum;       // CV_32SC1, sum of the patch
  cv::Mat sumsq;     // CV_64FC1, sum of squares
  cv::Mat inv_norm;  // CV_32FC1, 1 / sqrt(n * sumsq - sum^2), 0 for a flat patch
};

PatchStats patchStats(const cv::Mat& image, const cv::Mat& valid, int r) {
  const int n = (2 * r + 1) * (2 * r + 1);
  cv::Mat isum, isq, ivalid;
  cv::integral(image, isum, isq, CV_32S, CV_64F);
  cv::Mat valid01 = valid != 0;
  valid01 /= 255;
  cv::integral(valid01, ivalid, CV_32S);
  PatchStats s;
  s.ok = cv::Mat::zeros(image.size(), CV_8UC1);
  s.sum = cv::Mat::zeros(image.size(), CV_32SC1);
  s.sumsq = cv::Mat::zeros(image.size(), CV_64FC1);
  s.inv_norm = cv::Mat::zeros(image.size(), CV_32FC1);
  for (int y = r; y < image.rows - r; ++y) {
    for (int x = r; x < image.cols - r; ++x) {
      const int y0 = y - r, y1 = y + r + 1, x0 = x - r, x1 = x + r + 1;
      const int count = ivalid.at<int>(y1, x1) - ivalid.at<int>(y0, x1) - ivalid.at<int>(y1, x0) +
                        ivalid.at<int>(y0, x0);
      if (count != n) continue;
      const int sum = isum.at<int>(y1, x1) - isum.at<int>(y0, x1) - isum.at<int>(y1, x0) + isum.at<int>(y0, x0);
      const double sq = isq.at<double>(y1, x1) - isq.at<double>(y0, x1) - isq.at<double>(y1, x0) +
                        isq.at<double>(y0, x0);
      const double var = n * sq - double(sum) * sum;
      s.ok.at<unsigned char>(y, x) = 1;
      s.sum.at<int>(y, x) = sum;
      s.sumsq.at<double>(y, x) = sq;
      s.inv_norm.at<float>(y, x) = var > n ? static_cast<float>(1.0 / std::sqrt(var)) : 0.f;
    }
  }
  return s;
}

class BandMatcher : public cv::ParallelLoopBody {
 public:
  BandMatcher(const cv::Mat& left, const cv::Mat& right, const PatchStats& sl, const PatchStats& sr,
              const RowMatchOptions& o, int band, cv::Mat* out)
      : left_(left), right_(right), sl_(sl), sr_(sr), o_(o), band_(band), out_(out) {}

  void operator()(const cv::Range& range) const override {
    for (int b = range.start; b < range.end; ++b) matchBand(b);
  }

 private:
  void matchBand(int b) const {
    const int r = o_.patch_size / 2, n = o_.patch_size * o_.patch_size;
    const int W = left_.cols, H = left_.rows, D = o_.max_disparity;
    const int y0 = std::max(r, b * band_), y1 = std::min(H - r, (b + 1) * band_);
    if (y0 >= y1) return;
    const int rows = y1 - y0;
    std::vector<float> prev(rows * W, kInf), cur(rows * W, kInf), best(rows * W, kInf),
        before(rows * W, kInf), after(rows * W, kInf), best_right(rows * W, kInf);
    std::vector<int> best_d(rows * W, -1), best_right_d(rows * W, -1);
    std::vector<int> col(W);
    const bool zncc = o_.cost == MatchCost::kZncc, zssd = o_.cost == MatchCost::kZssd;

    for (int d = 0; d <= D && d + 2 * r < W; ++d) {
      // Vertical sums of L(y, x) R(y, x - d) over the patch rows of y0.
      std::fill(col.begin(), col.end(), 0);
      for (int yy = y0 - r; yy <= y0 + r; ++yy) addRow(yy, d, +1, col.data());
      for (int y = y0; y < y1; ++y) {
        const int row = (y - y0) * W;
        const unsigned char* okl = sl_.ok.ptr<unsigned char>(y);
        const unsigned char* okr = sr_.ok.ptr<unsigned char>(y);
        const double* sqa = sl_.sumsq.ptr<double>(y);
        const double* sqb = sr_.sumsq.ptr<double>(y);
        const int* suma = sl_.sum.ptr<int>(y);
        const int* sumb = sr_.sum.ptr<int>(y);
        const float* inva = sl_.inv_norm.ptr<float>(y);
        const float* invb = sr_.inv_norm.ptr<float>(y);
        int s = 0;
        for (int x = d; x < d + 2 * r; ++x) s += col[x];
        for (int x = d + r; x < W - r; ++x) {
          s += col[x + r];
          const int xr = x - d;
          float c = kInf;
          if (okl[x] && okr[xr]) {
            const int sa = suma[x], sb = sumb[xr];
            if (zncc) {
              const float il = inva[x], ir = invb[xr];
              if (il > 0 && ir > 0) {
                const double num = double(n) * s - double(sa) * sb;
                c = static_cast<float>(1.0 - num * il * ir);
              }
            } else {
              double ssd = sqa[x] + sqb[xr] - 2.0 * s;
              if (zssd) ssd -= double(sa - sb) * (sa - sb) / n;
              c = static_cast<float>(ssd / n);
            }
          }
          s -= col[x - r];
          const int i = row + x;
          cur[i] = c;
          if (best_d[i] == d - 1 && d > 0) after[i] = c;
          if (c < best[i]) {
            best[i] = c;
            best_d[i] = d;
            before[i] = d > 0 ? prev[i] : kInf;
            after[i] = kInf;
          }
          if (c < best_right[row + xr]) {
            best_right[row + xr] = c;
            best_right_d[row + xr] = d;
          }
        }
        if (y + 1 < y1) {
          addRow(y - r, d, -1, col.data());
          addRow(y + r + 1, d, +1, col.data());
        }
      }
      std::swap(prev, cur);
      std::fill(cur.begin(), cur.end(), kInf);
    }

    for (int y = y0; y < y1; ++y) {
      float* out = out_->ptr<float>(y);
      const int row = (y - y0) * W;
      for (int x = 0; x < W; ++x) {
        const int i = row + x, d = best_d[i];
        if (d < 0 || d >= D) continue;
        const float c = best[i];
        const bool pass = zncc ? (1.0f - c) >= o_.corr_thresh : c <= o_.corr_thresh;
        if (!pass) continue;
        const int xr = x - d;
        if (std::abs(best_right_d[row + xr] - d) > o_.lr_tolerance) continue;
        double disparity = d;
        if (o_.subpixel && std::isfinite(before[i]) && std::isfinite(after[i])) {
          const double denom = before[i] - 2.0 * c + after[i];
          if (denom > 0) disparity += std::clamp((before[i] - after[i]) / (2.0 * denom), -0.5, 0.5);
        }
        out[x] = static_cast<float>(disparity);
      }
    }
  }

  // col[x] += sign * L(yy, x) R(yy, x - d) for x in [d, W).
  void addRow(int yy, int d, int sign, int* col) const {
    const unsigned char* l = left_.ptr<unsigned char>(yy);
    const unsigned char* rr = right_.ptr<unsigned char>(yy);
    const int W = left_.cols;
    if (sign > 0) {
      for (int x = d; x < W; ++x) col[x] += int(l[x]) * rr[x - d];
    } else {
      for (int x = d; x < W; ++x) col[x] -= int(l[x]) * rr[x - d];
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
  cv::parallel_for_(cv::Range(0, bands), BandMatcher(left, right, sl, sr, options, band, &out));
  return out;
}

}  // namespace fslab
