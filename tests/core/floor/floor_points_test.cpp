// The floor's point cloud files (core/floor/floor_points.h), read back from their headers
// as CloudCompare and PCL read them: every valid sample, its point, height, sigma and
// disparity within float precision, in fslab's frame and in ROS's z-up frame; a
// recording's frame indices exact. With PCL itself (pcl-tools: pcl_ply2pcd and
// pcl_convert_pcd_ascii_binary, the PLY and PCD readers of pcl_io): both files load, and
// PCL's ASCII of them holds the same fields and numbers; skipped with a message without it.
#include "core/floor/floor_points.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "tests/support/files.h"
#include "tests/support/point_files.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using testing::PointFile;

std::vector<FloorSample> someSamples() {
  std::vector<FloorSample> samples;
  for (int k = 0; k < 7; ++k) {
    FloorSample s;
    s.u = 20 * k;
    s.v = 40;
    s.valid = k != 3;  // one unmatched sample: not a point
    s.disparity = -4.25 + 1.37 * k;
    s.point = Eigen::Vector3d(-0.4 + 0.123456 * k, 0.0031 * k - 0.01, -1.9 + 0.31 * k);
    s.height_approx = s.disparity * 0.02;
    s.sigma = 0.0007 + 0.0001 * k;
    samples.push_back(s);
  }
  return samples;
}

// Each point of `f` against the valid samples in order: float precision (relative 1e-7).
void expectSamples(const PointFile& f, const std::vector<FloorSample>& samples, OutputFrame frame) {
  std::size_t n = 0;
  for (const FloorSample& s : samples) {
    if (!s.valid) continue;
    ASSERT_LT(n, f.points.size());
    const auto& p = f.points[n++];
    const Eigen::Vector3d xyz = inOutputFrame(frame, s.point);
    const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-7 * std::max(1.0, std::abs(b)); };
    EXPECT_TRUE(near(p.at("x"), xyz.x())) << p.at("x") << " " << xyz.x();
    EXPECT_TRUE(near(p.at("y"), xyz.y())) << p.at("y") << " " << xyz.y();
    EXPECT_TRUE(near(p.at("z"), xyz.z())) << p.at("z") << " " << xyz.z();
    const bool ply = f.fields[3] == "scalar_height";
    EXPECT_TRUE(near(p.at(ply ? "scalar_height" : "height"), s.point.y()));
    EXPECT_TRUE(near(p.at(ply ? "scalar_sigma" : "sigma"), s.sigma));
    EXPECT_TRUE(near(p.at(ply ? "scalar_disparity" : "disparity"), s.disparity));
  }
  EXPECT_EQ(n, f.points.size());
}

class FloorPointsTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::freshTempDir("fslab-floor-points"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FloorPointsTest, PlyHoldsTheValidSamplesWithScalarFields) {
  const auto samples = someSamples();
  FloorPoints points;
  appendFloorPoints(&points, samples);
  EXPECT_FALSE(points.with_frame);
  ASSERT_EQ(points.points.size(), 6u);
  writeFloorPoints(dir_ / "cloud.ply", points, OutputFrame::kFslab);
  const PointFile f = testing::readPly(dir_ / "cloud.ply");
  EXPECT_EQ(f.fields, (std::vector<std::string>{"x", "y", "z", "scalar_height", "scalar_sigma", "scalar_disparity"}));
  EXPECT_NE(f.header.find("element vertex 6\n"), std::string::npos);
  expectSamples(f, samples, OutputFrame::kFslab);
}

TEST_F(FloorPointsTest, PcdHoldsTheSameRecords) {
  const auto samples = someSamples();
  FloorPoints points;
  appendFloorPoints(&points, samples);
  writeFloorPoints(dir_ / "cloud.PCD", points, OutputFrame::kFslab);  // the extension in any case
  const PointFile f = testing::readPcd(dir_ / "cloud.PCD");
  EXPECT_EQ(f.header.rfind("# .PCD v0.7", 0), 0u);
  EXPECT_NE(f.header.find("\nVERSION 0.7\n"), std::string::npos);
  EXPECT_NE(f.header.find("\nWIDTH 6\nHEIGHT 1\n"), std::string::npos);
  EXPECT_NE(f.header.find("\nPOINTS 6\n"), std::string::npos);
  EXPECT_EQ(f.fields, (std::vector<std::string>{"x", "y", "z", "height", "sigma", "disparity"}));
  expectSamples(f, samples, OutputFrame::kFslab);
  // The PLY's records, byte for byte, after another header.
  writeFloorPoints(dir_ / "cloud.ply", points, OutputFrame::kFslab);
  const std::string ply = testing::slurp(dir_ / "cloud.ply"), pcd = testing::slurp(dir_ / "cloud.PCD");
  EXPECT_EQ(ply.substr(ply.size() - 6 * 24), pcd.substr(pcd.size() - 6 * 24));
}

TEST_F(FloorPointsTest, ZUpIsRosFrameOfKnownPoints) {
  // x_ros = Z, y_ros = X, z_ros = Y: fslab's forward (+Z) is ROS's x, its left (+X) y, up z.
  EXPECT_EQ(inOutputFrame(OutputFrame::kRosZUp, Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(3, 1, 2));
  EXPECT_EQ(inOutputFrame(OutputFrame::kRosZUp, Eigen::Vector3d(0, 0, 1)), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(inOutputFrame(OutputFrame::kRosZUp, Eigen::Vector3d(1, 0, 0)), Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(inOutputFrame(OutputFrame::kRosZUp, Eigen::Vector3d(0, 1, 0)), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(inOutputFrame(OutputFrame::kFslab, Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(1, 2, 3));
  // A proper rotation, not a mirror: it keeps cross products (a right-handed frame stays so).
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 0.9);
  const auto ros = [](const Eigen::Vector3d& v) { return inOutputFrame(OutputFrame::kRosZUp, v); };
  EXPECT_LT((ros(a.cross(b)) - ros(a).cross(ros(b))).norm(), 1e-12);
  // fslab's right (forward x up = +Z x +Y = -X) is ROS's -y.
  EXPECT_EQ(ros(Eigen::Vector3d(0, 0, 1).cross(Eigen::Vector3d(0, 1, 0))), Eigen::Vector3d(0, -1, 0));

  const auto samples = someSamples();
  FloorPoints points;
  appendFloorPoints(&points, samples);
  writeFloorPoints(dir_ / "ros.ply", points, OutputFrame::kRosZUp);
  writeFloorPoints(dir_ / "ros.pcd", points, OutputFrame::kRosZUp);
  expectSamples(testing::readPly(dir_ / "ros.ply"), samples, OutputFrame::kRosZUp);
  expectSamples(testing::readPcd(dir_ / "ros.pcd"), samples, OutputFrame::kRosZUp);
  // z is the height there.
  const PointFile f = testing::readPly(dir_ / "ros.ply");
  for (const auto& p : f.points) EXPECT_EQ(p.at("z"), p.at("scalar_height"));
}

TEST_F(FloorPointsTest, RecordingCloudCarriesEachPointsFrame) {
  const auto samples = someSamples();
  FloorPoints points;
  appendFloorPoints(&points, samples, 7);
  appendFloorPoints(&points, samples, 999999999999999);  // the largest index: exact as a double
  EXPECT_TRUE(points.with_frame);
  writeFloorPoints(dir_ / "all.ply", points, OutputFrame::kFslab);
  writeFloorPoints(dir_ / "all.pcd", points, OutputFrame::kFslab);
  const PointFile ply = testing::readPly(dir_ / "all.ply"), pcd = testing::readPcd(dir_ / "all.pcd");
  EXPECT_EQ(ply.fields.back(), "scalar_frame");
  EXPECT_EQ(pcd.fields.back(), "frame");
  EXPECT_NE(pcd.header.find("\nSIZE 4 4 4 4 4 4 8\n"), std::string::npos);
  ASSERT_EQ(ply.points.size(), 12u);
  ASSERT_EQ(pcd.points.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    const double frame = i < 6 ? 7.0 : 999999999999999.0;
    EXPECT_EQ(ply.points[i].at("scalar_frame"), frame);
    EXPECT_EQ(pcd.points[i].at("frame"), frame);
  }
}

TEST_F(FloorPointsTest, NoValidSampleIsAnEmptyCloudAndAnotherNameIsRefused) {
  FloorPoints none;
  writeFloorPoints(dir_ / "none.ply", none, OutputFrame::kFslab);
  EXPECT_TRUE(testing::readPly(dir_ / "none.ply").points.empty());
  EXPECT_EQ(floorPointsExtensions(), (std::vector<std::string>{".ply", ".pcd"}));
  try {
    writeFloorPoints(dir_ / "cloud.xyz", none, OutputFrame::kFslab);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cloud.xyz: a point cloud is written as .ply or .pcd"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "cloud.xyz"));
}

// PCL's ASCII PCD of `path` (a .ply through pcl_ply2pcd first): its FIELDS and rows.
std::pair<std::vector<std::string>, std::vector<std::vector<double>>> pclAscii(const fs::path& path,
                                                                               const fs::path& dir) {
  fs::path pcd = path;
  if (path.extension() == ".ply") {
    pcd = dir / (path.stem().string() + "-from-ply.pcd");
    const std::string cmd = "pcl_ply2pcd " + path.string() + " " + pcd.string() + " >/dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  const fs::path ascii = dir / (pcd.stem().string() + "-ascii.pcd");
  const std::string cmd = "pcl_convert_pcd_ascii_binary " + pcd.string() + " " + ascii.string() + " 0 >/dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::istringstream in(testing::slurp(ascii));
  std::vector<std::string> fields;
  std::vector<std::vector<double>> rows;
  bool data = false;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string key;
    if (data) {
      std::vector<double> row;
      for (double v; words >> v;) row.push_back(v);
      rows.push_back(row);
      continue;
    }
    words >> key;
    if (key == "FIELDS")
      for (std::string f; words >> f;) fields.push_back(f);
    data = key == "DATA";
  }
  return {fields, rows};
}

TEST_F(FloorPointsTest, PclReadsBothFiles) {
  if (std::system("command -v pcl_ply2pcd >/dev/null 2>&1 && command -v pcl_convert_pcd_ascii_binary >/dev/null 2>&1"))
    GTEST_SKIP() << "pcl-tools is not installed (installers/install-deps.sh --test): the checks against PCL did not run";
  const auto samples = someSamples();
  FloorPoints points;
  appendFloorPoints(&points, samples, 7);
  appendFloorPoints(&points, samples, 123456);
  writeFloorPoints(dir_ / "c.ply", points, OutputFrame::kRosZUp);
  writeFloorPoints(dir_ / "c.pcd", points, OutputFrame::kRosZUp);
  for (const char* name : {"c.ply", "c.pcd"}) {
    SCOPED_TRACE(name);
    const auto [fields, rows] = pclAscii(dir_ / name, dir_);
    const std::string p = std::string(name) == "c.ply" ? "scalar_" : "";
    EXPECT_EQ(fields, (std::vector<std::string>{"x", "y", "z", p + "height", p + "sigma", p + "disparity", p + "frame"}));
    ASSERT_EQ(rows.size(), 12u);
    std::size_t n = 0;
    for (const double frame : {7.0, 123456.0})
      for (const FloorSample& s : samples) {
        if (!s.valid) continue;
        const std::vector<double>& r = rows[n++];
        ASSERT_EQ(r.size(), 7u);
        const Eigen::Vector3d xyz = inOutputFrame(OutputFrame::kRosZUp, s.point);
        // PCL's ASCII has 7 significant digits.
        const std::vector<double> want{xyz.x(), xyz.y(), xyz.z(), s.point.y(), s.sigma, s.disparity, frame};
        for (int k = 0; k < 7; ++k) EXPECT_NEAR(r[k], want[k], 1e-6 * std::max(1.0, std::abs(want[k]))) << k;
      }
  }
}

}  // namespace
}  // namespace fslab
