// The exports table (core/tasks/exports.h): what the CLI options, the app's File menu
// and its --export-* options are made from. Every row names a distinct file with a
// filter that matches its name; the writers write what the source holds and name the
// path when it lacks it. (The files' bytes against the CLI's: the *_frame_test files.)
#include "core/tasks/exports.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/floor/floor_output.h"
#include "core/floor/height_raster.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/output_set.h"
#include "tests/support/files.h"
#include "tests/support/point_files.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;

template <typename Source>
void expectDistinctRows(const std::vector<ExportSpec<Source>>& table, const std::string& required_flag) {
  std::set<std::string> ids, flags, names, options;
  int required = 0;
  for (const ExportSpec<Source>& e : table) {
    EXPECT_TRUE(ids.insert(e.id).second) << e.id;
    EXPECT_TRUE(flags.insert(e.cli_flag).second) << e.cli_flag;
    EXPECT_TRUE(names.insert(e.file_name).second) << e.file_name;
    EXPECT_TRUE(options.insert(e.appOption()).second) << e.appOption();
    EXPECT_EQ(e.cli_flag.rfind("--", 0), 0u) << e.cli_flag;
    EXPECT_EQ(e.appOption(), "export-" + e.id);
    // "heights.csv" goes with "CSV files (*.csv)".
    const std::string ext = fs::path(e.file_name).extension().string();
    EXPECT_NE(e.filter.find("(*" + ext + ")"), std::string::npos) << e.id << ": " << e.filter;
    // "&heights CSV" is the title with a mnemonic.
    std::string plain = e.menu_text;
    plain.erase(plain.find('&'), 1);
    EXPECT_EQ(plain, e.title) << e.id;
    EXPECT_FALSE(e.cli_help.empty()) << e.id;
    EXPECT_TRUE(e.write) << e.id;
    required += e.cli_flag == required_flag;
  }
  EXPECT_EQ(required, 1);
}

TEST(Exports, RowsAreDistinct) {
  expectDistinctRows(floorExports(), "--out");
  expectDistinctRows(objectsExports(), "--out");
  expectDistinctRows(mapExports(), "--out");
  // The CLI refuses these with --recording (its message lists them in this order).
  std::string single;
  for (const auto& e : floorExports())
    if (e.single_frame) single += (single.empty() ? "" : "/") + e.cli_flag;
  EXPECT_EQ(single, "--grid-out/--rectified-left/--rectified-right/--disparity/--raster");
  EXPECT_EQ(exportSpec(floorExports(), "heights").shortcut, "Ctrl+E");
  EXPECT_THROW(exportSpec(floorExports(), "nothing"), std::logic_error);
}

TEST(Exports, FloorWritersWriteTheSource) {
  const fs::path dir = fs::temp_directory_path() / ("fslab_exports_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  FloorResult result;
  FloorSample s;
  s.u = 3;
  s.v = 4;
  s.valid = true;
  s.disparity = 2.5;
  s.point = Eigen::Vector3d(0.1, 0.02, -0.3);
  result.samples = {s};
  result.rect_left = cv::Mat(4, 6, CV_8U, cv::Scalar(77));
  result.disparity = cv::Mat(4, 6, CV_32F, cv::Scalar(5.0f));
  FloorParams params;  // search range 10 px
  const std::string heights = floorHeightsCsv(result);
  EXPECT_EQ(heights.rfind(floorCsvHeader(false), 0), 0u);
  EXPECT_EQ(std::count(heights.begin(), heights.end(), '\n'), 2);
  const FloorExportSource source{result, params, "made,up\n"};
  exportSpec(floorExports(), "heights").write(source, dir / "h.csv");
  EXPECT_EQ(readFile(dir / "h.csv"), "made,up\n") << "the CSV it is given (every frame's, for a recording)";
  exportSpec(floorExports(), "rectified-left").write(source, dir / "l.png");
  EXPECT_EQ(cv::norm(cv::imread((dir / "l.png").string(), cv::IMREAD_UNCHANGED), result.rect_left, cv::NORM_INF), 0.0);
  exportSpec(floorExports(), "disparity").write(source, dir / "d.png");
  const cv::Mat d = cv::imread((dir / "d.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(d.at<unsigned char>(0, 0), 128 + 64);  // 128 + round(5 * 127 / 10)
  try {
    exportSpec(floorExports(), "grid").write(source, dir / "g.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "g.csv").string() + ": no world-grid height map was computed");
  }
  EXPECT_FALSE(fs::exists(dir / "g.csv"));
  fs::remove_all(dir);
}

TEST(Exports, MapWritersWriteTheMap) {
  const fs::path dir = testing::freshTempDir("exports-map-test");
  HeightMap map({0.02, 3.0, 2});
  // Two frames over two cells at X < 0 and one frame over a third: two reliable cells.
  for (int f = 0; f < 2; ++f)
    map.addFrame({{Eigen::Vector3d(-0.01, 0.004, 0.03), 0.001}, {Eigen::Vector3d(-0.03, 0.010, 0.05), 0.001}});
  map.addFrame({{Eigen::Vector3d(0.11, 0.0, 0.11), 0.001}});
  const MapExportSource source{map};
  exportSpec(mapExports(), "map").writeAt(source, dir / "m.csv");
  EXPECT_EQ(readFile(dir / "m.csv"), heightMapCsv(map.cells()));
  const auto& raster = exportSpec(mapExports(), "raster");
  raster.writeAt(source, dir / "m.png");
  const HeightRaster want = heightRaster(map.reliableGrid(), OutputFrame::kFslab);
  const cv::Mat png = cv::imread((dir / "m.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.size(), cv::Size(2, 2));  // the reliable cells' box: 2 x 2 cells, one empty
  EXPECT_EQ(cv::norm(png, want.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::countNonZero(png), 2);
  EXPECT_EQ(readFile(dir / "m.yaml"), heightRasterYaml(want, "m.png"));
  // No reliable cell: named, nothing written.
  HeightMap sparse({0.02, 3.0, 5});
  sparse.addFrame({{Eigen::Vector3d(0, 0, 0), 0.001}});
  EXPECT_THROW(raster.writeAt(MapExportSource{sparse}, dir / "none.png"), InputError);
  EXPECT_FALSE(fs::exists(dir / "none.png"));
  EXPECT_FALSE(fs::exists(dir / "none.yaml"));
}

TEST(Exports, ViewExportsAreTheProfile) {
  ASSERT_EQ(viewExports().size(), 1u);
  const auto& e = exportSpec(viewExports(), "profile");
  EXPECT_EQ(e.menu_text, "&profile CSV");
  EXPECT_EQ(e.file_name, "profile.csv");
  EXPECT_TRUE(e.cli_flag.empty());  // the app's only
  const fs::path dir = testing::freshTempDir("fslab_view_exports_test");
  std::vector<NamedProfile> profiles{{"truth", {{0.0, 0.5}, {0.01, 0.02}, {}}}};
  e.writeAt(ProfileExportSource{profiles, {0, 0}, {0.5, 0}}, dir / "p.csv");
  EXPECT_EQ(readFile(dir / "p.csv"), profileCsv(profiles, {0, 0}, {0.5, 0}));
  fs::remove_all(dir);
}

// A frame with a 2 x 3 grid (one empty cell) and three samples, one unmatched.
class FloorFileExports : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::freshTempDir("fslab_floor_file_exports");
    for (int k = 0; k < 3; ++k) {
      FloorSample s;
      s.valid = k != 1;
      s.disparity = 1.5 * k;
      s.point = Eigen::Vector3d(0.1 * k, 0.01 * k, -1.0 - 0.2 * k);
      s.sigma = 0.001;
      result_.samples.push_back(s);
    }
    HeightGrid g;
    g.cell = 0.1;
    g.cols = 2;
    g.rows = 3;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 2; ++i) {
        HeightCell c;
        c.center_xz = Eigen::Vector2d(-0.1 * (i + 0.5), 0.1 * (j + 0.5));
        c.count = j == 1 && i == 0 ? 0 : 2;
        c.mean = 0.01 * (i + 2 * j);
        g.cells.push_back(c);
      }
    result_.grid = g;
  }
  void TearDown() override { fs::remove_all(dir_); }
  FloorExportSource source(OutputFrame frame = OutputFrame::kFslab) const {
    return {result_, params_, heights_, nullptr, frame};
  }
  fs::path dir_;
  FloorResult result_;
  FloorParams params_;
  std::string heights_ = "h\n";
};

TEST_F(FloorFileExports, PointsAreTheValidSamplesByTheExtension) {
  const auto& e = exportSpec(floorExports(), "points");
  EXPECT_FALSE(e.single_frame);  // a recording's cloud holds every frame's points
  e.writeAt(source(), dir_ / "c.ply");
  const auto ply = testing::readPly(dir_ / "c.ply");
  ASSERT_EQ(ply.points.size(), 2u);
  EXPECT_FLOAT_EQ(float(ply.points[1].at("z")), -1.4f);
  EXPECT_FLOAT_EQ(float(ply.points[1].at("scalar_disparity")), 3.0f);
  e.writeAt(source(OutputFrame::kRosZUp), dir_ / "c.pcd");
  const auto pcd = testing::readPcd(dir_ / "c.pcd");
  ASSERT_EQ(pcd.points.size(), 2u);
  EXPECT_FLOAT_EQ(float(pcd.points[1].at("x")), -1.4f);  // x = Z
  EXPECT_FLOAT_EQ(float(pcd.points[1].at("z")), 0.02f);  // z = Y, the height
  // A recording's points (the CLI's) replace the frame's own.
  FloorPoints all;
  appendFloorPoints(&all, result_.samples, 4);
  appendFloorPoints(&all, result_.samples, 5);
  FloorExportSource s = source();
  s.points = &all;
  e.writeAt(s, dir_ / "all.ply");
  EXPECT_EQ(testing::readPly(dir_ / "all.ply").points.size(), 4u);
  EXPECT_EQ(e.pathProblem("c.txt"), "the floor points PLY/PCD is written as .ply or .pcd (chosen by the name's extension)");
  EXPECT_EQ(e.pathProblem("C.PCD"), "");
  EXPECT_THROW(e.writeAt(source(), dir_ / "c.txt"), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "c.txt"));
}

TEST_F(FloorFileExports, RasterIsAPngWithItsYamlBeside) {
  const auto& e = exportSpec(floorExports(), "raster");
  EXPECT_EQ(e.companionPaths("out/map.png"), (std::vector<fs::path>{"out/map.yaml"}));
  const auto outputs = e.outputs("out/map.png");
  ASSERT_EQ(outputs.size(), 2u);
  EXPECT_EQ(outputs[1].option, "--raster's YAML");
  EXPECT_EQ(outputs[1].path, "out/map.yaml");
  e.writeAt(source(), dir_ / "map.png");
  const cv::Mat png = cv::imread((dir_ / "map.png").string(), cv::IMREAD_UNCHANGED);
  const HeightRaster want = heightRaster(*result_.grid, OutputFrame::kFslab);
  EXPECT_EQ(cv::norm(png, want.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(readFile(dir_ / "map.yaml"), heightRasterYaml(want, "map.png"));
  EXPECT_EQ(testing::namesIn(dir_), (std::set<std::string>{"map.png", "map.yaml"}));
  // Without a grid: the PNG's path is named, and neither file is written.
  FloorResult no_grid = result_;
  no_grid.grid.reset();
  try {
    e.writeAt(FloorExportSource{no_grid, params_, heights_}, dir_ / "none.png");
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), (dir_ / "none.png").string() + ": no world-grid height map was computed");
  }
  EXPECT_EQ(testing::namesIn(dir_), (std::set<std::string>{"map.png", "map.yaml"}));
}

TEST_F(FloorFileExports, RasterIsWrittenWholeOrNotAtAll) {
  const auto& e = exportSpec(floorExports(), "raster");
  // The YAML's place is taken by a folder: refused before the PNG is written.
  fs::create_directories(dir_ / "taken.yaml");
  try {
    e.writeAt(source(), dir_ / "taken.png");
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("YAML " + (dir_ / "taken.yaml").string() + ": is a folder", 0), 0u)
        << error.what();
  }
  EXPECT_EQ(testing::namesIn(dir_), (std::set<std::string>{"taken.yaml"}));
  // In a run's OutputSet: staged with the heights, then a later output fails; the set
  // is dropped uncommitted and leaves neither the PNG nor the YAML, nor a temporary.
  {
    std::vector<OutputSet::Output> declared{{"--out", dir_ / "h.csv"}};
    for (const auto& o : e.outputs(dir_ / "map.png")) declared.push_back(o);
    declared.push_back({"--report", dir_ / "r.json"});
    OutputSet set(declared, {});
    exportSpec(floorExports(), "heights").stage(set, source());
    e.stage(set, source());
    EXPECT_GT(testing::namesIn(dir_).size(), 3u);  // the staged temporaries
    EXPECT_THROW(set.write("--report", [](const fs::path&) { throw InputError("report failed"); }), InputError);
  }
  EXPECT_EQ(testing::namesIn(dir_), (std::set<std::string>{"taken.yaml"}));
  // The same, committed: both files, the YAML naming the PNG's final name.
  {
    std::vector<OutputSet::Output> declared = e.outputs(dir_ / "map.png");
    OutputSet set(declared, {});
    e.stage(set, source());
    set.commit();
  }
  EXPECT_EQ(testing::namesIn(dir_), (std::set<std::string>{"map.png", "map.yaml", "taken.yaml"}));
  EXPECT_NE(readFile(dir_ / "map.yaml").find("\nimage: \"map.png\"\n"), std::string::npos);
}

}  // namespace
}  // namespace fslab
