#include "core/floor/height_raster.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/floor/profile.h"
#include "core/io/image_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {

namespace {

constexpr double kBaseScale = 1e-4;  // m per value: 0.1 mm
constexpr int kZero = 32768;         // the value of height 0

Eigen::Vector3d onFloor(const Eigen::Vector2d& xz) { return {xz.x(), 0.0, xz.y()}; }

// 10 significant digits; + 0.0 writes -0 as 0.
std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v + 0.0);
  return buf;
}

std::string vec(const Eigen::Vector3d& v) {
  char buf[120];
  std::snprintf(buf, sizeof buf, "[%.10g, %.10g, %.10g]", v.x() + 0.0, v.y() + 0.0, v.z() + 0.0);
  return buf;
}

}  // namespace

HeightRaster heightRaster(const HeightGrid& grid, OutputFrame frame) {
  if (grid.cols <= 0 || grid.rows <= 0 || grid.cells.size() != std::size_t(grid.cols) * grid.rows)
    throw std::invalid_argument("heightRaster: a grid without cells");
  HeightRaster r;
  r.resolution = grid.cell;
  r.frame = frame;
  // The scale: 0.1 mm, doubled until every mean fits in +-32767 values.
  double largest = 0;
  for (const HeightCell& c : grid.cells)
    if (c.count > 0) largest = std::max(largest, std::abs(c.mean));
  r.height_scale = kBaseScale;
  while (std::round(largest / r.height_scale) > kZero - 1) r.height_scale *= 2;
  r.height_offset = -kZero * r.height_scale;

  r.image = cv::Mat(grid.cols, grid.rows, CV_16UC1, cv::Scalar(0));
  for (int j = 0; j < grid.rows; ++j)
    for (int i = 0; i < grid.cols; ++i) {
      const HeightCell& c = grid.cells[std::size_t(j) * grid.cols + i];
      if (c.count > 0)
        r.image.at<std::uint16_t>(i, j) = static_cast<std::uint16_t>(kZero + std::lround(c.mean / r.height_scale));
    }

  const HeightGridFrame f = gridFrame(grid);
  const Eigen::Vector2d centre00 = f.corner + 0.5 * grid.cell * (f.width_axis + f.length_axis);
  r.top_left_center = inOutputFrame(frame, onFloor(centre00));
  r.column_axis = inOutputFrame(frame, onFloor(f.length_axis));
  r.row_axis = inOutputFrame(frame, onFloor(f.width_axis));
  r.up_axis = inOutputFrame(frame, Eigen::Vector3d(0, 1, 0));
  // The lower-left pixel (the last row, the first column): its corner away from the
  // image's other pixels, at the grid's far width side and its near length side.
  const Eigen::Vector2d lower_left = f.corner + grid.cols * grid.cell * f.width_axis;
  const double heading = std::atan2(f.length_axis.x(), f.length_axis.y());  // from +Z toward +X
  const Eigen::Vector3d corner = inOutputFrame(frame, onFloor(lower_left));
  switch (frame) {
    case OutputFrame::kFslab: r.origin = {corner.x(), corner.z(), heading}; break;
    case OutputFrame::kRosZUp: r.origin = {corner.x(), corner.y(), heading}; break;
  }
  return r;
}

std::string heightRasterYaml(const HeightRaster& r, const std::string& image_name) {
  std::string name;
  try {
    name = nlohmann::json(image_name).dump();  // a double-quoted YAML scalar: JSON's escapes
  } catch (const nlohmann::json::exception&) {
    throw InputError(image_name + ": the raster's file name is not UTF-8, so its YAML cannot name it");
  }
  const bool ros = r.frame == OutputFrame::kRosZUp;
  std::string y = "# fslab height raster (docs/formats.md, \"Height raster - PNG and YAML\")\n";
  y += "format: fslab.height_raster.v1\n";
  // map_server's keys (its map.yaml): the image, m per pixel, the lower-left pixel's pose.
  y += "image: " + name + "\n";
  y += "resolution: " + number(r.resolution) + "\n";
  y += "origin: " + vec(r.origin) + "\n";
  // map_server requires these three; fslab says nothing about occupancy (its example's
  // values, so that the file loads and shows where the map lies).
  y += "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  // The heights: height = height_offset + height_scale * value, value 0 = no data.
  // grid_map's image layer (black = min_height, white = max_height) decodes the same.
  y += "height_scale: " + number(r.height_scale) + "\n";
  y += "height_offset: " + number(r.height_offset) + "\n";
  y += "no_data_value: 0\n";
  y += "min_height: " + number(r.height_offset) + "\n";
  y += "max_height: " + number(r.height_offset + 65535 * r.height_scale) + "\n";
  // The geometry in 3D: pixel (r, c) at height h is
  // top_left_center + c resolution column_axis + r resolution row_axis + h up_axis.
  y += std::string("frame: ") + (ros ? "ros_z_up" : "fslab_y_up") + "\n";
  y += "top_left_center: " + vec(r.top_left_center) + "\n";
  y += "column_axis: " + vec(r.column_axis) + "\n";
  y += "row_axis: " + vec(r.row_axis) + "\n";
  y += "up_axis: " + vec(r.up_axis) + "\n";
  return y;
}

void writeHeightRaster(const std::filesystem::path& png_path, const std::filesystem::path& yaml_path,
                       const HeightRaster& raster, const std::string& image_name) {
  const std::string yaml = heightRasterYaml(raster, image_name);
  writePngAtomic(png_path, raster.image);
  writeFileAtomic(yaml_path, yaml);
}

}  // namespace fslab
