// The object models of Yamaguchi's chapter, section 4.2, Fig. 7: a cylindroid (footprint ellipse
// and height) or, the same five numbers, an ellipse coded with its height.
//
// As the spec's "Object output" defines them: the footprint is the set of ground-grid
// cells (footprint_cell m, aligned with X = 0, Z = 0) holding at least
// footprint_min_points of the object's points (projected along Y); because the points
// thin out on surfaces seen at a slant and parts of a top are hidden behind higher parts
// (the road behind a car's cabin), gaps are then closed — a morphological closing with
// a square of side 2 footprint_close + 1 cell, which leaves a convex footprint as it is —
// and enclosed holes filled. Its ellipse has the same second
// moments as the union of those square cells (semi-axis = 2 sqrt(eigenvalue), so major
// and minor are 4 sqrt(eigenvalue) as full lengths); angle_deg is the major axis's
// heading from +Z toward +X in (-90, 90].
// Height: the greatest height above the background after outlier removal. Stray matches
// above the top are the outliers: take the height_percentile-th percentile of the
// points' heights, then the median of the points within top_band below it, i.e. the
// level of the top surface itself rather than the upper tail of its noise.
// Volume (the chapter's experiment reports it, section 5.2; Fig. 7(b) is the ellipse
// carrying the height): cell area x height above the background summed over the
// footprint cells, each cell's height its highest point capped at the object's height,
// cells without points (closed gaps, filled holes) the mean of the measured cells within
// the closing square.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace fslab {

struct ObjectModel {
  int id = 0;  // 1-based, in order of decreasing point count
  double x = 0, z = 0;  // footprint centroid, m
  double angle_deg = 0;
  double major = 0, minor = 0;  // full axis lengths, m
  double height = 0;            // m above the background
  int points = 0;
  double area = 0;              // footprint area, m^2
  double volume = 0;            // m^3: footprint cells' area x their height above the background
};

struct ModelOptions {
  double footprint_cell = 0.02;
  int footprint_min_points = 1;
  double footprint_close = 0.2;  // m
  double height_percentile = 98.0;
  double top_band = 0.1;
};

// points: the object's world points; heights: each one's height above the background.
ObjectModel fitObjectModel(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& heights,
                           const ModelOptions& options);

}  // namespace fslab
