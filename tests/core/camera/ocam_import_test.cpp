// readOcamCalibTxt against the sample file's own numbers (PROVENANCE.md) and bad files.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/camera/ocam_import.h"
#include "core/util/error.h"
#include "tests/core/camera/test_models.h"

namespace fslab {
namespace {

TEST(OcamImport, ReadsSampleFile) {
  Eigen::Vector2i size;
  const CameraModel m = readOcamCalibTxt(testing::ocamSamplePath(), &size);
  EXPECT_EQ(m.type, ModelType::kOcam);
  EXPECT_EQ(size, Eigen::Vector2i(1024, 768));
  ASSERT_EQ(m.pol.size(), 5u);
  EXPECT_DOUBLE_EQ(m.pol[0], -5.517655e+002);
  EXPECT_DOUBLE_EQ(m.pol[4], 1.235631e-009);
  ASSERT_EQ(m.invpol.size(), 8u);
  EXPECT_DOUBLE_EQ(m.invpol[0], 730.949123);
  EXPECT_DOUBLE_EQ(m.invpol[7], -42.961956);
  EXPECT_DOUBLE_EQ(m.cx, 505.480427);  // OCam's yc, the column
  EXPECT_DOUBLE_EQ(m.cy, 381.777786);  // OCam's xc, the row
  EXPECT_EQ(m.c, 1.0);
  EXPECT_EQ(m.d, 0.0);
  EXPECT_EQ(m.e, 0.0);
  EXPECT_EQ(m.fx, 1.0);
  EXPECT_NO_THROW(m.validate());
  // No FOV in the file: the largest angle any pixel sees, here at the corner farthest
  // from the centre, (column 1023, row 767).
  Eigen::Vector3d corner;
  ASSERT_TRUE(m.unproject(Eigen::Vector2d(1023, 767), &corner));
  EXPECT_NEAR(m.max_fov_deg / 2, std::acos(corner.z()) * 180 / M_PI, 1e-6);
  EXPECT_GT(m.max_fov_deg, 150.0);
  for (double u : {0.0, 1023.0}) {
    for (double v : {0.0, 767.0}) {
      Eigen::Vector3d ray;
      EXPECT_TRUE(m.unproject(Eigen::Vector2d(u, v), &ray)) << u << " " << v;
    }
  }
}

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

void expectBadFile(const std::string& text, const std::string& message) {
  const auto path = writeTemp("bad_calib.txt", text);
  try {
    readOcamCalibTxt(path);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(path.string() + ": "));
    EXPECT_THAT(e.what(), ::testing::HasSubstr(message));
  }
}

TEST(OcamImport, RejectsBadFiles) {
  expectBadFile("#pol\n5 -551 0 0.0008\n", "missing pol");
  expectBadFile("3 -551 0 x\n", "pol: not a finite number: 'x'");
  expectBadFile("2.5 -551 0\n", "pol: bad length");
  expectBadFile("2 -551 0\n2 1 2\n381 505\n1 0 0\n", "missing image height");
  expectBadFile("2 -551 0\n2 1 2\n381 505\n1 0 0\n768 1024 7\n", "unexpected text");
  expectBadFile("2 551 0\n2 1 2\n381 505\n1 0 0\n768 1024\n", "pol[0]: must be < 0");
  expectBadFile("2 -551 0\n2 1 2\n381 505\n1 0 0\n0 1024\n", "image size");
  // Sizes beyond the limits (core/util/limits.h): before, 1e20 gave a rig whose
  // image_size was -2147483648.
  expectBadFile("2 -551 0\n2 1 2\n381 505\n1 0 0\n1e20 1024\n",
                "image size: 1024x1e+20 px: more than the limit of 32768 px a side");
  expectBadFile("2 -551 0\n2 1 2\n381 505\n1 0 0\n30000 30000\n",
                "image size: 30000x30000 px = 900000000 pixels, more than the limit of 100000000");
  try {
    readOcamCalibTxt("/nonexistent/calib.txt");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent/calib.txt: cannot open"));
  }
}

}  // namespace
}  // namespace fslab
