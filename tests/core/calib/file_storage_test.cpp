// YAML read by yaml-cpp into FileStorage's JSON form (core/calib/file_storage.h): the tree
// FileStorage then holds is the one OpenCV's own YAML parser builds from the same text,
// node by node (types, keys, integers, strings, reals bit for bit), for the files OpenCV
// writes and the shapes users write by hand; what OpenCV's parser hangs on or reads wrong
// is an InputError naming the file and line, or the right number.
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/calib/file_storage.h"
#include "core/calib/interop.h"
#include "core/calib/point_files.h"
#include "core/util/atomic_file.h"
#include "tests/support/input_error.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;

fs::path tmpDir() {
  const fs::path d = fs::path(FSLAB_BINARY_DIR) / "tmp" / "file_storage_test";
  fs::create_directories(d);
  return d;
}

void expectSameTree(const cv::FileNode& ours, const cv::FileNode& opencv, const std::string& at) {
  ASSERT_EQ(ours.type(), opencv.type()) << at;
  if (opencv.isMap()) {
    ASSERT_EQ(ours.keys(), opencv.keys()) << at;
    for (const std::string& key : opencv.keys()) expectSameTree(ours[key], opencv[key], at + "." + key);
  } else if (opencv.isSeq()) {
    ASSERT_EQ(ours.size(), opencv.size()) << at;
    for (size_t i = 0; i < opencv.size(); ++i) {
      expectSameTree(ours[static_cast<int>(i)], opencv[static_cast<int>(i)], at + "[" + std::to_string(i) + "]");
    }
  } else if (opencv.isInt()) {
    EXPECT_EQ(static_cast<int>(ours), static_cast<int>(opencv)) << at;
  } else if (opencv.isReal()) {
    const double a = ours, b = opencv;
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << at << ": " << a << " vs " << b;
  } else if (opencv.isString()) {
    EXPECT_EQ(static_cast<std::string>(ours), static_cast<std::string>(opencv)) << at;
  }
}

// The tree of `text` through openStorage (yaml-cpp) against OpenCV's YAML parser.
void expectAsOpenCvReadsIt(const std::string& name, const std::string& text) {
  const fs::path p = tmpDir() / name;
  writeFileAtomic(p, text);
  const cv::FileStorage ours = openStorage(p);
  const cv::FileStorage opencv(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  ASSERT_TRUE(opencv.isOpened()) << name;
  expectSameTree(ours.root(), opencv.root(), name);
}

TEST(FileStorage, FilesOpenCvWritesReadAsOpenCvReadsThem) {
  // Numbers whose printing and parsing are easy to get wrong: -0, subnormals, the extremes,
  // 17-digit mantissas, integers beyond 32 bits written as reals.
  const std::vector<double> values = {0.1, 1.0 / 3.0, -0.0, 4.9406564584124654e-324, 2.2250738585072009e-308,
                                      1.7976931348623157e308, -123456789.12345679, 1e-7, 3.0, -2147483648.0,
                                      4294967296.5, 6.02214076e23, 537.51831054687500, -1e-300};
  std::vector<std::vector<Eigen::Vector2d>> views(2);
  for (size_t i = 0; i + 1 < values.size(); ++i) views[i % 2].emplace_back(values[i], values[i + 1]);
  const fs::path points = tmpDir() / "points.yaml";
  writeImagePointFile(points, views);
  expectAsOpenCvReadsIt("points-copy.yaml", readFile(points));
  EXPECT_EQ(readImagePointFile(points), views);

  // A stereo rig in OpenCV's fisheye form (opencv-matrix nodes, a string) and mono mei.
  Rig rig;
  for (int c = 0; c < 2; ++c) {
    RigCamera cam;
    cam.name = c == 0 ? "left" : "right";
    cam.width = 1280, cam.height = 800;
    cam.model.type = ModelType::kKannalaBrandt;
    cam.model.fx = 561.25 + c, cam.model.fy = 561.5, cam.model.cx = 639.4, cam.model.cy = 401.3;
    cam.model.coeffs = {-0.0321, 0.00512, -0.00127, 1.7e-5};
    cam.pose = Pose();
    if (c == 1) cam.pose->position = Eigen::Vector3d(0.12, -0.0003, 0.0011);
    rig.cameras.push_back(cam);
  }
  const fs::path stereo = tmpDir() / "stereo.yaml";
  writeCalibrationFile(stereo, rig, CalibFileFormat::kOpenCv);
  expectAsOpenCvReadsIt("stereo-copy.yaml", readFile(stereo));
  rig.cameras.pop_back();
  rig.cameras[0].model.type = ModelType::kMei;
  rig.cameras[0].model.xi = 1.2;
  const fs::path mei = tmpDir() / "mei.yaml";
  writeCalibrationFile(mei, rig, CalibFileFormat::kOpenCv);
  expectAsOpenCvReadsIt("mei-copy.yaml", readFile(mei));
}

TEST(FileStorage, HandWrittenShapesReadAsOpenCvReadsThem) {
  // OpenCV's calibration sample (samples/cpp/calibration.cpp) writes these keys.
  expectAsOpenCvReadsIt("sample.yaml",
                        "%YAML:1.0\n---\ncalibration_time: \"Thu 17 Dec 2026 10:12:01 UTC\"\nnr_of_frames: 25\n"
                        "image_width: 1280\nimage_height: 800\nboard_width: 9\nboard_height: 6\n"
                        "square_size: 2.4399999529123306e-02\nflags: 0\nfisheye_model: 1\n"
                        "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                        "   data: [ 5.6125e+02, 0., 6.394e+02, 0., 5.615e+02,\n       4.013e+02, 0., 0., 1. ]\n"
                        "distortion_coefficients: !!opencv-matrix\n   rows: 4\n   cols: 1\n   dt: d\n"
                        "   data: [ -3.21e-02, 5.12e-03, -1.27e-03, 1.7e-05 ]\n"
                        "avg_reprojection_error: 3.1415926535897931e-01\n");
  // Comments, block and flow collections, quoted and plain texts, OpenCV's special reals,
  // hex and octal integers, signs, a YAML 1.x header in YAML's own spelling, a BOM.
  expectAsOpenCvReadsIt("shapes.yaml",
                        "%YAML 1.0\n# a comment\n---\nname: left camera\nnumber: 5 # trailing\nquoted: 'it''s'\n"
                        "dq: \"a \\\"b\\\" c\"\nint_hex: 0x1F\nint_octal: 017\nplus: +1.5\nminus: -.5\n"
                        "point: .5\ninf: .Inf\nneg_inf: -.Inf\nexp: 1e-3\nbig_exp: 1.5E+300\n"
                        "nested:\n   - [1, 2.5, three]\n   - { a: 1, b: [ ] }\n   -\n      deep: { x: -0. }\n"
                        "empty_map: {}\n");
  expectAsOpenCvReadsIt("bom.yaml", "\xEF\xBB\xBF%YAML:1.0\n---\na: 1\n");
  // Where yaml-cpp keeps to YAML and OpenCV's parser does not: a comment after a text.
  const fs::path comment = tmpDir() / "comment.yaml";
  writeFileAtomic(comment, "%YAML:1.0\n---\nname: left camera # the first\n");
  EXPECT_EQ(static_cast<std::string>(openStorage(comment)["name"]), "left camera");
}

TEST(FileStorage, WhatOpenCvsParserGetsWrongIsMended) {
  // OpenCV 4.6's YAML parser loops forever on these 22 bytes (docs/fuzzing.md, row 11).
  const fs::path hang = tmpDir() / "hang.yaml";
  writeFileAtomic(hang, "%YAML:1.0\n---t:,\n2, -\n");
  EXPECT_EQ(fslab::testing::errorOf([&] { openStorage(hang); }),
            hang.string() + ": cannot be parsed: line 2, column 1: the top level is not a map");
  // FileStorage keeps integers in 32 bits: 10000000000 would read as 1410065408.
  const fs::path big = tmpDir() / "big.yaml";
  writeFileAtomic(big, "%YAML:1.0\n---\nimage_0: [10000000000, -2147483649, 2147483647, 0x100000000]\n");
  const cv::FileStorage f = openStorage(big);
  EXPECT_EQ(static_cast<double>(f["image_0"][0]), 1e10);
  EXPECT_EQ(static_cast<double>(f["image_0"][1]), -2147483649.0);
  EXPECT_TRUE(f["image_0"][2].isInt());
  EXPECT_EQ(static_cast<int>(f["image_0"][2]), 2147483647);
  EXPECT_EQ(static_cast<double>(f["image_0"][3]), 4294967296.0);
}

TEST(FileStorage, YamlErrorsNameTheFileAndLine) {
  auto errorOpening = [](const std::string& name, const std::string& text, StorageSyntax syntax) {
    const fs::path p = tmpDir() / name;
    writeFileAtomic(p, text);
    return std::make_pair(p.string(), fslab::testing::errorOf([&] { openStorage(p, syntax); }));
  };
  const auto by_content = StorageSyntax::kByContent;
  auto [p, e] = errorOpening("alias.yaml", "%YAML:1.0\n---\na: &x [1, 2]\nb: *x\n", by_content);
  EXPECT_EQ(e, p + ": cannot be parsed: line 4, column 4: an alias (*name): OpenCV's YAML has none");
  std::tie(p, e) = errorOpening("version.yaml", "%YAML:2.0\n---\na: 1\n", by_content);
  EXPECT_EQ(e, p + ": cannot be parsed: line 1: unsupported YAML version (OpenCV reads 1.x)");
  std::tie(p, e) = errorOpening("unclosed.yaml", "%YAML:1.0\n---\na: [1, 2\n", by_content);
  EXPECT_EQ(e.rfind(p + ": cannot be parsed: line 4, column 1: ", 0), 0u) << e;
  std::tie(p, e) = errorOpening("complex-key.yaml", "a: 1\n? [1, 2]\n: 3\n", StorageSyntax::kYaml);
  EXPECT_EQ(e, p + ": cannot be parsed: line 2, column 3: a key that is not a text (complex keys are not supported)");
  std::tie(p, e) = errorOpening("empty-key.yaml", "a: 1\n: 3\n", StorageSyntax::kYaml);
  EXPECT_EQ(e, p + ": cannot be parsed: line 2, column 1: an empty key");
  std::tie(p, e) = errorOpening("control.yaml", "a: \"x\\x01\"\n", StorageSyntax::kYaml);
  EXPECT_EQ(e, p + ": cannot be parsed: line 1, column 4: a control character (byte 1) in a text");
  std::tie(p, e) = errorOpening("nothing.yaml", "# only a comment\n", StorageSyntax::kYaml);
  EXPECT_EQ(e, p + ": cannot be parsed: no YAML document");
  std::tie(p, e) = errorOpening("scalar.yaml", "just text\n", StorageSyntax::kYaml);
  EXPECT_EQ(e, p + ": cannot be parsed: line 1, column 1: the top level is not a map");
  std::string deep = "a: ";
  deep += std::string(300, '[') + std::string(300, ']');
  std::tie(p, e) = errorOpening("deep.yaml", deep + "\n", StorageSyntax::kYaml);
  EXPECT_EQ(e, p + ": cannot be parsed: line 1, column 259: nested deeper than 256 levels");
  // Without the header, a file is not YAML to FileStorage (nor to the readers of OpenCV
  // files); the Kalibr reader asks for YAML.
  std::tie(p, e) = errorOpening("headless.yaml", "a: 1\n", by_content);
  EXPECT_EQ(e.rfind(p + ": cannot be parsed: ", 0), 0u) << e;
  std::tie(p, e) = errorOpening("headless-kalibr.yaml", "a: 1\n", StorageSyntax::kYaml);
  EXPECT_EQ(e, "");
}

}  // namespace
}  // namespace fslab
