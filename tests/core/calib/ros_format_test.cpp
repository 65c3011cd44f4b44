// ROS camera_info import and export (core/calib/ros_format.h), on the ROS fisheye
// calibrator's own left.yaml / right.yaml (tests/data/calib/ros_image_pipeline_pr439_fisheye_stereo,
// PROVENANCE.md there): the numbers as the files hold them, the plumb_bob warning, the
// pair's relation against ROS's definition of R and P, projection against OpenCV's
// cv::fisheye on the files' K and D, round trips, and files that are almost right.
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "core/calib/interop.h"
#include "core/util/atomic_file.h"
#include "tests/core/calib/projection_checks.h"
#include "tests/support/input_error.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;
using testing::errorOf;
using testing::spreadOfDirections;
using testing::worstPixelDistance;

const fs::path kRos = fs::path(FSLAB_TEST_DATA_DIR) / "calib" / "ros_image_pipeline_pr439_fisheye_stereo";
const fs::path kLeft = kRos / "left.yaml", kRight = kRos / "right.yaml";

fs::path tmpDir() { return testing::testDir("ros_format_test"); }

// left.yaml with `from` replaced by `to` (a regex), written as `name`.
fs::path variant(const fs::path& source, const std::string& from, const std::string& to, const std::string& name) {
  const std::string text = readFile(source);
  const std::string changed = std::regex_replace(text, std::regex(from), to);
  EXPECT_NE(changed, text) << from;
  const fs::path p = tmpDir() / name;
  writeFileAtomic(p, changed);
  return p;
}

// cv::fisheye's projection with a file's K and D, OpenCV's implementation.
bool fisheyeProject(const std::vector<double>& K, const std::vector<double>& D, const Eigen::Vector3d& d,
                    Eigen::Vector2d* px) {
  std::vector<cv::Point3d> in = {{d.x(), d.y(), d.z()}};
  std::vector<cv::Point2d> out;
  const cv::Matx33d Km(K[0], K[1], K[2], K[3], K[4], K[5], K[6], K[7], K[8]);
  cv::fisheye::projectPoints(in, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), Km, cv::Vec4d(D[0], D[1], D[2], D[3]));
  *px = Eigen::Vector2d(out[0].x, out[0].y);
  return true;
}

TEST(RosFormat, ReadsTheRosFisheyeCalibratorsFilesWithAWarning) {
  EXPECT_EQ(detectInputFormat(kLeft), CalibFileFormat::kRos);
  std::vector<Warning> warnings;
  const Rig rig = readCalibrationFile(kLeft, CalibFileFormat::kRos, &warnings);
  ASSERT_EQ(rig.cameras.size(), 1u);
  const CameraModel& m = rig.cameras[0].model;
  // The file's own numbers (PROVENANCE.md, "Reference values").
  EXPECT_EQ(m.type, ModelType::kKannalaBrandt);
  EXPECT_EQ(m.fx, 290.738946);
  EXPECT_EQ(m.fy, 290.825658);
  EXPECT_EQ(m.cx, 399.936425);
  EXPECT_EQ(m.cy, 273.618354);
  EXPECT_EQ(m.coeffs, (std::vector<double>{-0.054041, 0.008165, -0.007240, 0.001573}));
  EXPECT_EQ(rig.cameras[0].width, 800);
  EXPECT_EQ(rig.cameras[0].height, 503);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].code, "ros_plumb_bob_fisheye");
  EXPECT_NE(warnings[0].message.find(kLeft.string()), std::string::npos);
  EXPECT_NE(warnings[0].message.find("read as equidistant"), std::string::npos);
  // Against OpenCV's cv::fisheye with the file's K and D, over the field of view in front
  // of the camera (cv::fisheye::projectPoints divides by z: nothing at 90 degrees or past).
  const std::vector<double> K = {290.738946, 0, 399.936425, 0, 290.825658, 273.618354, 0, 0, 1};
  const double worst = worstPixelDistance(
      m, [&](const Eigen::Vector3d& d, Eigen::Vector2d* p) { return fisheyeProject(K, m.coeffs, d, p); },
      spreadOfDirections(m, 0.98, 89.0 * M_PI / 180.0));
  EXPECT_LT(worst, 1e-6);
  RecordProperty("worst_vs_cv_fisheye_px", testing::pixelText(worst));
}

TEST(RosFormat, APairIsARigWithTheRelationOfItsRAndP) {
  std::vector<Warning> warnings;
  const Rig rig = readCalibrationFiles({kLeft, kRight}, CalibFileFormat::kRos, &warnings);
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_EQ(warnings.size(), 2u);  // one for each file
  EXPECT_EQ(rig.cameras[0].name, "left");
  EXPECT_EQ(rig.cameras[1].name, "right");
  EXPECT_EQ(rig.cameras[1].model.fx, 290.519306);
  // Baseline: -P_r[0][3] / P_r[0][0] = 11.405056 / 97.442957, the right camera toward +x.
  const Eigen::Vector3d c = rig.cameras[1].pose->position;
  EXPECT_NEAR(c.norm(), 11.405056 / 97.442957, 1e-15);
  EXPECT_GT(c.x(), 0.117);
  // ROS's definition: a point X (left camera frame) projects into the right rectified
  // image at P_r [R_l X; 1]; through the rig it is K'(R_r X_right).
  const Eigen::Matrix3d Rl = (Eigen::Matrix3d() << 0.999739, -0.021387, 0.008082, 0.021381, 0.999771, 0.000887,
                              -0.008099, -0.000714, 0.999967).finished();
  const Eigen::Matrix3d Rr = (Eigen::Matrix3d() << 0.999917, -0.001657, 0.012751, 0.001667, 0.999998, -0.000790,
                              -0.012750, 0.000811, 0.999918).finished();
  Eigen::Matrix<double, 3, 4> Pr;
  Pr << 97.442957, 0, -65.870115, -11.405056, 0, 97.442957, 214.134311, 0, 0, 0, 1, 0;
  const Eigen::Matrix3d Kp = Pr.leftCols<3>();
  const Eigen::Matrix3d world_from_right = rig.cameras[1].pose->orientation.toRotationMatrix();
  double worst = 0.0;
  for (const Eigen::Vector3d& X : {Eigen::Vector3d(0.3, -0.2, 2.0), Eigen::Vector3d(-1.0, 0.5, 1.5),
                                  Eigen::Vector3d(0.05, 0.9, 4.0), Eigen::Vector3d(2.0, 2.0, 3.0)}) {
    const Eigen::Vector3d ros = Pr * (Rl * X).homogeneous();
    const Eigen::Vector3d X_right = world_from_right.transpose() * (X - c);
    const Eigen::Vector3d ours = Kp * (Rr * X_right);
    worst = std::max(worst, (ros.hnormalized() - ours.hnormalized()).norm());
  }
  // R's six printed decimals make it orthonormal to ~1e-6 only.
  EXPECT_LT(worst, 1e-3);
  RecordProperty("worst_rectified_px", testing::pixelText(worst));
}

Rig modelRig(ModelType type) {
  RigCamera cam;
  cam.name = "front cam";
  cam.width = 1280, cam.height = 800;
  cam.model.type = type;
  cam.model.fx = 561.2, cam.model.fy = 562.8, cam.model.cx = 621.3, cam.model.cy = 380.6;
  if (type == ModelType::kKannalaBrandt) cam.model.coeffs = {-0.0123, 0.0045, -0.0011, 0.00023};
  if (type == ModelType::kMei) cam.model.coeffs = {-0.31, 0.09, 0.0012, -0.0007};
  setFovFromImage(&cam.model, cam.width, cam.height);
  cam.pose = Pose();
  Rig rig;
  rig.cameras.push_back(cam);
  return rig;
}

TEST(RosFormat, RoundTripsProjectTheSame) {
  for (ModelType t : {ModelType::kKannalaBrandt, ModelType::kEquidistant, ModelType::kMei}) {
    SCOPED_TRACE(std::string(modelTypeName(t)));
    const Rig rig = modelRig(t);
    const fs::path p = tmpDir() / ("round_trip_" + std::string(modelTypeName(t)) + ".yaml");
    writeCalibrationFile(p, rig, CalibFileFormat::kRos);
    EXPECT_EQ(detectInputFormat(p), CalibFileFormat::kRos);
    std::vector<Warning> warnings;
    const Rig back = readCalibrationFile(p, CalibFileFormat::kRos, &warnings);
    EXPECT_TRUE(warnings.empty());
    const CameraModel& m = back.cameras[0].model;
    EXPECT_EQ(m.type, t == ModelType::kEquidistant ? ModelType::kKannalaBrandt : t);
    EXPECT_EQ(m.fx, rig.cameras[0].model.fx);
    EXPECT_EQ(m.cy, rig.cameras[0].model.cy);
    EXPECT_EQ(readFile(p).find("distortion_model: ") != std::string::npos, true);
    const double worst = worstPixelDistance(rig.cameras[0].model, m, spreadOfDirections(rig.cameras[0].model));
    EXPECT_LT(worst, 1e-9);
  }
  // The camera name is quoted where YAML needs it and read by the fields, not the name.
  EXPECT_NE(readFile(tmpDir() / "round_trip_mei.yaml").find("camera_name: \"front cam\""), std::string::npos);
}

TEST(RosFormat, ModelsWithoutAFormAreRefused) {
  Rig rig = modelRig(ModelType::kMei);
  rig.cameras[0].model.xi = 0.8;
  const std::string e = errorOf([&] { writeCalibrationFile(tmpDir() / "x.yaml", rig, CalibFileFormat::kRos); });
  EXPECT_NE(e.find("mei has no ROS camera_info form"), std::string::npos) << e;
  Rig ds = modelRig(ModelType::kDoubleSphere);
  ds.cameras[0].model.xi = -0.2, ds.cameras[0].model.alpha = 0.6;
  EXPECT_NE(errorOf([&] { writeCalibrationFile(tmpDir() / "x.yaml", ds, CalibFileFormat::kRos); })
                .find("double_sphere has no ROS"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(tmpDir() / "x.yaml"));
}

TEST(RosFormat, AlmostRightFilesNameTheFileAndKey) {
  struct Case {
    std::string from, to, name, message;
  };
  const std::vector<Case> cases = {
      {"plumb_bob", "rational_polynomial", "rational.yaml", "distortion_model: 'rational_polynomial' is not read"},
      {"cols: 4\n  data: \\[-0.054041, 0.008165, -0.007240, 0.001573\\]", "cols: 5\n  data: [-0.05, 0.008, 0.001, 0.001, 0.02]",
       "k3.yaml", "plumb_bob with k3 = 0.02"},
      {"cols: 4\n  data: \\[-0.054041, 0.008165, -0.007240, 0.001573\\]", "cols: 5\n  data: [-0.05, 0.008, 0.001]",
       "short.yaml", "distortion_coefficients.data: needs 5 numbers, got 3"},
      {"distortion_model: plumb_bob", "distortion_model: equidistant\nx: 1", "eq_ok.yaml", ""},
      {"290.738946, 0.000000", "290.738946, 0.5", "skew.yaml", "camera_matrix: skew is not supported"},
      {"distortion_model: plumb_bob\n", "", "no_model.yaml", "distortion_model: missing"},
      {"image_width: 800", "image_width: 0", "width.yaml", "image_width, image_height"},
      {"camera_matrix:\n  rows: 3", "camera_matrix:\n  rows: 4", "rows.yaml", "camera_matrix.rows: must be 3"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path p = variant(kLeft, c.from, c.to, c.name);
    const std::string e = errorOf([&] { readCalibrationFile(p, CalibFileFormat::kRos); });
    if (c.message.empty()) {
      EXPECT_EQ(e, "");
      continue;
    }
    EXPECT_NE(e.find(p.string()), std::string::npos) << e;
    EXPECT_NE(e.find(c.message), std::string::npos) << e;
  }
  // A pinhole plumb_bob with k3 = 0 is mei with xi = 0, without a warning.
  const fs::path pin = variant(kLeft, "cols: 4\n  data: \\[-0.054041, 0.008165, -0.007240, 0.001573\\]",
                               "cols: 5\n  data: [-0.05, 0.008, 0.001, 0.002, 0]", "pinhole.yaml");
  std::vector<Warning> warnings;
  const Rig rig = readCalibrationFile(pin, CalibFileFormat::kRos, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(rig.cameras[0].model.type, ModelType::kMei);
  EXPECT_EQ(rig.cameras[0].model.xi, 0.0);
  EXPECT_EQ(rig.cameras[0].model.coeffs, (std::vector<double>{-0.05, 0.008, 0.001, 0.002}));
}

TEST(RosFormat, PairsThatAreNotAPairAreRefused) {
  // Swapped: the second camera lies toward -x.
  std::string e = errorOf([&] { readCalibrationFiles({kRight, kLeft}, CalibFileFormat::kRos); });
  EXPECT_NE(e.find("give the left camera's file first"), std::string::npos) << e;
  // Two monocular files: no baseline in the right P.
  const fs::path mono = variant(kRight, "-11.405056", "0.000000", "right_mono.yaml");
  e = errorOf([&] { readCalibrationFiles({kLeft, mono}, CalibFileFormat::kRos); });
  EXPECT_NE(e.find("no baseline"), std::string::npos) << e;
  EXPECT_NE(e.find(mono.string()), std::string::npos) << e;
  // Rectified intrinsics that differ: not the two halves of one rectification.
  const fs::path other = variant(kRight, "97.442957, 0.000000, -65.870115", "97.5, 0.000000, -65.870115", "right_f.yaml");
  e = errorOf([&] { readCalibrationFiles({kLeft, other}, CalibFileFormat::kRos); });
  EXPECT_NE(e.find("not the two halves of one stereo rectification"), std::string::npos) << e;
  // A rectification matrix that is no rotation.
  const fs::path bent = variant(kRight, "0.999917, -0.001657", "0.9, -0.001657", "right_r.yaml");
  e = errorOf([&] { readCalibrationFiles({kLeft, bent}, CalibFileFormat::kRos); });
  EXPECT_NE(e.find("rectification_matrix: not a rotation matrix"), std::string::npos) << e;
}

}  // namespace
}  // namespace fslab
