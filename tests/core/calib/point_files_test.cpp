// Corner files (OpenCV FileStorage, image_0 ... image_N): a view of OpenCV's fisheye test
// file read back, and the files OpenCV's FileStorage throws or crashes on refused with an
// InputError naming the file (docs/fuzzing.md, "Findings").
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/calib/point_files.h"
#include "core/util/atomic_file.h"
#include "tests/support/input_error.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;

fs::path tmpDir() {
  const fs::path d = fs::path(FSLAB_BINARY_DIR) / "tmp" / "point_files_test";
  fs::create_directories(d);
  return d;
}

std::pair<std::string, std::string> errorReading(const std::string& name, const std::string& text) {
  const fs::path p = tmpDir() / name;
  writeFileAtomic(p, text);
  return {p.string(), fslab::testing::errorOf([&] { readImagePointFile(p); })};
}

TEST(PointFiles, ReadsOpenCvFisheyeCorners) {
  const auto views = readImagePointFile(std::string(FSLAB_TEST_DATA_DIR) +
                                        "/calib/opencv_fisheye_calib3_stereo_from_JY/left.xml");
  ASSERT_EQ(views.size(), 34u);
  ASSERT_EQ(views[0].size(), 48u);  // a flat sequence of x y, as OpenCV's test writes it
  EXPECT_EQ(views[0][0].x(), 5.3751831054687500e+02);
  EXPECT_EQ(views[0][0].y(), 3.7858633422851562e+02);
}

TEST(PointFiles, OpenCvMatrixSizesAreCheckedBeforeAllocating) {
  auto matrix = [](const std::string& rows, const std::string& data) {
    return "%YAML:1.0\n---\nimage_0: !!opencv-matrix\n   rows: " + rows + "\n   cols: 1\n   dt: \"2d\"\n   data: " +
           data + "\n";
  };
  auto [p, e] = errorReading("huge.yaml", matrix("2000000000", "[1.5, 2.5, 3.5, 4.5, 5.5, 6.5]"));
  EXPECT_EQ(e, p + ": image_0: opencv-matrix of 2000000000 x 1 x 2 = 4000000000 values, more than the limit of "
                   "16777216");
  std::tie(p, e) = errorReading("short.yaml", matrix("3", "[1.5, 2.5, 3.5, 4.5]"));
  EXPECT_EQ(e, p + ": image_0: opencv-matrix of 3 x 1 x 2 needs 6 data, has 4");
  std::tie(p, e) = errorReading("negative.yaml", matrix("-3", "[1.5, 2.5]"));
  EXPECT_EQ(e, p + ": image_0: opencv-matrix of -3 x 1 x 2 (dt '2d'): rows, cols must be >= 0, channels 1..512");
  std::tie(p, e) = errorReading("good.yaml", matrix("3", "[1.5, 2.5, 3.5, 4.5, 5.5, 6.5]"));
  EXPECT_EQ(e, "");
  const auto views = readImagePointFile(p);
  ASSERT_EQ(views.size(), 1u);
  ASSERT_EQ(views[0].size(), 3u);
  EXPECT_EQ(views[0][2].x(), 5.5);
  EXPECT_EQ(views[0][2].y(), 6.5);
}

TEST(PointFiles, FilesFileStorageCannotParseNameTheFile) {
  auto [p, e] = errorReading("seq.yaml", "%YAML:1.0\n---\n- [1.5, 2.5]\n");
  EXPECT_EQ(e, p + ": cannot be parsed: line 3, column 1: the top level is a sequence, not a map");
  // A mangled XML header: OpenCV 4.6 dereferences NULL on it, so it never reaches FileStorage.
  std::tie(p, e) = errorReading("nul.xml", "<?xml version=" + std::string(3, '\0') + "\"1.0\"?>\n<opencv_storage>\n");
  EXPECT_EQ(e, p + ": holds a NUL byte (byte 14): not a YAML, XML or JSON text file");
  std::tie(p, e) = errorReading("unclosed.yaml", "%YAML:1.0\n---\nimage_0: [1.5, 2.5\n");
  EXPECT_EQ(e.rfind(p + ": cannot be parsed", 0), 0u) << e;
  std::tie(p, e) = errorReading("words.yaml", "%YAML:1.0\n---\nimage_0: [one, two]\n");
  EXPECT_EQ(e, p + ": image_0: not a number or a sequence");
}

}  // namespace
}  // namespace fslab
