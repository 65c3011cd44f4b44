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
#include "core/util/atomic_file.h"
#include "core/util/error.h"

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
  // The CLI refuses these with --recording (its message lists them in this order).
  std::string single;
  for (const auto& e : floorExports())
    if (e.single_frame) single += (single.empty() ? "" : "/") + e.cli_flag;
  EXPECT_EQ(single, "--grid-out/--rectified-left/--rectified-right/--disparity");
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

}  // namespace
}  // namespace fslab
