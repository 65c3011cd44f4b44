// The height raster (core/floor/height_raster.h) read back as its users read it: the PNG
// with OpenCV, the YAML with yaml-cpp (as map_server does). Every cell's mean within half
// a quantisation step, empty cells as no data, and each pixel where the grid's cell lies:
// by the YAML's own geometry, by map_server's origin convention in ROS's frame and by
// fslab's, on a grid turned by 30 degrees.
#include "core/floor/height_raster.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "core/util/error.h"
#include "tests/support/files.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;

// A grid laid out as buildHeightGrid lays it (width axis (-cos t, sin t), length axis
// (sin t, cos t)) holding a tilted plane with a step; every fifth cell empty.
HeightGrid plane(double direction_deg, double cell, double step_m) {
  const double t = direction_deg * M_PI / 180;
  const Eigen::Vector2d l(std::sin(t), std::cos(t)), w(-std::cos(t), std::sin(t));
  HeightGrid g;
  g.cell = cell;
  g.cols = 9;
  g.rows = 14;
  const Eigen::Vector2d corner = Eigen::Vector2d(-0.4, -1.0) - 0.5 * g.cols * cell * w - 0.5 * g.rows * cell * l;
  for (int j = 0; j < g.rows; ++j)
    for (int i = 0; i < g.cols; ++i) {
      HeightCell c;
      c.center_xz = corner + (i + 0.5) * cell * w + (j + 0.5) * cell * l;
      c.count = (j * g.cols + i) % 5 == 2 ? 0 : 3;
      c.mean = 0.031 * c.center_xz.x() - 0.017 * c.center_xz.y() + (j > 7 ? step_m : 0.0);
      g.cells.push_back(c);
    }
  return g;
}

Eigen::Vector3d vec3(const YAML::Node& n) { return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()}; }

class HeightRasterTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::freshTempDir("fslab-height-raster"); }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `grid`'s raster in `frame`, reads both files back and checks every cell's
  // height and place by the YAML's keys.
  YAML::Node writeAndCheck(const HeightGrid& grid, OutputFrame frame) {
    writeHeightRaster(dir_ / "map.png", dir_ / "map.yaml", heightRaster(grid, frame), "map.png");
    const cv::Mat png = cv::imread((dir_ / "map.png").string(), cv::IMREAD_UNCHANGED);
    const YAML::Node y = YAML::LoadFile((dir_ / "map.yaml").string());
    EXPECT_EQ(png.type(), CV_16UC1);
    EXPECT_EQ(png.rows, grid.cols);
    EXPECT_EQ(png.cols, grid.rows);
    EXPECT_EQ(y["image"].as<std::string>(), "map.png");
    EXPECT_EQ(y["resolution"].as<double>(), grid.cell);
    EXPECT_EQ(y["no_data_value"].as<int>(), 0);
    const double scale = y["height_scale"].as<double>(), offset = y["height_offset"].as<double>();
    const double res = y["resolution"].as<double>();
    const Eigen::Vector3d first = vec3(y["top_left_center"]), col = vec3(y["column_axis"]),
                          row = vec3(y["row_axis"]), up = vec3(y["up_axis"]);
    // grid_map's image layer: black = min_height, white = max_height, linear between.
    const double min_h = y["min_height"].as<double>(), max_h = y["max_height"].as<double>();
    for (int j = 0; j < grid.rows; ++j)
      for (int i = 0; i < grid.cols; ++i) {
        const HeightCell& c = grid.cells[j * grid.cols + i];
        const int r = i, k = j;  // the pixel of cell (i, j)
        const int v = png.at<std::uint16_t>(r, k);
        if (c.count == 0) {
          EXPECT_EQ(v, 0) << i << "," << j;
          continue;
        }
        EXPECT_GE(v, 1);
        const double h = offset + scale * v;
        EXPECT_LE(std::abs(h - c.mean), 0.5 * scale + 1e-12) << i << "," << j;
        EXPECT_NEAR(min_h + (max_h - min_h) * v / 65535.0, h, 1e-9);
        // The pixel's centre at its height is the cell's centre at its height.
        const Eigen::Vector3d at = first + k * res * col + r * res * row + h * up;
        const Eigen::Vector3d want = inOutputFrame(frame, Eigen::Vector3d(c.center_xz.x(), h, c.center_xz.y()));
        EXPECT_LT((at - want).norm(), 1e-9) << i << "," << j;
      }
    return y;
  }
  fs::path dir_;
};

TEST_F(HeightRasterTest, RosFrameFollowsMapServersOrigin) {
  const HeightGrid grid = plane(30, 0.02, 0.05);
  const YAML::Node y = writeAndCheck(grid, OutputFrame::kRosZUp);
  EXPECT_EQ(y["frame"].as<std::string>(), "ros_z_up");
  EXPECT_EQ(y["negate"].as<int>(), 0);
  EXPECT_TRUE(y["occupied_thresh"] && y["free_thresh"]);  // map_server requires them
  EXPECT_EQ(vec3(y["up_axis"]), Eigen::Vector3d(0, 0, 1));
  // map_server: column c, row r of an image H rows high lies at origin + R(yaw) ((c + 0.5)
  // res, (H - 1 - r + 0.5) res) in the map frame: the lower-left pixel's corner is origin.
  const Eigen::Vector3d origin = vec3(y["origin"]);
  EXPECT_NEAR(origin.z(), 30 * M_PI / 180, 1e-9);  // fslab's heading is ROS's yaw
  const double res = grid.cell, cy = std::cos(origin.z()), sy = std::sin(origin.z());
  const int height = grid.cols;
  for (int j = 0; j < grid.rows; ++j)
    for (int i = 0; i < grid.cols; ++i) {
      const double a = (j + 0.5) * res, b = (height - 1 - i + 0.5) * res;
      const Eigen::Vector2d xy(origin.x() + cy * a - sy * b, origin.y() + sy * a + cy * b);
      const Eigen::Vector2d& xz = grid.cells[j * grid.cols + i].center_xz;
      EXPECT_LT((xy - Eigen::Vector2d(xz.y(), xz.x())).norm(), 1e-9) << i << "," << j;  // x = Z, y = X
    }
}

TEST_F(HeightRasterTest, FslabFrameOriginIsTheCornersXZAndTheHeading) {
  const HeightGrid grid = plane(30, 0.02, 0.05);
  const YAML::Node y = writeAndCheck(grid, OutputFrame::kFslab);
  EXPECT_EQ(y["frame"].as<std::string>(), "fslab_y_up");
  EXPECT_EQ(vec3(y["up_axis"]), Eigen::Vector3d(0, 1, 0));
  // The lower-left pixel (last row, first column): cell (cols - 1, 0)'s outer corner.
  const double t = 30 * M_PI / 180;
  const Eigen::Vector2d l(std::sin(t), std::cos(t)), w(-std::cos(t), std::sin(t));
  const Eigen::Vector2d corner = grid.cells[grid.cols - 1].center_xz + 0.5 * grid.cell * (w - l);
  const Eigen::Vector3d origin = vec3(y["origin"]);
  EXPECT_NEAR(origin.x(), corner.x(), 1e-9);
  EXPECT_NEAR(origin.y(), corner.y(), 1e-9);
  EXPECT_NEAR(origin.z(), t, 1e-9);
}

TEST_F(HeightRasterTest, ScaleIsATenthOfAMillimetreAroundZeroAndGrowsRatherThanClip) {
  const HeightRaster fine = heightRaster(plane(0, 0.05, 0.05), OutputFrame::kFslab);
  EXPECT_EQ(fine.height_scale, 1e-4);
  EXPECT_NEAR(fine.height_offset, -3.2768, 1e-12);
  // A 5 m step does not fit in +-3.2767 m at 0.1 mm: the scale doubles to 0.2 mm.
  const HeightGrid tall = plane(0, 0.05, 5.0);
  const YAML::Node y = writeAndCheck(tall, OutputFrame::kFslab);
  EXPECT_EQ(y["height_scale"].as<double>(), 2e-4);
}

// One cell: its centre gives no direction, the grid's width axis does (buildHeightGrid
// sets it), so the raster still turns with the area.
TEST_F(HeightRasterTest, OneCellKeepsTheAreasDirection) {
  const double t = 30 * M_PI / 180;
  HeightGrid g;
  g.cell = 0.5;
  g.cols = g.rows = 1;
  g.width_axis = Eigen::Vector2d(-std::cos(t), std::sin(t));
  HeightCell c;
  c.center_xz = Eigen::Vector2d(1.0, 2.0);
  c.count = 4;
  c.mean = 0.1;
  g.cells = {c};
  const HeightRaster r = heightRaster(g, OutputFrame::kRosZUp);
  EXPECT_NEAR(r.origin.z(), t, 1e-12);
  EXPECT_LT((r.row_axis - Eigen::Vector3d(std::sin(t), -std::cos(t), 0)).norm(), 1e-12);
  EXPECT_LT((r.top_left_center - Eigen::Vector3d(2.0, 1.0, 0)).norm(), 1e-12);
  EXPECT_EQ(r.image.at<std::uint16_t>(0, 0), 32768 + 1000);
}

TEST_F(HeightRasterTest, YamlQuotesTheImageName) {
  const HeightRaster r = heightRaster(plane(0, 0.05, 0.0), OutputFrame::kFslab);
  writeHeightRaster(dir_ / "a.png", dir_ / "a.yaml", r, "odd: #name \"x\".png");
  EXPECT_EQ(YAML::LoadFile((dir_ / "a.yaml").string())["image"].as<std::string>(), "odd: #name \"x\".png");
  EXPECT_THROW(heightRasterYaml(r, std::string("bad\xff.png")), InputError);
  EXPECT_THROW(heightRaster(HeightGrid{}, OutputFrame::kFslab), std::invalid_argument);
}

}  // namespace
}  // namespace fslab
