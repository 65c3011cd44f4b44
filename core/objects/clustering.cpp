#include "core/objects/clustering.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace fslab {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

std::int64_t cellKey(std::int64_t i, std::int64_t j, std::int64_t k) {
  constexpr std::int64_t kOff = 1 << 20;
  return ((i + kOff) << 42) | ((j + kOff) << 21) | (k + kOff);
}

}  // namespace

std::vector<bool> supportedPoints(const std::vector<Eigen::Vector3d>& points, double radius, int min_neighbours) {
  const int n = static_cast<int>(points.size());
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  std::vector<Eigen::Vector3i> cell(n);
  for (int p = 0; p < n; ++p) {
    cell[p] = (points[p] / radius).array().floor().cast<int>();
    grid[cellKey(cell[p].x(), cell[p].y(), cell[p].z())].push_back(p);
  }
  std::vector<bool> keep(n, false);
  const double r2 = radius * radius;
  for (int p = 0; p < n; ++p) {
    int count = 0;
    const Eigen::Vector3i& c = cell[p];
    for (int di = -1; di <= 1 && count < min_neighbours; ++di) {
      for (int dj = -1; dj <= 1 && count < min_neighbours; ++dj) {
        for (int dk = -1; dk <= 1 && count < min_neighbours; ++dk) {
          const auto it = grid.find(cellKey(c.x() + di, c.y() + dj, c.z() + dk));
          if (it == grid.end()) continue;
          for (int q : it->second) count += q != p && (points[p] - points[q]).squaredNorm() < r2;
        }
      }
    }
    keep[p] = count >= min_neighbours;
  }
  return keep;
}

Clusters clusterPoints(const std::vector<Eigen::Vector3d>& points, double distance, int min_points) {
  const int n = static_cast<int>(points.size());
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  std::vector<Eigen::Vector3i> cell(n);
  for (int p = 0; p < n; ++p) {
    cell[p] = (points[p] / distance).array().floor().cast<int>();
    grid[cellKey(cell[p].x(), cell[p].y(), cell[p].z())].push_back(p);
  }
  UnionFind uf(n);
  const double d2 = distance * distance;
  for (int p = 0; p < n; ++p) {
    const Eigen::Vector3i& c = cell[p];
    for (int di = -1; di <= 1; ++di) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int dk = -1; dk <= 1; ++dk) {
          const auto it = grid.find(cellKey(c.x() + di, c.y() + dj, c.z() + dk));
          if (it == grid.end()) continue;
          for (int q : it->second) {
            if (q > p && uf.find(p) != uf.find(q) && (points[p] - points[q]).squaredNorm() < d2) uf.join(p, q);
          }
        }
      }
    }
  }
  std::unordered_map<int, int> sizes;
  for (int p = 0; p < n; ++p) ++sizes[uf.find(p)];
  std::vector<std::pair<int, int>> kept;  // (size, root)
  for (const auto& [root, size] : sizes) {
    if (size >= min_points) kept.emplace_back(size, root);
  }
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::unordered_map<int, int> label_of;
  for (std::size_t k = 0; k < kept.size(); ++k) label_of[kept[k].second] = static_cast<int>(k);
  Clusters out;
  out.count = static_cast<int>(kept.size());
  out.labels.assign(n, -1);
  for (int p = 0; p < n; ++p) {
    const auto it = label_of.find(uf.find(p));
    if (it != label_of.end()) out.labels[p] = it->second;
  }
  return out;
}

}  // namespace fslab
