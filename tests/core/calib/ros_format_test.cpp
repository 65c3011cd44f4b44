// ROS camera_info import and export (core/calib/ros_format.h), on the ROS fisheye
// calibrator's own left.yaml / right.yaml (tests/data/calib/ros_image_pipeline_pr439_fisheye_stereo,
// PROVENANCE.md there): the numbers as the files hold them, the plumb_bob warning, the
// pair's relation against ROS's definition of R and P, projection against OpenCV's
// cv::fisheye on the files' K and D, round trips, and files that are almost right; the
// pair export (stereoRectify's R and P) against OpenCV's own stereoRectify on the same
// numbers, read back to the same rig.
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "core/calib/file_storage.h"
#include "core/calib/interop.h"
#include "core/calib/ros_format.h"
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

// R and P of a written camera_info (row by row).
void readRP(const fs::path& p, cv::Mat* R, cv::Mat* P) {
  cv::FileStorage f = openStorage(p, StorageSyntax::kYaml);
  std::vector<double> r, pp;
  f["rectification_matrix"]["data"] >> r;
  f["projection_matrix"]["data"] >> pp;
  ASSERT_EQ(r.size(), 9u);
  ASSERT_EQ(pp.size(), 12u);
  *R = cv::Mat(r, true).reshape(1, 3);
  *P = cv::Mat(pp, true).reshape(1, 3);
}

// The stereo pair export: the files' R and P are OpenCV's stereoRectify output on the rig's
// numbers (cv::fisheye for kannala_brandt, cv::stereoRectify for the pinhole), and the
// pair reader reads them back to the rig.
TEST(RosFormat, StereoPairExportIsStereoRectifyAndReadsBack) {
  for (const auto& [what, rig] : {std::pair{"kannala_brandt", testing::formatTestRig(ModelType::kKannalaBrandt)},
                                  {"pinhole", testing::pinholeTestRig()}}) {
    SCOPED_TRACE(what);
    const fs::path l = tmpDir() / "pair_left.yaml", r = tmpDir() / "pair_right.yaml";
    writeRosCameraInfoPair(l, r, rig);
    // OpenCV on the same numbers.
    auto K = [](const CameraModel& m) { return cv::Matx33d(m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1); };
    const RigCamera &cl = rig.cameras[0], &cr = rig.cameras[1];
    Eigen::Isometry3d wl = Eigen::Isometry3d::Identity(), wr = Eigen::Isometry3d::Identity();
    wl.linear() = cl.pose->orientation.toRotationMatrix(), wl.translation() = cl.pose->position;
    wr.linear() = cr.pose->orientation.toRotationMatrix(), wr.translation() = cr.pose->position;
    const Eigen::Isometry3d rfl = wr.inverse() * wl;
    cv::Matx33d Rm;
    for (int i = 0; i < 9; ++i) Rm(i / 3, i % 3) = rfl.linear()(i / 3, i % 3);
    const cv::Vec3d T(rfl.translation().x(), rfl.translation().y(), rfl.translation().z());
    const cv::Size size(cl.width, cl.height);
    cv::Mat R1, R2, P1, P2, Q;
    if (cl.model.type == ModelType::kKannalaBrandt) {
      cv::fisheye::stereoRectify(K(cl.model), cl.model.coeffs, K(cr.model), cr.model.coeffs, size, Rm, T, R1, R2, P1,
                                 P2, Q, cv::CALIB_ZERO_DISPARITY, size, 0.0, 1.0);
    } else {
      std::vector<double> d1 = cl.model.coeffs, d2 = cr.model.coeffs;
      d1.push_back(0.0), d2.push_back(0.0);
      cv::stereoRectify(K(cl.model), d1, K(cr.model), d2, size, Rm, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0,
                        size);
    }
    cv::Mat fR1, fR2, fP1, fP2;
    readRP(l, &fR1, &fP1);
    readRP(r, &fR2, &fP2);
    EXPECT_EQ(cv::norm(fR1, R1, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(fR2, R2, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(fP1, P1, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(fP2, P2, cv::NORM_INF), 0.0);
    EXPECT_GT(fP1.at<double>(0, 0), 50.0);  // a real focal length, not a degenerate one
    RecordProperty(std::string(what) + "_f_new", testing::pixelText(fP1.at<double>(0, 0)));
    // Read back as a pair: the models exactly, right_from_left within 1e-6 m and rad.
    std::vector<Warning> warnings;
    const Rig back = readCalibrationFiles({l, r}, CalibFileFormat::kRos, &warnings);
    EXPECT_TRUE(warnings.empty());
    ASSERT_EQ(back.cameras.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_LT(worstPixelDistance(rig.cameras[i].model, back.cameras[i].model, spreadOfDirections(rig.cameras[i].model)),
                1e-9);
    }
    const Eigen::Isometry3d back_rfl = Eigen::Translation3d(back.cameras[1].pose->position) *
                                       back.cameras[1].pose->orientation;
    const Eigen::Isometry3d back_right_from_left = back_rfl.inverse();
    const double dt = (back_right_from_left.translation() - rfl.translation()).norm();
    const double dr = Eigen::AngleAxisd(back_right_from_left.linear().transpose() * rfl.linear()).angle();
    EXPECT_LT(dt, 1e-6);
    EXPECT_LT(dr, 1e-6);
    RecordProperty(std::string(what) + "_pair_dt_m", testing::pixelText(dt));
    RecordProperty(std::string(what) + "_pair_dr_rad", testing::pixelText(dr));
  }
}

TEST(RosFormat, StereoPairExportRefusals) {
  const fs::path l = tmpDir() / "no_left.yaml", r = tmpDir() / "no_right.yaml";
  auto error = [&](const Rig& rig) { return errorOf([&] { writeRosCameraInfoPair(l, r, rig); }); };
  EXPECT_EQ(error(testing::formatTestRig(ModelType::kKannalaBrandt, 3)),
            "a ROS camera_info pair holds two cameras (left, right), the rig has 3 (left, right, cam2)");
  Rig mixed = testing::formatTestRig(ModelType::kKannalaBrandt);
  mixed.cameras[1] = testing::pinholeTestRig().cameras[1];
  EXPECT_NE(error(mixed).find("cameras[1].model (right): plumb_bob beside the left camera's equidistant"),
            std::string::npos);
  Rig ds = testing::formatTestRig(ModelType::kDoubleSphere);
  EXPECT_NE(error(ds).find("double_sphere has no ROS camera_info form"), std::string::npos);
  Rig no_pose = testing::formatTestRig(ModelType::kKannalaBrandt);
  no_pose.cameras[1].pose.reset();
  EXPECT_EQ(error(no_pose), "cameras[1] (right): no pose; a ROS camera_info pair needs the cameras' relation");
  Rig sizes = testing::formatTestRig(ModelType::kKannalaBrandt);
  sizes.cameras[1].width = 640;
  EXPECT_NE(error(sizes).find("one image size for both cameras"), std::string::npos);
  EXPECT_FALSE(fs::exists(l));
  EXPECT_FALSE(fs::exists(r));
}

}  // namespace
}  // namespace fslab
