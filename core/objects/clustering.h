// Clustering by 3D position (seed 001, section 4.1): two points whose distance is below
// `distance` belong to one cluster (single linkage, transitively). Points are binned in
// a grid of `distance`-sized cells, so only the 27 neighbouring cells are compared;
// clusters are joined with union-find. Clusters of fewer than `min_points` points
// (isolated points, small lumps) are dropped.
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
// other points within `radius` (stray matches stand alone; surfaces are dense).
std::vector<bool> supportedPoints(const std::vector<Eigen::Vector3d>& points, double radius, int min_neighbours);

}  // namespace fslab
