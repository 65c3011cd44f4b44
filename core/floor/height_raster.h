// A height grid as a 16-bit PNG with a YAML beside it (docs/formats.md, "Height raster —
// PNG and YAML"), in the conventions of ROS map_server's map.yaml and grid_map's image
// layers: `fslab-cli floor --raster` writes the frame's world grid (`--grid-out`'s cells),
// and a fused map can write its own grid the same way.
//
// The image is the grid seen from above, the length axis (the target area's direction)
// to the right: pixel (row r, column c) is the cell of width index i = r and length index
// j = c (HeightGrid, heights.h), so the image is grid.cols rows by grid.rows columns, the
// first row the grid's i = 0 side, which lies to the left of the direction. A pixel holds
// the cell's mean height: height = height_offset + height_scale * value for value >= 1;
// 0 is a cell without samples (no data). The scale is 0.1 mm and value 32768 is height 0
// (heights within +-3.2767 m), doubled until the grid's heights fit when they are
// larger, so no height is ever clipped.
#pragma once

#include <filesystem>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/floor/heights.h"
#include "core/io/output_frame.h"

namespace fslab {

struct HeightRaster {
  cv::Mat image;              // CV_16UC1, grid.cols x grid.rows; 0: no data
  double resolution = 0;      // m per pixel: the grid's cell
  double height_scale = 0;    // m per value
  double height_offset = 0;   // m: the height of value 0 (never written as a height)
  OutputFrame frame = OutputFrame::kFslab;
  // The geometry in `frame`: pixel (r, c) at height h is the point
  //   top_left_center + c resolution column_axis + r resolution row_axis + h up_axis.
  Eigen::Vector3d top_left_center = Eigen::Vector3d::Zero();  // pixel (0, 0)'s centre, height 0
  Eigen::Vector3d column_axis = Eigen::Vector3d::Zero();      // unit: toward larger columns
  Eigen::Vector3d row_axis = Eigen::Vector3d::Zero();         // unit: toward larger rows (down)
  Eigen::Vector3d up_axis = Eigen::Vector3d::Zero();          // unit: the height's direction
  // map_server's `origin`: the lower-left pixel's outer corner on the floor in the frame's
  // two horizontal coordinates, and the column axis's heading (rad): (x, y, yaw from +x
  // toward +y) in ROS's frame, (X, Z, heading from +Z toward +X) in fslab's.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
};

// The raster of `grid` (cells laid out as buildHeightGrid lays them: gridFrame, profile.h).
// std::invalid_argument for a grid without cells.
HeightRaster heightRaster(const HeightGrid& grid, OutputFrame frame);

// The YAML that goes beside the PNG; `image_name` is the PNG's file name as the YAML
// names it (map_server reads it relative to the YAML's folder). InputError if the name is
// not UTF-8.
std::string heightRasterYaml(const HeightRaster& raster, const std::string& image_name);

// Writes the PNG at `png_path` and the YAML (naming `image_name`) at `yaml_path`, each
// atomically; a caller that needs both or neither stages them together (OutputSet).
void writeHeightRaster(const std::filesystem::path& png_path, const std::filesystem::path& yaml_path,
                       const HeightRaster& raster, const std::string& image_name);

}  // namespace fslab
