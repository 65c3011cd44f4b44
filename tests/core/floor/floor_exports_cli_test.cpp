// fslab-cli floor's point cloud and raster (--points-out, --raster, --z-up) end to end on
// `fslab-cli synth` output, against the run's own heights and grid CSVs: the cloud holds
// every valid row's point, height, sigma and disparity, the raster every grid cell's mean
// within half its step, at the place its YAML says; the CSVs are the bytes of a run
// without them; bad names and paths are refused with exit 2 before anything is written.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "tests/support/files.h"
#include "tests/support/point_files.h"

namespace {

namespace fs = std::filesystem;
using fslab::testing::namesIn;
using fslab::testing::slurp;

const char* kStderr = "/tmp/fslab-floor-exports-cli-stderr.txt";

int run(const std::string& args) {
  const std::string cmd = std::string(FSLAB_CLI) + " " + args + " 2>" + kStderr;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The rows of a CSV with a header, as numbers ("" -> NaN), `columns` first ones.
std::vector<std::vector<double>> csvRows(const fs::path& path) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(cell.empty() ? NAN : std::stod(cell));
    if (!line.empty() && line.back() == ',') row.push_back(NAN);
    rows.push_back(row);
  }
  return rows;
}

Eigen::Vector3d vec3(const YAML::Node& n) { return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()}; }

class FloorExportsCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fslab::testing::freshTempDir("fslab-floor-exports-cli");
    ASSERT_EQ(run("synth --scene floor --out " + (dir_ / "scene").string()), 0);
    // A 1.6 m x 2.0 m area turned by 20 degrees: the raster's axes are not the world's.
    std::ofstream(dir_ / "params.json") << R"({"format": "fslab.floor.v1",
      "target_area": {"center": [-0.4, 0.0, -1.0], "width": 1.2, "length": 1.6, "direction_deg": 20.0}})";
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string inputs() {
    const fs::path s = dir_ / "scene";
    return "--rig " + (s / "rig.json").string() + " --left " + (s / "left.png").string() + " --right " +
           (s / "right.png").string() + " --params " + (dir_ / "params.json").string();
  }
  static fs::path out(const std::string& name) {
    fs::create_directories(dir_ / "out");
    return dir_ / "out" / name;
  }
  static inline fs::path dir_;
};

// Every valid row of the heights CSV (u,v,valid,disparity,X,Y,Z,height_approx,sigma) is a
// point of the cloud, in order; `ros`: x = Z, y = X, z = Y.
void expectCloudOfCsv(const fslab::testing::PointFile& cloud, const std::vector<std::vector<double>>& rows,
                      bool ros) {
  const bool ply = cloud.fields[3] == "scalar_height";
  std::size_t n = 0;
  // The CSV's 7 decimals and the cloud's float: 1e-6 m, 1e-4 px.
  for (const auto& r : rows) {
    if (r[2] != 1) continue;
    ASSERT_LT(n, cloud.points.size());
    const auto& p = cloud.points[n++];
    const double x = r[4], y = r[5], z = r[6];
    EXPECT_NEAR(p.at("x"), ros ? z : x, 1e-6);
    EXPECT_NEAR(p.at("y"), ros ? x : y, 1e-6);
    EXPECT_NEAR(p.at("z"), ros ? y : z, 1e-6);
    EXPECT_NEAR(p.at(ply ? "scalar_height" : "height"), y, 1e-6);
    EXPECT_NEAR(p.at(ply ? "scalar_sigma" : "sigma"), r[8], 1e-6);
    EXPECT_NEAR(p.at(ply ? "scalar_disparity" : "disparity"), r[3], 1e-4);
  }
  EXPECT_EQ(n, cloud.points.size());
  EXPECT_GT(n, 400u);  // the 1.2 m x 1.6 m area at sample 20 holds ~580
}

// Every cell of the grid CSV (X,Z,count,mean,...) at the raster's pixel its YAML places
// it at, with its mean within half a step; as many data pixels as cells.
void expectRasterOfGrid(const fs::path& png_path, const fs::path& yaml_path,
                        const std::vector<std::vector<double>>& cells, bool ros) {
  const cv::Mat png = cv::imread(png_path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_16UC1);
  const YAML::Node y = YAML::LoadFile(yaml_path.string());
  EXPECT_EQ(y["image"].as<std::string>(), png_path.filename().string());
  EXPECT_EQ(y["frame"].as<std::string>(), ros ? "ros_z_up" : "fslab_y_up");
  const double res = y["resolution"].as<double>(), scale = y["height_scale"].as<double>(),
               offset = y["height_offset"].as<double>();
  EXPECT_EQ(res, 0.02);  // grid_cell's default
  EXPECT_NEAR(y["origin"][2].as<double>(), 20 * M_PI / 180, 1e-9);  // the area's direction
  const Eigen::Vector3d first = vec3(y["top_left_center"]), col = vec3(y["column_axis"]), row = vec3(y["row_axis"]);
  for (const auto& c : cells) {
    const Eigen::Vector3d at = ros ? Eigen::Vector3d(c[1], c[0], 0) : Eigen::Vector3d(c[0], 0, c[1]);
    const double fc = (at - first).dot(col) / res, fr = (at - first).dot(row) / res;
    const int pc = static_cast<int>(std::lround(fc)), pr = static_cast<int>(std::lround(fr));
    // The CSV's cell centre (7 decimals) is a pixel's centre.
    ASSERT_NEAR(fc, pc, 1e-3);
    ASSERT_NEAR(fr, pr, 1e-3);
    ASSERT_TRUE(pr >= 0 && pc >= 0 && pr < png.rows && pc < png.cols) << pr << "," << pc;
    const int v = png.at<std::uint16_t>(pr, pc);
    ASSERT_GE(v, 1);
    EXPECT_LE(std::abs(offset + scale * v - c[3]), 0.5 * scale + 1e-6);
  }
  EXPECT_EQ(static_cast<std::size_t>(cv::countNonZero(png)), cells.size());
}

TEST_F(FloorExportsCli, CloudAndRasterHoldTheCsvsNumbers) {
  const fs::path base_csv = out("base.csv"), base_grid = out("base-grid.csv");
  ASSERT_EQ(run("floor " + inputs() + " --out " + base_csv.string() + " --grid-out " + base_grid.string()), 0)
      << slurp(kStderr);
  const fs::path csv = out("h.csv"), grid = out("g.csv"), ply = out("cloud.ply"), png = out("map.png");
  ASSERT_EQ(run("floor " + inputs() + " --out " + csv.string() + " --grid-out " + grid.string() + " --points-out " +
                ply.string() + " --raster " + png.string()),
            0)
      << slurp(kStderr);
  // The CSVs are the bytes they were without the new outputs.
  EXPECT_TRUE(slurp(csv) == slurp(base_csv));
  EXPECT_TRUE(slurp(grid) == slurp(base_grid));
  const auto rows = csvRows(csv);
  const auto cells = csvRows(grid);
  expectCloudOfCsv(fslab::testing::readPly(ply), rows, false);
  expectRasterOfGrid(png, out("map.yaml"), cells, false);

  // --z-up: ROS's frame, a PCD by its name; the raster's image is the same picture.
  const fs::path pcd = out("cloud.pcd"), png_ros = out("map-ros.png");
  ASSERT_EQ(run("floor " + inputs() + " --out " + out("h2.csv").string() + " --points-out " + pcd.string() +
                " --raster " + png_ros.string() + " --z-up"),
            0)
      << slurp(kStderr);
  expectCloudOfCsv(fslab::testing::readPcd(pcd), rows, true);
  expectRasterOfGrid(png_ros, out("map-ros.yaml"), cells, true);
  EXPECT_EQ(cv::norm(cv::imread(png.string(), cv::IMREAD_UNCHANGED),
                     cv::imread(png_ros.string(), cv::IMREAD_UNCHANGED), cv::NORM_INF),
            0.0);
  // Nothing but the outputs in the folder: no temporaries.
  for (const std::string& name : namesIn(dir_ / "out")) EXPECT_EQ(name.find("fslab-tmp"), std::string::npos) << name;
}

TEST_F(FloorExportsCli, BadNamesAndPathsAreRefusedBeforeAnythingIsWritten) {
  const fs::path csv = out("refused.csv");
  fs::create_directories(dir_ / "out" / "taken.yaml");
  const std::pair<std::string, std::string> bad[] = {
      {"--points-out " + out("cloud.xyz").string(), "--points-out " + out("cloud.xyz").string() +
                                                        ": the floor points PLY/PCD is written as .ply or .pcd"},
      {"--raster " + out("map.tif").string(), "--raster " + out("map.tif").string() +
                                                  ": the height raster PNG is written as .png"},
      // The YAML beside the PNG is checked as any output is.
      {"--raster " + out("taken.png").string(), "--raster's YAML " + out("taken.yaml").string() + ": is a folder"},
      {"--raster " + (dir_ / "missing" / "m.png").string(), "--raster " + (dir_ / "missing" / "m.png").string()},
      {"--raster " + out("h.png").string() + " --grid-out " + out("h.yaml").string(),
       "--raster's YAML " + out("h.yaml").string() + ": is also --grid-out's path"},
      // --z-up without a cloud or raster would change nothing.
      {"--z-up", "--z-up changes the frame of --points-out and --raster only"},
  };
  for (const auto& [args, message] : bad) {
    EXPECT_EQ(run("floor " + inputs() + " --out " + csv.string() + " " + args), 2) << args;
    EXPECT_NE(slurp(kStderr).find(message), std::string::npos) << slurp(kStderr);
    EXPECT_FALSE(fs::exists(csv)) << args;
  }
  EXPECT_FALSE(fs::exists(out("taken.png")));
  EXPECT_FALSE(fs::exists(out("h.png")));
  // The raster is a single pair's, as the grid.
  const fs::path s = dir_ / "scene", rec = dir_ / "rec";
  fs::create_directories(rec / "left");
  fs::create_directories(rec / "right");
  for (const char* side : {"left", "right"}) {
    fs::copy_file(s / (std::string(side) + ".png"), rec / side / "000000.png", fs::copy_options::overwrite_existing);
    fs::copy_file(s / (std::string(side) + ".png"), rec / side / "000001.png", fs::copy_options::overwrite_existing);
  }
  std::ofstream(rec / "frames.csv") << "index,t_left_ns,t_right_ns,left,right\n"
                                    << "3,1000,1001,left/000000.png,right/000000.png\n"
                                    << "8,2000,2001,left/000001.png,right/000001.png\n";
  EXPECT_EQ(run("floor --rig " + (s / "rig.json").string() + " --recording " + rec.string() + " --out " +
                csv.string() + " --raster " + out("rec.png").string()),
            2);
  EXPECT_NE(slurp(kStderr).find("--disparity/--raster are for a single pair"), std::string::npos) << slurp(kStderr);
}

// A recording's cloud: every frame's points, each with its frames.csv index.
TEST_F(FloorExportsCli, RecordingCloudHoldsEveryFrameWithItsIndex) {
  const fs::path s = dir_ / "scene", rec = dir_ / "rec2";
  fs::create_directories(rec / "left");
  fs::create_directories(rec / "right");
  for (const char* side : {"left", "right"})
    for (const char* n : {"000000.png", "000001.png"})
      fs::copy_file(s / (std::string(side) + ".png"), rec / side / n, fs::copy_options::overwrite_existing);
  std::ofstream(rec / "frames.csv") << "index,t_left_ns,t_right_ns,left,right\n"
                                    << "3,1000,1001,left/000000.png,right/000000.png\n"
                                    << "8,2000,2001,left/000001.png,right/000001.png\n";
  const fs::path csv = out("rec.csv"), ply = out("rec.ply");
  ASSERT_EQ(run("floor --rig " + (s / "rig.json").string() + " --recording " + rec.string() + " --params " +
                (dir_ / "params.json").string() + " --out " + csv.string() + " --points-out " + ply.string()),
            0)
      << slurp(kStderr);
  const auto cloud = fslab::testing::readPly(ply);
  ASSERT_EQ(cloud.fields.back(), "scalar_frame");
  std::size_t n = 0;
  for (const auto& r : csvRows(csv)) {  // frame,u,v,valid,disparity,X,Y,Z,height_approx,sigma
    if (r[3] != 1) continue;
    ASSERT_LT(n, cloud.points.size());
    const auto& p = cloud.points[n++];
    EXPECT_EQ(p.at("scalar_frame"), r[0]);
    EXPECT_NEAR(p.at("y"), r[6], 1e-6);
  }
  EXPECT_EQ(n, cloud.points.size());
  EXPECT_EQ(cloud.points.front().at("scalar_frame"), 3.0);
  EXPECT_EQ(cloud.points.back().at("scalar_frame"), 8.0);
}

}  // namespace
