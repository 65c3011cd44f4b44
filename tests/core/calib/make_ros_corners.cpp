// Writes tests/data/calib/ros_fisheye_corners from the 46 ROS fisheye pairs
// (PROVENANCE.md in tests/data/calib/ros_image_pipeline_pr439_fisheye_stereo; the full
// set is not in the repository):
//   make_ros_corners IMAGE_DIR [OUT_DIR]
// left.yaml and right.yaml hold the pixels of view i = pair left-/right-NNNN.png with
// NNNN = i, object.yaml the board's corners (one node for every view), the files
// `fslab-cli calibrate --points-left left.yaml --points-right right.yaml --object-points
// object.yaml --image-size 800x503` reads. Every pair must show the whole board in both
// images (a point file cannot say that a view is missing).
#include <cstdio>

#include "core/calib/board.h"
#include "tests/core/calib/ros_corners.h"

int main(int argc, char** argv) {
  namespace rc = fslab::testing;
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s IMAGE_DIR [OUT_DIR]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path out_dir = argc == 3 ? std::filesystem::path(argv[2]) : rc::rosCornerDir();
  try {
    const fslab::CalibData data = rc::detectRosPairs(argv[1]);
    const fslab::BoardSpec board = fslab::BoardSpec::parse(rc::kRosBoard);
    const size_t corners = static_cast<size_t>(board.cols * board.rows);
    std::vector<std::vector<Eigen::Vector2d>> px[2];
    for (size_t i = 0; i < data.views.size(); ++i) {
      const fslab::CalibView& v = data.views[i];
      if (rc::rosPairIndex(v.name) != static_cast<int>(i)) {
        std::fprintf(stderr, "%s: view %zu is %s; pairs must be numbered 0000 on without gaps\n", argv[1], i,
                     v.name.c_str());
        return 2;
      }
      for (int c = 0; c < 2; ++c) {
        if (v.cameras[c].pixels.size() != corners || v.cameras[c].board_points != data.views[0].cameras[0].board_points) {
          std::fprintf(stderr, "%s: %s camera %d: not the whole board (%zu corners)\n", argv[1], v.name.c_str(), c,
                       v.cameras[c].pixels.size());
          return 2;
        }
        px[c].push_back(v.cameras[c].pixels);
      }
    }
    std::filesystem::create_directories(out_dir);
    rc::writeCompactPointFile<2>(out_dir / "left.yaml", px[0], 4);
    rc::writeCompactPointFile<2>(out_dir / "right.yaml", px[1], 4);
    rc::writeCompactPointFile<3>(out_dir / "object.yaml", {data.views[0].cameras[0].board_points}, 6);
    std::printf("%zu pairs of %zu corners written to %s\n", data.views.size(), corners, out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
