#include "core/objects/background.h"

#include <algorithm>
#include <cmath>

namespace fslab {

BackgroundSurface::BackgroundSurface(const std::vector<const PointCloud*>& clouds,
                                     const Eigen::Vector2d& center_xz, double range, double cell)
    : n_(std::max(1, static_cast<int>(std::ceil(2 * range / cell)))),
      cell_(cell),
      x0_(center_xz.x() - n_ * cell / 2),
      z0_(center_xz.y() - n_ * cell / 2) {
  std::vector<std::vector<float>> samples(static_cast<std::size_t>(n_) * n_);
  for (const PointCloud* cloud : clouds) {
    for (const Eigen::Vector3d& p : cloud->points) {
      const int i = static_cast<int>(std::floor((p.x() - x0_) / cell_));
      const int j = static_cast<int>(std::floor((p.z() - z0_) / cell_));
      if (i < 0 || j < 0 || i >= n_ || j >= n_) continue;
      samples[static_cast<std::size_t>(j) * n_ + i].push_back(static_cast<float>(p.y()));
    }
  }
  heights_.assign(samples.size(), NAN);
  std::size_t filled = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    std::vector<float>& s = samples[k];
    if (s.empty()) continue;
    std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
    heights_[k] = s[s.size() / 2];
    ++filled;
  }
  filled_fraction_ = double(filled) / heights_.size();
  // Grow into empty cells from their filled neighbours (a few cells only).
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<float> next = heights_;
    for (int j = 0; j < n_; ++j) {
      for (int i = 0; i < n_; ++i) {
        if (!std::isnan(heights_[j * n_ + i])) continue;
        double sum = 0;
        int count = 0;
        for (int dj = -1; dj <= 1; ++dj) {
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = j + dj;
            if (a < 0 || b < 0 || a >= n_ || b >= n_) continue;
            const float h = heights_[b * n_ + a];
            if (!std::isnan(h)) sum += h, ++count;
          }
        }
        if (count) next[j * n_ + i] = static_cast<float>(sum / count);
      }
    }
    heights_.swap(next);
  }
}

double BackgroundSurface::cellValue(int i, int j) const {
  i = std::clamp(i, 0, n_ - 1);
  j = std::clamp(j, 0, n_ - 1);
  const float h = heights_[static_cast<std::size_t>(j) * n_ + i];
  return std::isnan(h) ? 0.0 : h;
}

double BackgroundSurface::heightAt(double x, double z) const {
  if (empty()) return 0.0;
  const double fx = (x - x0_) / cell_ - 0.5, fz = (z - z0_) / cell_ - 0.5;
  const int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fz));
  const double a = fx - i, b = fz - j;
  return (1 - a) * (1 - b) * cellValue(i, j) + a * (1 - b) * cellValue(i + 1, j) +
         (1 - a) * b * cellValue(i, j + 1) + a * b * cellValue(i + 1, j + 1);
}

}  // namespace fslab
