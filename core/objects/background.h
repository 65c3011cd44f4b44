// Background structure (Yamaguchi's chapter, section 4.2): the 3D shape of the empty scene (the
// road surface), measured beforehand from one or more stereo pairs, as a height map on
// a ground grid: the median Y of all the pairs' points in each cell. Empty cells (no
// points, e.g. hidden) take the mean of filled neighbours, grown a few cells; beyond
// that the base plane Y = 0 stands in. Heights between cell centres are bilinear.
// A point's height above the background is its Y minus heightAt(X, Z): a shadow changes
// brightness, not geometry, so it is not above the background.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/objects/point_cloud.h"

namespace fslab {

class BackgroundSurface {
 public:
  BackgroundSurface() = default;
  // Cells of `cell` m over the square of half-size `range` around center_xz.
  BackgroundSurface(const std::vector<const PointCloud*>& clouds, const Eigen::Vector2d& center_xz,
                    double range, double cell);

  bool empty() const { return heights_.empty(); }
  double heightAt(double x, double z) const;
  int cols() const { return n_; }
  double cell() const { return cell_; }
  double filledFraction() const { return filled_fraction_; }  // cells measured directly

 private:
  double cellValue(int i, int j) const;
  int n_ = 0;
  double cell_ = 0, x0_ = 0, z0_ = 0;  // x0_, z0_: the grid's lower corner
  std::vector<float> heights_;         // n_ * n_, row = Z index
  double filled_fraction_ = 0;
};

}  // namespace fslab
