// Ready-made corner files in OpenCV FileStorage form (XML or YAML), as OpenCV's own
// fisheye tests load them (spec, "Command line"): one node per view, image_0 ... image_N,
// each a sequence of 2D pixels (or, for the object-point file, 3D board points in metres).
// A node may be a flat sequence of numbers, a sequence of [x, y(, z)] pairs, or an
// opencv-matrix with 2 or 3 values per point.
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace fslab {

// Reads image_0, image_1, ... until the first missing node. Throws InputError naming the
// file and node ("left.xml: image_4: 95 numbers, not a multiple of 2").
std::vector<std::vector<Eigen::Vector2d>> readImagePointFile(const std::filesystem::path& path);
std::vector<std::vector<Eigen::Vector3d>> readObjectPointFile(const std::filesystem::path& path);

// Writes the same form (used by tests and by the GUI to save detections).
void writeImagePointFile(const std::filesystem::path& path,
                         const std::vector<std::vector<Eigen::Vector2d>>& views);

}  // namespace fslab
