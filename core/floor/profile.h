// Height profiles along a section of the floor (the floor-plane rectification paper, Figs. 11 and 12): the heights
// met along a straight segment between two base-plane points, from the world-grid height
// map, from the measured samples near the segment, or from a truth function.
//
// Frames (spec): world +Y up, floor Y = 0; a section is given by two floor points a, b as
// (X, Z) in metres. A profile's abscissa is the distance from a along the segment (m),
// its ordinate a height (m). Where there is no data the height is NaN.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/floor/heights.h"

namespace fslab {

struct HeightProfile {
  std::vector<double> distance;  // m from the section's start a, increasing
  std::vector<double> height;    // m; NaN where there is no data
  std::vector<double> sigma;     // m, 1 sigma of each height; empty when not known
  size_t size() const { return distance.size(); }
};

// The distances 0, step, 2 step, ... up to and including |b - a| (the last one exactly),
// at least the two ends. Throws InputError for step <= 0.
std::vector<double> sectionDistances(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double step);

// The world-grid map along the section: at each of sectionDistances(a, b, step) the mean
// of the cell under that point (no interpolation: what the planner reads), NaN where the
// cell is empty or the point lies outside the grid.
HeightProfile sampleProfile(const HeightGrid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                            double step);

// A truth function height_at(X, Z) (e.g. Scene::heightAt) at sectionDistances.
HeightProfile sampleProfile(const std::function<double(double x, double z)>& height_at, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b, double step);

// What a sample reports: its measured height (point.y(), section IV.B) or the paper's
// approximation disparity x height_resolution (Fig. 11).
enum class SampleHeight { kMeasured, kApprox };

// The valid samples whose measured (X, Z) lies within half_width of the segment (by
// perpendicular distance, and between its ends), each at the distance of its (X, Z)
// projected on the segment, sorted by distance. Both kinds of height of one sample sit at
// the same abscissa, as in Fig. 11, so the two can be compared sample by sample. Measured
// heights carry their sigma (FloorSample::sigma).
HeightProfile sampleProfile(const std::vector<FloorSample>& samples, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b, double half_width, SampleHeight which);

// A profile as the app's profile plot shows it: the legend's name and the values.
struct NamedProfile {
  std::string name;  // "truth", "current measured", ...
  HeightProfile profile;
};

// The profiles along the section a -> b as CSV (docs/formats.md, "Height profile — CSV"):
// header `series,distance,X,Z,height,sigma`, one row per point of each profile in order;
// (X, Z) = a + distance (b - a) / |b - a|; height and sigma empty where NaN / not known.
// Metres with 6 decimals (1 µm). Throws InputError when there is no point to write, a
// name holds a comma, quote or line break, or a <= 0 length section.
std::string profileCsv(const std::vector<NamedProfile>& profiles, const Eigen::Vector2d& a, const Eigen::Vector2d& b);
// profileCsv written atomically (core/util/atomic_file.h); errors name the path.
void writeProfileCsv(const std::filesystem::path& path, const std::vector<NamedProfile>& profiles,
                     const Eigen::Vector2d& a, const Eigen::Vector2d& b);

// The grid's geometry, derived from its cell centres (buildHeightGrid: cells aligned with
// the target area's width axis, index i, and length axis, index j); a single cell's
// axes are the grid's width_axis (direction 0 when that is not known).
struct HeightGridFrame {
  Eigen::Vector2d corner = Eigen::Vector2d::Zero();  // (X, Z) of cell (0, 0)'s outer corner
  Eigen::Vector2d width_axis = Eigen::Vector2d(-1, 0), length_axis = Eigen::Vector2d(0, 1);  // unit
  double cell = 0;
};
HeightGridFrame gridFrame(const HeightGrid& grid);
// Index into grid.cells of the cell holding (X, Z), -1 outside the grid.
int cellIndexAt(const HeightGrid& grid, const HeightGridFrame& frame, const Eigen::Vector2d& xz);
// The four corners (X, Z) of cell k, in order around it.
std::array<Eigen::Vector2d, 4> cellCorners(const HeightGrid& grid, const HeightGridFrame& frame, int k);

}  // namespace fslab
