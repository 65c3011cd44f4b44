// The board corners of the 46 ROS fisheye pairs (tests/data/calib/ros_fisheye_corners,
// README.md there) as fslab's detector finds them: detected from the images by
// make_ros_corners, read back by calibrate_ros46_test, which also checks that the detector
// still finds the stored corners in the 15 pairs kept as images.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/calib/board.h"
#include "core/calib/calibrate.h"
#include "core/calib/views.h"
#include "core/util/error.h"

namespace fslab::testing {

// The board: 8 x 6 inner corners; 39 mm squares is an inference (PROVENANCE.md).
inline const char* const kRosBoard = "checkerboard:8x6:0.039";
inline const Eigen::Vector2i kRosImageSize(800, 503);

inline std::filesystem::path rosCornerDir() {
  return std::filesystem::path(FSLAB_TEST_DATA_DIR) / "calib" / "ros_fisheye_corners";
}

// Every left-*.png / right-*.png pair in `dir`, detected as `fslab-cli calibrate --images-left
// --images-right --board` detects them (the right grid aligned with the left one).
inline CalibData detectRosPairs(const std::filesystem::path& dir, DetectionReport* report = nullptr) {
  return detectCalibData(expandImageArgs({(dir / "left-*.png").string()}),
                         expandImageArgs({(dir / "right-*.png").string()}), BoardSpec::parse(kRosBoard), {},
                         report);
}

// The pair index of a view named left-NNNN.png.
inline int rosPairIndex(const std::string& view_name) {
  return std::stoi(view_name.substr(view_name.find('-') + 1, 4));
}

// A point file in the form readImagePointFile / readObjectPointFile read (OpenCV
// FileStorage YAML, one flat sequence per node image_0 ... image_N), with `decimals`
// digits after the point: 4 for pixels (1e-4 px, far below the corners' noise), exact
// for the board points.
template <int D>
void writeCompactPointFile(const std::filesystem::path& path,
                           const std::vector<std::vector<Eigen::Matrix<double, D, 1>>>& views, int decimals) {
  std::ofstream out(path);
  out << "%YAML:1.0\n---\n";
  char buf[32];
  for (size_t i = 0; i < views.size(); ++i) {
    out << "image_" << i << ": [";
    for (size_t k = 0; k < views[i].size(); ++k) {
      for (int d = 0; d < D; ++d) {
        std::snprintf(buf, sizeof buf, "%.*f", decimals, views[i][k](d));
        out << (k + d ? ", " : "") << buf;
      }
    }
    out << "]\n";
  }
  if (!out) throw InputError(path.string() + ": cannot write");
}

}  // namespace fslab::testing
