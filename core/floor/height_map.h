// A fused floor map: every frame's heights in one world-fixed grid (docs/algorithms.md,
// "Fused floor map"; `fslab-cli map`).
//
// The grid is fixed in the world: cell (ix, iz) holds the points with
//   ix = floor(X / cell), iz = floor(Z / cell)
// (fslab's world, +Y up, docs/formats.md "Conventions"); it grows as frames come.
//
// One frame is one observation per cell: a frame's samples in a cell come from patches
// that overlap (a 2 cm cell is ~8 px, a patch 31 px), so their errors are nearly one error
// (heights.h); the frame's observation is their mean with the root mean square of their
// sigmas, as buildHeightGrid's cell. Frames are independent observations (other images,
// another pose), fused inverse-variance:
//   mean = sum(h_k / s_k^2) / sum(1 / s_k^2),  sigma = 1 / sqrt(sum(1 / s_k^2)).
//
// Gating: an observation h (sigma s) is accepted into a cell of mean m (sigma s_m) when
//   |h - m| <= gate_k * sqrt(s^2 + s_m^2),
// else it is gated (counted in the cell's `gated`). A gated observation is not thrown
// away: each cell keeps a second hypothesis (the gated observations that agree with one
// another, fused the same way), and when the second has been seen more often than the
// first, they swap. So a cell first seen on a foot or a passing object is not locked to
// that value: the floor seen afterwards builds the second hypothesis and takes over once it
// outnumbers the object's frames (a newer disagreeing observation replaces a second
// hypothesis that does not match it, so an object passing through never accumulates
// against the floor for long). A plain first-value gate would refuse the floor forever; a
// median of the early samples fails when the object is there for most of them.
//
// A cell seen (accepted) fewer than `min_count` times is not reliable: its row says so by
// its count, and the raster leaves it out (docs/formats.md, `fslab-cli map`).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "core/floor/heights.h"

namespace fslab {

struct HeightMapOptions {
  double cell = 0.02;         // m, the grid's cell
  double gate_k = 3.0;        // gate at gate_k combined sigmas
  int min_count = 5;          // frames a cell needs to be reliable
  double min_sigma = 1e-5;    // m: a sample's sigma below this counts as this (no infinite weight)

  // Throws InputError naming the option ("cell: must be > 0, got 0").
  void check() const;
};

// A sample of one frame in the world (m; point.y() is the height) with its 1-sigma (m).
struct HeightObservation {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double sigma = 0;
};

struct MapCell {
  int ix = 0, iz = 0;                           // the cell's indices (top of file)
  Eigen::Vector2d center_xz = Eigen::Vector2d::Zero();
  int count = 0;        // frames fused into the height
  int gated = 0;        // frames whose observation disagreed (the other hypothesis's and dropped ones)
  double height = 0;    // m, the inverse-variance mean
  double sigma = 0;     // m, its 1 sigma
  double min = 0, max = 0;  // m, of the fused frames' observations
  bool reliable = false;    // count >= min_count
};

// What one frame did to the map.
struct MapFrameStats {
  std::size_t samples = 0;         // observations given
  std::size_t unusable = 0;        // non-finite point or sigma
  std::size_t cells = 0;           // cells the frame observed
  std::size_t new_cells = 0;       // of which not seen before
  std::size_t accepted = 0;        // cells whose current height the frame's observation joined
  std::size_t gated = 0;           // cells where it disagreed
  // accepted / cells of the cells seen before (1 when none): how well the frame agrees with
  // the map so far; a wrong pose shows as a low fraction.
  double matched_fraction = 1;
};

class HeightMap {
 public:
  explicit HeightMap(const HeightMapOptions& options = {});

  // Fuses one frame's observations (top of file).
  MapFrameStats addFrame(const std::vector<HeightObservation>& samples);

  // Every observed cell, in increasing (ix, iz).
  std::vector<MapCell> cells() const;
  std::size_t size() const { return cells_.size(); }
  std::size_t frames() const { return frames_; }
  std::size_t gatedTotal() const { return gated_total_; }
  const HeightMapOptions& options() const { return options_; }
  void clear();

  // The reliable cells as a HeightGrid (heights.h) over their bounding box, for the height
  // raster (height_raster.h): width index i along -X, length index j along +Z (the target
  // area's axes at direction 0), so the raster's columns run along +Z. count 0 elsewhere.
  // An empty grid (no cells) when no cell is reliable.
  HeightGrid reliableGrid() const;

 private:
  struct Hypothesis {
    int count = 0;
    double weight = 0, weighted_sum = 0;  // sum 1/s^2, sum h/s^2
    double min = 0, max = 0;
    double mean() const { return weighted_sum / weight; }
    void add(double h, double s);
  };
  struct Cell {
    Hypothesis first, second;
    int observed = 0;
  };
  static std::int64_t key(int ix, int iz);

  HeightMapOptions options_;
  std::unordered_map<std::int64_t, Cell> cells_;
  std::size_t frames_ = 0, gated_total_ = 0;
};

// MAP.csv (docs/formats.md, `fslab-cli map`): header `X,Z,count,height,sigma,min,max`, one
// row per observed cell (its centre), metres with 7 decimals.
std::string heightMapCsv(const std::vector<MapCell>& cells);

// The observations of a frame's valid samples moved into the world by `world_from_measured`
// (the frame was measured in the rig file's frame; the map's task, core/tasks/map_run.h).
std::vector<HeightObservation> worldObservations(const std::vector<FloorSample>& samples,
                                                 const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

}  // namespace fslab
