// The floor's valid height samples as a point cloud (docs/formats.md, "Floor points — PLY
// and PCD"): `fslab-cli floor --points-out` and the app's File menu entry.
//
// Each valid sample (heights.h, FloorSample) is a point: its measured world point, its
// height (the point's Y, section IV.B of the floor-plane rectification paper), the
// height's 1 sigma and the disparity (px). A recording's cloud holds every frame's points,
// each with the recording's frame index. Coordinates are written in fslab's world or in
// ROS's z-up frame (core/io/output_frame.h); height, sigma and disparity are the same in
// both.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/floor/heights.h"
#include "core/io/output_frame.h"

namespace fslab {

struct FloorPoint {
  Eigen::Vector3f world = Eigen::Vector3f::Zero();  // m, fslab's world
  float height = 0, sigma = 0, disparity = 0;       // m, m, px
  std::int64_t frame = 0;                           // the recording's index (with_frame)
};

struct FloorPoints {
  bool with_frame = false;  // a recording's: each point carries its frame
  std::vector<FloorPoint> points;
};

// Appends the valid ones of `samples`; `frame` (a recording's index) sets with_frame.
void appendFloorPoints(FloorPoints* out, const std::vector<FloorSample>& samples,
                       std::optional<std::int64_t> frame = std::nullopt);

// Binary little-endian PLY: vertex `x y z` (float, m) and the scalar fields CloudCompare
// shows by name, `scalar_height`, `scalar_sigma` (float, m), `scalar_disparity` (float,
// px), then for a recording `scalar_frame` (double: indices reach 10^15).
void writeFloorPointsPly(const std::filesystem::path& path, const FloorPoints& points, OutputFrame frame);
// PCL's PCD v0.7, `DATA binary` (the same little-endian records as the PLY): FIELDS
// `x y z height sigma disparity` (F 4), then `frame` (F 8) for a recording; WIDTH = POINTS
// = the number of points, HEIGHT 1 (unorganised).
void writeFloorPointsPcd(const std::filesystem::path& path, const FloorPoints& points, OutputFrame frame);
// By the extension, one of floorPointsExtensions() in any case; InputError naming the
// path otherwise.
void writeFloorPoints(const std::filesystem::path& path, const FloorPoints& points, OutputFrame frame);
// ".ply", ".pcd".
const std::vector<std::string>& floorPointsExtensions();

}  // namespace fslab
