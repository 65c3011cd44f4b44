// POSES.csv (core/io/poses.h): a round trip to 1e-9, rows in any order, a quaternion near
// unit length normalised, and every refusal named by file, line and column.
#include "core/io/poses.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/support/files.h"
#include "tests/support/input_error.h"

namespace fslab {
namespace {

using testing::errorOf;

std::filesystem::path writePoses(const std::string& name, const std::string& text) {
  static const std::filesystem::path dir = testing::freshTempDir("poses-test");
  const std::filesystem::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

TEST(Poses, RoundTripsInIndexOrder) {
  PoseTrack t;
  t[7] = Pose{Eigen::Vector3d(0.1, 0.62, -1.5), Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()))};
  t[2] = Pose{Eigen::Vector3d(-3.25, 0.6, 2), Eigen::Quaterniond(0, 1, 0, 0)};
  const std::string text = posesCsv(t);
  EXPECT_EQ(text.substr(0, text.find('\n')), "index,px,py,pz,qw,qx,qy,qz");
  EXPECT_EQ(text.substr(text.find('\n') + 1, 2), "2,");  // index order
  const PoseTrack back = readPoses(writePoses("round.csv", text));
  ASSERT_EQ(back.size(), 2u);
  for (const auto& [i, p] : t) {
    EXPECT_LT((back.at(i).position - p.position).norm(), 1e-9);
    EXPECT_LT(back.at(i).orientation.angularDistance(p.orientation), 1e-8);
  }
}

TEST(Poses, NearUnitQuaternionsAreNormalisedOthersRefused) {
  const PoseTrack t = readPoses(writePoses("near.csv", "index,px,py,pz,qw,qx,qy,qz\r\n3,0,0,0,1.0004,0,0,0\r\n1,1,2,3,0,0,0.7071,0.7071\n"));
  EXPECT_DOUBLE_EQ(t.at(3).orientation.w(), 1.0);
  EXPECT_NEAR(t.at(1).orientation.norm(), 1.0, 1e-15);
  const auto p = writePoses("far.csv", "index,px,py,pz,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,0.99,0,0,0\n");
  EXPECT_EQ(errorOf([&] { readPoses(p); }),
            p.string() + ": line 3: the quaternion's norm is 0.99, not 1 (within 0.001)");
}

TEST(Poses, BadFilesAreNamed) {
  auto err = [](const std::string& name, const std::string& text) {
    const auto p = writePoses(name, text);
    return errorOf([&] { readPoses(p); }).substr(p.string().size());
  };
  EXPECT_EQ(err("header.csv", "index,x,y,z,qw,qx,qy,qz\n"),
            ": line 1: expected header 'index,px,py,pz,qw,qx,qy,qz', got 'index,x,y,z,qw,qx,qy,qz'");
  EXPECT_EQ(err("empty.csv", ""), ": empty (no header 'index,px,py,pz,qw,qx,qy,qz')");
  const std::string h = "index,px,py,pz,qw,qx,qy,qz\n";
  EXPECT_EQ(err("fields.csv", h + "0,0,0,0,1,0,0\n"), ": line 2: expected 8 fields, got 7");
  EXPECT_EQ(err("index.csv", h + "a,0,0,0,1,0,0,0\n"), ": line 2: index: not an integer: 'a'");
  EXPECT_EQ(err("negative.csv", h + "-1,0,0,0,1,0,0,0\n").substr(0, 30), ": line 2: index: -1 is not in ");
  EXPECT_EQ(err("twice.csv", h + "4,0,0,0,1,0,0,0\n\n4,0,0,0,1,0,0,0\n"),
            ": line 4: index: 4 appears twice (also line 2)");
  EXPECT_EQ(err("nan.csv", h + "0,0,nan,0,1,0,0,0\n"), ": line 2: py: not finite: 'nan'");
  EXPECT_EQ(err("inf.csv", h + "0,0,0,0,1,0,0,inf\n"), ": line 2: qz: not finite: 'inf'");
  EXPECT_EQ(err("text.csv", h + "0,0,0,1.5m,1,0,0,0\n"), ": line 2: pz: not a number: '1.5m'");
  EXPECT_EQ(err("blank.csv", h + "0,,0,0,1,0,0,0\n"), ": line 2: px: not a number: ''");
}

}  // namespace
}  // namespace fslab
