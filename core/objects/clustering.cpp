#include "core/objects/clustering.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include <opencv2/core.hpp>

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

// Points binned in cubic cells of side `side`, stored cell by cell: the points of cell c
// are xyz[begin[c] .. begin[c + 1]) (their input indices in `index`).
struct CellGrid {
  std::vector<Eigen::Vector3i> cell;       // per cell: its integer coordinates
  std::vector<int> begin;                  // cells + 1 offsets into xyz / index
  std::vector<Eigen::Vector3d> xyz;        // points in cell order
  std::vector<int> index;                  // input index of each xyz
  std::vector<int> cell_of;                // per input point: its cell
  std::unordered_map<std::int64_t, int> lookup;

  CellGrid(const std::vector<Eigen::Vector3d>& points, double side) {
    const int n = static_cast<int>(points.size());
    std::vector<std::pair<std::int64_t, int>> keyed(n);
    for (int p = 0; p < n; ++p) {
      const Eigen::Vector3i c = (points[p] / side).array().floor().cast<int>();
      keyed[p] = {cellKey(c.x(), c.y(), c.z()), p};
    }
    std::sort(keyed.begin(), keyed.end());
    xyz.resize(n);
    index.resize(n);
    cell_of.resize(n);
    lookup.reserve(static_cast<std::size_t>(n) / 4 + 16);
    for (int k = 0; k < n; ++k) {
      if (k == 0 || keyed[k].first != keyed[k - 1].first) {
        const int p = keyed[k].second;
        lookup.emplace(keyed[k].first, static_cast<int>(cell.size()));
        cell.push_back((points[p] / side).array().floor().cast<int>());
        begin.push_back(k);
      }
      xyz[k] = points[keyed[k].second];
      index[k] = keyed[k].second;
      cell_of[keyed[k].second] = static_cast<int>(cell.size()) - 1;
    }
    begin.push_back(n);
  }
  int cells() const { return static_cast<int>(cell.size()); }
  // The cell at offset (di, dj, dk) from cell c, or -1.
  int neighbour(int c, int di, int dj, int dk) const {
    const Eigen::Vector3i& a = cell[c];
    const auto it = lookup.find(cellKey(a.x() + di, a.y() + dj, a.z() + dk));
    return it == lookup.end() ? -1 : it->second;
  }
};

}  // namespace

std::vector<bool> supportedPoints(const std::vector<Eigen::Vector3d>& points, double radius, int min_neighbours) {
  const int n = static_cast<int>(points.size());
  const CellGrid grid(points, radius);
  std::vector<unsigned char> keep(n, 0);
  const double r2 = radius * radius;
  // Cells in parallel; each point counts the others within `radius` in the 27 cells
  // around its own, stopping at min_neighbours.
  cv::parallel_for_(cv::Range(0, grid.cells()), [&](const cv::Range& range) {
    int near[27];
    for (int c = range.start; c < range.end; ++c) {
      int m = 0;
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          for (int dk = -1; dk <= 1; ++dk) {
            const int b = grid.neighbour(c, di, dj, dk);
            if (b >= 0) near[m++] = b;
          }
        }
      }
      for (int k = grid.begin[c]; k < grid.begin[c + 1]; ++k) {
        const Eigen::Vector3d& p = grid.xyz[k];
        int count = -1;  // p itself is counted once below
        for (int t = 0; t < m && count < min_neighbours; ++t) {
          for (int q = grid.begin[near[t]]; q < grid.begin[near[t] + 1] && count < min_neighbours; ++q) {
            count += (p - grid.xyz[q]).squaredNorm() < r2;
          }
        }
        keep[grid.index[k]] = count >= min_neighbours;
      }
    }
  });
  return std::vector<bool>(keep.begin(), keep.end());
}

Clusters clusterPoints(const std::vector<Eigen::Vector3d>& points, double distance, int min_points) {
  const int n = static_cast<int>(points.size());
  // Cells of side a little under distance / sqrt(3): any two points of one cell are
  // nearer than `distance`, so a cell is connected by itself and union-find runs over
  // cells. Points nearer than `distance` lie at most two cells apart on each axis; two
  // cells join when any pair of their points is near enough. The components are the
  // same as those of the point graph.
  const double side = distance / std::sqrt(3.0) * (1 - 1e-9);
  const CellGrid grid(points, side);
  const int cells = grid.cells();
  UnionFind uf(cells);
  const double d2 = distance * distance;
  for (int a = 0; a < cells; ++a) {
    for (int di = -2; di <= 2; ++di) {
      for (int dj = -2; dj <= 2; ++dj) {
        for (int dk = -2; dk <= 2; ++dk) {
          if (di < 0 || (di == 0 && (dj < 0 || (dj == 0 && dk <= 0)))) continue;  // each pair once
          const int b = grid.neighbour(a, di, dj, dk);
          if (b < 0 || uf.find(a) == uf.find(b)) continue;
          bool near = false;
          for (int p = grid.begin[a]; p < grid.begin[a + 1] && !near; ++p) {
            for (int q = grid.begin[b]; q < grid.begin[b + 1] && !near; ++q) {
              near = (grid.xyz[p] - grid.xyz[q]).squaredNorm() < d2;
            }
          }
          if (near) uf.join(a, b);
        }
      }
    }
  }
  // Per component: size and least point index (the order of equal sizes, as before).
  std::vector<int> size(cells, 0), least(cells, n);
  for (int p = 0; p < n; ++p) {
    const int root = uf.find(grid.cell_of[p]);
    ++size[root];
    least[root] = std::min(least[root], p);
  }
  std::vector<std::pair<int, int>> kept;  // (size, root cell)
  std::vector<int> label_of(cells, -1);
  for (int c = 0; c < cells; ++c) {
    if (uf.find(c) == c && size[c] >= min_points) kept.emplace_back(size[c], c);
  }
  std::sort(kept.begin(), kept.end(), [&](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : least[a.second] < least[b.second];
  });
  for (std::size_t k = 0; k < kept.size(); ++k) label_of[kept[k].second] = static_cast<int>(k);
  Clusters out;
  out.count = static_cast<int>(kept.size());
  out.labels.resize(n);
  for (int p = 0; p < n; ++p) out.labels[p] = label_of[uf.find(grid.cell_of[p])];
  return out;
}

}  // namespace fslab
