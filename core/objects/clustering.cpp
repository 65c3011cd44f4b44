#include "core/objects/clustering.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include <opencv2/core.hpp>

#include "core/util/parallel.h"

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

// Open addressing (linear probing) from a cell key to its cell index, with a bit set
// of 2^20 bits (in cache) that answers most queries of empty cells without a probe:
// the neighbour queries spend their time here, and most neighbours are empty.
class CellTable {
 public:
  explicit CellTable(std::size_t expected) : bits_(kBits / 64, 0) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap *= 2;
    slots_.assign(cap, Slot{kEmpty, 0});
    mask_ = cap - 1;
  }
  // The index of `key`, inserting `next` when it is new (then *added is set).
  int insert(std::int64_t key, int next, bool* added) {
    for (std::size_t h = slot(key);; h = (h + 1) & mask_) {
      if (slots_[h].key == key) return *added = false, slots_[h].value;
      if (slots_[h].key == kEmpty) {
        slots_[h] = Slot{key, next};
        const std::uint64_t b = bit(key);
        bits_[b >> 6] |= std::uint64_t{1} << (b & 63);
        return *added = true, next;
      }
    }
  }
  int find(std::int64_t key) const {
    const std::uint64_t b = bit(key);
    if (!(bits_[b >> 6] >> (b & 63) & 1)) return -1;
    for (std::size_t h = slot(key);; h = (h + 1) & mask_) {
      if (slots_[h].key == key) return slots_[h].value;
      if (slots_[h].key == kEmpty) return -1;
    }
  }

 private:
  struct Slot {
    std::int64_t key;
    int value;
  };
  static constexpr std::int64_t kEmpty = -1;  // cellKey() is never negative
  static constexpr std::uint64_t kBits = std::uint64_t{1} << 20;
  static std::uint64_t mix(std::int64_t key) { return static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull; }
  std::size_t slot(std::int64_t key) const { return static_cast<std::size_t>(mix(key) >> 20) & mask_; }
  static std::uint64_t bit(std::int64_t key) { return mix(key) >> 44; }  // 20 bits
  std::vector<Slot> slots_;
  std::vector<std::uint64_t> bits_;
  std::size_t mask_ = 0;
};

// Points binned in cubic cells of side `side`, stored cell by cell (cells in the order
// of their first point): the points of cell c are xyz[begin[c] .. begin[c + 1]) (their
// input indices in `index`).
struct CellGrid {
  std::vector<Eigen::Vector3i> cell;  // per cell: its integer coordinates
  std::vector<int> begin;             // cells + 1 offsets into xyz / index
  std::vector<Eigen::Vector3d> xyz;   // points in cell order
  std::vector<int> index;             // input index of each xyz
  std::vector<int> cell_of;           // per input point: its cell
  CellTable table;

  CellGrid(const std::vector<Eigen::Vector3d>& points, double side) : table(points.size() / 2 + 1) {
    const int n = static_cast<int>(points.size());
    cell_of.resize(n);
    std::vector<int> count;
    for (int p = 0; p < n; ++p) {
      const Eigen::Vector3i c = (points[p] / side).array().floor().cast<int>();
      bool added = false;
      const int id = table.insert(cellKey(c.x(), c.y(), c.z()), static_cast<int>(cell.size()), &added);
      if (added) cell.push_back(c), count.push_back(0);
      cell_of[p] = id;
      ++count[id];
    }
    // Counting sort by cell (points of a cell keep their input order).
    begin.assign(cell.size() + 1, 0);
    for (std::size_t c = 0; c < cell.size(); ++c) begin[c + 1] = begin[c] + count[c];
    std::vector<int> fill(begin.begin(), begin.end() - 1);
    xyz.resize(n);
    index.resize(n);
    for (int p = 0; p < n; ++p) {
      const int k = fill[cell_of[p]]++;
      xyz[k] = points[p];
      index[k] = p;
    }
  }
  int cells() const { return static_cast<int>(cell.size()); }
  // The cell at offset (di, dj, dk) from cell c, or -1.
  int neighbour(int c, int di, int dj, int dk) const {
    const Eigen::Vector3i& a = cell[c];
    return table.find(cellKey(a.x() + di, a.y() + dj, a.z() + dk));
  }
};

// Cell offsets with every coordinate in [-reach, reach], by increasing length (then
// lexicographically); `half`: only one of each pair +o / -o, and not 0.
std::vector<Eigen::Vector3i> offsetsByDistance(int reach, bool half) {
  std::vector<Eigen::Vector3i> out;
  for (int di = -reach; di <= reach; ++di) {
    for (int dj = -reach; dj <= reach; ++dj) {
      for (int dk = -reach; dk <= reach; ++dk) {
        if (half && (di < 0 || (di == 0 && (dj < 0 || (dj == 0 && dk <= 0))))) continue;
        out.emplace_back(di, dj, dk);
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return a.squaredNorm() < b.squaredNorm();
  });
  return out;
}

}  // namespace

std::vector<bool> supportedPoints(const std::vector<Eigen::Vector3d>& points, double radius, int min_neighbours) {
  const int n = static_cast<int>(points.size());
  const CellGrid grid(points, radius);
  std::vector<unsigned char> keep(n, 0);
  const double r2 = radius * radius;
  // Cells in parallel; each point counts the others within `radius` in the 27 cells
  // around its own, stopping at min_neighbours.
  const std::vector<Eigen::Vector3i> offsets = offsetsByDistance(1, false);
  parallelFor(cv::Range(0, grid.cells()), [&](const cv::Range& range) {
    int near[27];
    for (int c = range.start; c < range.end; ++c) {
      // The own cell first: most points find their neighbours there and stop early.
      int m = 0;
      for (const Eigen::Vector3i& o : offsets) {
        const int b = grid.neighbour(c, o.x(), o.y(), o.z());
        if (b >= 0) near[m++] = b;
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
  // Each pair of cells once, nearer offsets first: far pairs are then mostly joined
  // already through nearer ones and need no point comparisons.
  const std::vector<Eigen::Vector3i> offsets = offsetsByDistance(2, true);
  for (int a = 0; a < cells; ++a) {
    for (const Eigen::Vector3i& o : offsets) {
      const int b = grid.neighbour(a, o.x(), o.y(), o.z());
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
