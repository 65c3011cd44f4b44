// Clustering by 3D position (Yamaguchi's chapter, section 4.1): two points whose distance is below
// `distance` belong to one cluster (single linkage, transitively). Points are sorted into
// a grid of cells a little under distance / sqrt(3) wide, so that each cell is connected
// by itself; union-find joins cells (not points) up to two cells apart when any pair of
// their points is near enough, which gives the point graph's components. Clusters of
// fewer than `min_points` points (isolated points, small lumps) are dropped.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace fslab {

// labels[i] = the cluster of point i, 0 .. clusters - 1 in order of decreasing size, or
// -1 for a dropped point.
struct Clusters {
  std::vector<int> labels;
  int count = 0;
};

Clusters clusterPoints(const std::vector<Eigen::Vector3d>& points, double distance, int min_points);

// Outlier removal before clustering: keep[i] = point i has at least `min_neighbours`
// other points within `radius` (stray matches stand alone; surfaces are dense). Cells of
// side `radius`, the 27 around a point's own, cells in parallel.
std::vector<bool> supportedPoints(const std::vector<Eigen::Vector3d>& points, double radius, int min_neighbours);

}  // namespace fslab
