#include "core/floor/height_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/util/error.h"

namespace fslab {

void HeightMapOptions::check() const {
  auto bad = [](const std::string& what, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ", got %g", v);
    throw InputError(what + buf);
  };
  if (!(cell > 0) || !std::isfinite(cell)) bad("cell: must be > 0", cell);
  if (!(gate_k > 0) || !std::isfinite(gate_k)) bad("gate: must be > 0", gate_k);
  if (min_count < 1) bad("min_count: must be >= 1", min_count);
  if (!(min_sigma > 0) || !std::isfinite(min_sigma)) bad("min_sigma: must be > 0", min_sigma);
  // Cell indices are 32-bit: 1 mm cells reach +-2000 km.
  if (cell < 1e-3) bad("cell: must be >= 0.001 m", cell);
}

HeightMap::HeightMap(const HeightMapOptions& options) : options_(options) { options_.check(); }

void HeightMap::Hypothesis::add(double h, double s) {
  const double w = 1.0 / (s * s);
  min = count == 0 ? h : std::min(min, h);
  max = count == 0 ? h : std::max(max, h);
  ++count;
  weight += w;
  weighted_sum += w * h;
}

std::int64_t HeightMap::key(int ix, int iz) {
  const std::uint64_t k = (std::uint64_t(std::uint32_t(ix)) << 32) | std::uint32_t(iz);
  return static_cast<std::int64_t>(k);
}

MapFrameStats HeightMap::addFrame(const std::vector<HeightObservation>& samples) {
  MapFrameStats st;
  st.samples = samples.size();
  // The frame's observation per cell: the mean of its samples, the rms of their sigmas.
  struct Sum {
    int ix, iz, n = 0;
    double h = 0, s2 = 0;
  };
  std::unordered_map<std::int64_t, Sum> frame;
  for (const HeightObservation& o : samples) {
    if (!o.point.allFinite() || !std::isfinite(o.sigma) || !(o.sigma >= 0)) {
      ++st.unusable;
      continue;
    }
    const double fx = std::floor(o.point.x() / options_.cell), fz = std::floor(o.point.z() / options_.cell);
    if (!(std::abs(fx) < 2e9 && std::abs(fz) < 2e9)) {
      ++st.unusable;
      continue;
    }
    const int ix = static_cast<int>(fx), iz = static_cast<int>(fz);
    Sum& s = frame.try_emplace(key(ix, iz), Sum{ix, iz}).first->second;
    ++s.n;
    s.h += o.point.y();
    const double sigma = std::max(o.sigma, options_.min_sigma);
    s.s2 += sigma * sigma;
  }

  std::size_t seen_before = 0, accepted_before = 0;
  for (const auto& [k, s] : frame) {
    const double h = s.h / s.n, sigma = std::sqrt(s.s2 / s.n);
    ++st.cells;
    auto [it, fresh] = cells_.try_emplace(k);
    Cell& c = it->second;
    ++c.observed;
    if (fresh) {
      ++st.new_cells;
      ++st.accepted;
      c.first.add(h, sigma);
      continue;
    }
    ++seen_before;
    auto agrees = [&](const Hypothesis& hyp) {
      return hyp.count > 0 &&
             std::abs(h - hyp.mean()) <= options_.gate_k * std::sqrt(sigma * sigma + 1.0 / hyp.weight);
    };
    bool accepted = false;
    if (agrees(c.first)) {
      c.first.add(h, sigma);
      accepted = true;
    } else if (agrees(c.second)) {
      c.second.add(h, sigma);
      if (c.second.count > c.first.count) {
        std::swap(c.first, c.second);
        accepted = true;  // it joined the height the cell now has
      }
    } else {
      c.second = Hypothesis{};  // a newer disagreement replaces one that never grew
      c.second.add(h, sigma);
    }
    if (accepted) {
      ++st.accepted;
      ++accepted_before;
    } else {
      ++st.gated;
      ++gated_total_;
    }
  }
  st.matched_fraction = seen_before ? double(accepted_before) / double(seen_before) : 1.0;
  ++frames_;
  return st;
}

std::vector<MapCell> HeightMap::cells() const {
  std::vector<MapCell> out;
  out.reserve(cells_.size());
  for (const auto& [k, c] : cells_) {
    MapCell m;
    m.ix = static_cast<std::int32_t>(std::uint32_t(std::uint64_t(k) >> 32));
    m.iz = static_cast<std::int32_t>(std::uint32_t(std::uint64_t(k) & 0xffffffffu));
    m.center_xz = Eigen::Vector2d((m.ix + 0.5) * options_.cell, (m.iz + 0.5) * options_.cell);
    m.count = c.first.count;
    m.gated = c.observed - c.first.count;
    m.height = c.first.mean();
    m.sigma = 1.0 / std::sqrt(c.first.weight);
    m.min = c.first.min;
    m.max = c.first.max;
    m.reliable = m.count >= options_.min_count;
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(),
            [](const MapCell& a, const MapCell& b) { return a.ix != b.ix ? a.ix < b.ix : a.iz < b.iz; });
  return out;
}

void HeightMap::clear() {
  cells_.clear();
  frames_ = 0;
  gated_total_ = 0;
}

HeightGrid HeightMap::reliableGrid() const {
  HeightGrid g;
  g.cell = options_.cell;
  const std::vector<MapCell> all = cells();
  int ix0 = 0, ix1 = -1, iz0 = 0, iz1 = -1;
  for (const MapCell& m : all) {
    if (!m.reliable) continue;
    if (ix1 < ix0) {
      ix0 = ix1 = m.ix;
      iz0 = iz1 = m.iz;
    }
    ix0 = std::min(ix0, m.ix), ix1 = std::max(ix1, m.ix);
    iz0 = std::min(iz0, m.iz), iz1 = std::max(iz1, m.iz);
  }
  if (ix1 < ix0) return g;
  g.cols = ix1 - ix0 + 1;  // width index i: ix = ix1 - i (along -X)
  g.rows = iz1 - iz0 + 1;  // length index j: iz = iz0 + j (along +Z)
  g.cells.resize(std::size_t(g.cols) * g.rows);
  for (int j = 0; j < g.rows; ++j)
    for (int i = 0; i < g.cols; ++i)
      g.cells[std::size_t(j) * g.cols + i].center_xz =
          Eigen::Vector2d((ix1 - i + 0.5) * g.cell, (iz0 + j + 0.5) * g.cell);
  for (const MapCell& m : all) {
    if (!m.reliable) continue;
    HeightCell& c = g.cells[std::size_t(m.iz - iz0) * g.cols + (ix1 - m.ix)];
    c.count = m.count;
    c.mean = m.height;
    c.min = m.min;
    c.max = m.max;
    c.sigma = m.sigma;
  }
  return g;
}

std::string heightMapCsv(const std::vector<MapCell>& cells) {
  std::string out = "X,Z,count,height,sigma,min,max\n";
  char buf[160];
  for (const MapCell& c : cells) {
    std::snprintf(buf, sizeof buf, "%.7f,%.7f,%d,%.7f,%.7f,%.7f,%.7f\n", c.center_xz.x(), c.center_xz.y(), c.count,
                  c.height, c.sigma, c.min, c.max);
    out += buf;
  }
  return out;
}

std::vector<HeightObservation> worldObservations(const std::vector<FloorSample>& samples,
                                                 const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  std::vector<HeightObservation> out;
  out.reserve(samples.size());
  for (const FloorSample& s : samples)
    if (s.valid) out.push_back({rotation * s.point + translation, s.sigma});
  return out;
}

}  // namespace fslab
