#include "core/floor/matcher.h"

#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace fslab {

MatchOptions MatchOptions::fromFloorParams(const FloorParams& params) {
  MatchOptions o;
  o.patch_size = params.patch_size;
  o.search_range = params.searchRangePx();
  o.cost = params.cost;
  o.corr_thresh = params.corr_thresh;
  o.subpixel = params.subpixel;
  o.sample = params.sample;
  return o;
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

  // Decides the matches of row v at the given columns (section IV.A).
  void decide(int v, int u_begin, int u_step, cv::Mat* disparity) {
    const int w = c_.w, range = c_.range, ndisp = c_.ndisp;
    const auto* tgt = c_.targets.ptr<unsigned char>(v);
    float* out = disparity->ptr<float>(v);
    const double accept = c_.opt.cost == MatchCost::kZncc ? 1.0 - c_.opt.corr_thresh : c_.opt.corr_thresh;
    auto cost_at = [&](int di, int u) { return cost_[static_cast<size_t>(di) * w + u]; };
    argmins();
    for (int u = u_begin; u < w; u += u_step) {
      if (!tgt[u]) continue;
      // Forward: best right pixel for left pixel u.
      const int best = fwd_di_[u];
      const float best_cost = fwd_cost_[u];
      if (best < 0) continue;
      const bool pass = c_.opt.cost == MatchCost::kZncc ? best_cost <= accept : best_cost < accept;
      if (!pass) continue;
      // Backward: the best left pixel for the candidate right pixel r = u + d must be u.
      const int r = u + best - range;
      if (back_di_[r] != best) continue;
      double disp = best - range;
      if (c_.opt.subpixel && best > 0 && best < ndisp - 1) {
        const double cm = cost_at(best - 1, u), c0 = best_cost, cp = cost_at(best + 1, u);
        const double denom = cm - 2.0 * c0 + cp;
        if (std::isfinite(cm) && std::isfinite(cp) && denom > 0.0)
          disp += std::clamp(0.5 * (cm - cp) / denom, -0.5, 0.5);
      }
      out[u] = static_cast<float>(disp);
    }
  }

 private:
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
};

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
                           const MatchOptions& options) {
  checkInputs(left, right, left_valid, right_valid, targets, options);
  const int w = left.cols, h = left.rows;
  cv::Mat disparity(h, w, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const int half = options.patch_size / 2;
  if (w < options.patch_size || h < options.patch_size) return disparity;

  MatchContext c{options, w, h, half, options.search_range, 2 * options.search_range + 1,
                 left, {}, {}, {}, {}, {}, {}, {}, targets};
  cv::copyMakeBorder(right, c.right_padded, 0, 0, c.range, c.range, cv::BORDER_CONSTANT, 0);
  cv::integral(left_valid == 0, c.left_bad_sum, CV_32S);
  cv::integral(right_valid == 0, c.right_bad_sum, CV_32S);
  if (options.cost != MatchCost::kSsd) {
    cv::integral(left, c.left_sum, c.left_sqsum, CV_64F, CV_64F);
    cv::integral(right, c.right_sum, c.right_sqsum, CV_64F, CV_64F);
  }

  const int step = options.sample;
  const int v_first = ((half + step - 1) / step) * step;  // first sampled row with a full patch
  const int v_end = h - half;
  if (v_first >= v_end) return disparity;
  const int nrows = (v_end - v_first + step - 1) / step;
  const int nstripes = std::max(1, std::min(cv::getNumThreads(), nrows));
  cv::parallel_for_(cv::Range(0, nstripes), [&](const cv::Range& stripes) {
    RowMatcher m(c);
    for (int s = stripes.start; s < stripes.end; ++s) {
      const int i0 = static_cast<int>(static_cast<long long>(nrows) * s / nstripes);
      const int i1 = static_cast<int>(static_cast<long long>(nrows) * (s + 1) / nstripes);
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
