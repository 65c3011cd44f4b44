// The fused floor map (core/floor/height_map.h) on synthetic samples with known truth:
// the inverse-variance mean and its sigma against the truth over many cells, an object
// seen first or passing through that must not stay, the reliable flag and the grid the
// raster is made from.
#include "core/floor/height_map.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/floor/profile.h"
#include "core/util/error.h"

namespace fslab {
namespace {

double truth(double x, double z) { return 0.01 * x - 0.02 * z + 0.003 * std::sin(7 * z); }

// One frame over [x0, x1) x [z0, z1): 4 samples per 2 cm cell; the frame's error in a cell
// is one draw of N(0, sigma) shared by its samples (their patches overlap, heights.h) plus
// a little independent noise.
std::vector<HeightObservation> frameOf(std::mt19937& rng, double sigma, double x0, double x1, double z0, double z1,
                                       double offset = 0) {
  std::normal_distribution<double> n(0, 1);
  std::vector<HeightObservation> out;
  for (double x = x0 + 0.005; x < x1; x += 0.02)
    for (double z = z0 + 0.005; z < z1; z += 0.02) {
      const double shared = sigma * n(rng);
      for (double dx : {0.0, 0.01})
        for (double dz : {0.0, 0.01})
          out.push_back({Eigen::Vector3d(x + dx, truth(x + dx, z + dz) + offset + shared + 0.1 * sigma * n(rng), z + dz),
                         sigma});
    }
  return out;
}

TEST(HeightMap, InverseVarianceMeanAndSigmaAgreeWithTheTruth) {
  std::mt19937 rng(5);
  HeightMap map({0.02, 3.0, 5});
  // Frames of two qualities: the good ones must dominate the mean.
  for (int f = 0; f < 12; ++f) map.addFrame(frameOf(rng, f % 2 ? 0.001 : 0.004, -0.3, 0.3, -0.2, 0.6));
  const std::vector<MapCell> cells = map.cells();
  ASSERT_EQ(cells.size(), 30u * 40u);
  double chi2 = 0;
  int n = 0;
  for (const MapCell& c : cells) {
    EXPECT_EQ(c.count + c.gated, 12);
    // 6 frames of 1 mm and 6 of 4 mm: 1 / sqrt(6 / 1 + 6 / 16) mm (the frames' rms sigma);
    // larger where a frame was gated.
    if (c.gated == 0)
      EXPECT_NEAR(c.sigma, 1e-3 / std::sqrt(6.0 + 6.0 / 16), 1e-9);
    else
      EXPECT_GT(c.sigma, 1e-3 / std::sqrt(6.0 + 6.0 / 16));
    // The true height of the cell: the mean of truth over its four sample points.
    double t = 0;
    for (double dx : {0.005, 0.015})
      for (double dz : {0.005, 0.015}) t += truth(c.ix * 0.02 + dx, c.iz * 0.02 + dz) / 4;
    chi2 += std::pow((c.height - t) / c.sigma, 2);
    ++n;
    EXPECT_LE(c.min, c.height);
    EXPECT_GE(c.max, c.height);
    EXPECT_TRUE(c.reliable);
  }
  // The error is as large as the sigma says: chi2 per cell ~ 1 (3 sigma gating rejects few).
  EXPECT_NEAR(chi2 / n, 1.0, 0.12);
  EXPECT_LT(map.gatedTotal(), std::size_t(n * 12 / 100));
}

TEST(HeightMap, AnObjectSeenFirstDoesNotStay) {
  std::mt19937 rng(7);
  HeightMap map({0.02, 3.0, 5});
  // A foot (8 cm above the floor) over the first frames of one strip, then the floor.
  for (int f = 0; f < 3; ++f) map.addFrame(frameOf(rng, 0.001, 0.0, 0.1, 0.0, 0.1, 0.08));
  for (int f = 0; f < 3; ++f) EXPECT_EQ(map.addFrame(frameOf(rng, 0.001, 0.0, 0.1, 0.0, 0.1)).accepted, 0u);
  // The fourth floor frame outnumbers the foot: the floor takes over.
  MapFrameStats st = map.addFrame(frameOf(rng, 0.001, 0.0, 0.1, 0.0, 0.1));
  EXPECT_GT(st.accepted, 20u);  // of 25 cells (a few floor draws fall outside the gate)
  for (int f = 0; f < 6; ++f) map.addFrame(frameOf(rng, 0.001, 0.0, 0.1, 0.0, 0.1));
  for (const MapCell& c : map.cells()) {
    const double t = truth(c.center_xz.x(), c.center_xz.y());
    EXPECT_NEAR(c.height, t, 0.002) << c.ix << "," << c.iz;
    EXPECT_LT(c.max, t + 0.01);  // no foot in min/max either
    EXPECT_GE(c.gated, 3);
    EXPECT_GE(c.count, 8);
  }
}

TEST(HeightMap, AnObjectPassingThroughIsGatedAndCounted) {
  std::mt19937 rng(9);
  HeightMap map({0.02, 3.0, 5});
  for (int f = 0; f < 5; ++f) map.addFrame(frameOf(rng, 0.001, 0.0, 0.2, 0.0, 0.2));
  // A burst: three frames of a box 5 cm high, then one of a 12 cm one (replaces the box as
  // the second hypothesis: neither reaches the floor's count).
  for (int f = 0; f < 3; ++f) {
    MapFrameStats st = map.addFrame(frameOf(rng, 0.001, 0.0, 0.2, 0.0, 0.2, 0.05));
    EXPECT_EQ(st.gated, 100u);
    EXPECT_EQ(st.matched_fraction, 0.0);
  }
  map.addFrame(frameOf(rng, 0.001, 0.0, 0.2, 0.0, 0.2, 0.12));
  for (int f = 0; f < 5; ++f) map.addFrame(frameOf(rng, 0.001, 0.0, 0.2, 0.0, 0.2));
  double worst = 0;
  for (const MapCell& c : map.cells()) {
    worst = std::max(worst, std::abs(c.height - truth(c.center_xz.x(), c.center_xz.y())));
    EXPECT_LT(c.max - c.min, 0.01);
    EXPECT_GE(c.gated, 4);
  }
  EXPECT_LT(worst, 0.0025);
  EXPECT_GE(map.gatedTotal(), 400u);
}

TEST(HeightMap, CellsSeenFewerThanMinCountAreNotReliable) {
  std::mt19937 rng(3);
  HeightMap map({0.02, 3.0, 5});
  for (int f = 0; f < 6; ++f) map.addFrame(frameOf(rng, 0.001, -0.1, 0.1, -0.1, 0.1));
  // A strip seen twice only, at negative Z (negative indices).
  for (int f = 0; f < 2; ++f) map.addFrame(frameOf(rng, 0.001, -0.1, 0.1, -0.3, -0.1));
  int reliable = 0, not_reliable = 0;
  for (const MapCell& c : map.cells()) {
    EXPECT_EQ(c.reliable, c.center_xz.y() > -0.1) << c.center_xz.transpose();
    (c.reliable ? reliable : not_reliable)++;
  }
  EXPECT_EQ(reliable, 100);
  EXPECT_EQ(not_reliable, 100);

  // The grid for the raster holds the reliable cells only, where they are.
  const HeightGrid g = map.reliableGrid();
  EXPECT_EQ(g.cols, 10);
  EXPECT_EQ(g.rows, 10);
  const HeightGridFrame f = gridFrame(g);
  EXPECT_NEAR(f.width_axis.x(), -1, 1e-12);
  EXPECT_NEAR(f.length_axis.y(), 1, 1e-12);
  for (const MapCell& c : map.cells()) {
    const int k = cellIndexAt(g, f, c.center_xz);
    if (!c.reliable) {
      EXPECT_EQ(k, -1);
      continue;
    }
    ASSERT_GE(k, 0);
    EXPECT_EQ(g.cells[k].count, c.count);
    EXPECT_DOUBLE_EQ(g.cells[k].mean, c.height);
    EXPECT_NEAR((g.cells[k].center_xz - c.center_xz).norm(), 0, 1e-12);
  }
}

TEST(HeightMap, CsvHasOneRowPerObservedCell) {
  HeightMap map({0.02, 3.0, 2});
  map.addFrame({{Eigen::Vector3d(-0.01, 0.004, 0.03), 0.002}, {Eigen::Vector3d(-0.015, 0.002, 0.035), 0.002}});
  map.addFrame({{Eigen::Vector3d(-0.01, 0.001, 0.03), 0.001}});
  const std::string csv = heightMapCsv(map.cells());
  // Frame 1: 3 mm (sigma 2 mm); frame 2: 1 mm (sigma 1 mm): (3/4 + 1) / (1/4 + 1) = 1.4 mm.
  EXPECT_EQ(csv,
            "X,Z,count,height,sigma,min,max\n"
            "-0.0100000,0.0300000,2,0.0014000,0.0008944,0.0010000,0.0030000\n");
}

TEST(HeightMap, UnusableSamplesAreCountedAndBadOptionsNamed) {
  HeightMap map;
  const double nan = std::nan("");
  const MapFrameStats st = map.addFrame(
      {{Eigen::Vector3d(nan, 0, 0), 0.001}, {Eigen::Vector3d(0, 0, 0), nan}, {Eigen::Vector3d(0, 0, 1e30), 0.001},
       {Eigen::Vector3d(0, 0, 0), 0.0}});
  EXPECT_EQ(st.unusable, 3u);
  EXPECT_EQ(st.cells, 1u);  // a zero sigma is min_sigma
  EXPECT_NEAR(map.cells()[0].sigma, HeightMapOptions{}.min_sigma, 1e-12);
  EXPECT_TRUE(map.reliableGrid().cells.empty());
  map.clear();
  EXPECT_EQ(map.size(), 0u);
  EXPECT_THROW(HeightMap({0.0}), InputError);
  EXPECT_THROW(HeightMap({0.02, -1}), InputError);
  EXPECT_THROW(HeightMap({0.02, 3, 0}), InputError);
}

}  // namespace
}  // namespace fslab
