// Proof against OpenCV's own fisheye test suite (tests/data/calib/
// opencv_fisheye_calib3_stereo_from_JY, PROVENANCE.md there): with kannala_brandt on
// left.xml / right.xml / object.xml our calibration must give the K, D (and rms) that
// cv::fisheye::calibrate asserts, and the K1 D1 K2 D2 R T of cv::fisheye::stereoCalibrate.
//
// Generation: the test follows "gen1" (opencv 4.x modules/calib3d/test/test_fisheye.cpp,
// reproduced by Debian's OpenCV 4.6). gen1 and gen2 differ by < 1e-6 px in K and < 2e-7
// in D, so the tolerances of the brief (K 1e-3 px, D 1e-5) hold for both; the test checks
// both. cv::fisheye itself runs as a peer on the same input.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/calib/calibrate.h"
#include "core/calib/point_files.h"

namespace fslab {
namespace {

const std::string kDir = std::string(FSLAB_TEST_DATA_DIR) + "/calib/opencv_fisheye_calib3_stereo_from_JY/";

// expected_values.yaml is plain YAML without OpenCV's header line.
cv::FileStorage expectedValues() {
  std::ifstream in(kDir + "expected_values.yaml");
  std::stringstream ss;
  ss << "%YAML:1.0\n" << in.rdbuf();
  return cv::FileStorage(ss.str(), cv::FileStorage::READ | cv::FileStorage::MEMORY);
}

std::vector<double> vec(const cv::FileNode& n) {
  std::vector<double> v;
  n >> v;
  return v;
}

CalibData loadData(int num_cameras) {
  const auto left = readImagePointFile(kDir + "left.xml");
  const auto right = readImagePointFile(kDir + "right.xml");
  const auto object = readObjectPointFile(kDir + "object.xml");
  CalibData d;
  d.num_cameras = num_cameras;
  d.image_size = {Eigen::Vector2i(1280, 800), Eigen::Vector2i(1280, 800)};
  for (size_t i = 0; i < left.size(); ++i) {
    CalibView v;
    v.name = "image_" + std::to_string(i);
    v.cameras[0].pixels = left[i];
    v.cameras[0].board_points = object[i];
    if (num_cameras == 2) {
      v.cameras[1].pixels = right[i];
      v.cameras[1].board_points = object[i];
    }
    d.views.push_back(v);
  }
  return d;
}

void opencvInput(std::vector<std::vector<cv::Point3d>>* obj, std::vector<std::vector<cv::Point2d>>* l,
                 std::vector<std::vector<cv::Point2d>>* r) {
  cv::FileStorage fl(kDir + "left.xml", cv::FileStorage::READ);
  cv::FileStorage fr(kDir + "right.xml", cv::FileStorage::READ);
  cv::FileStorage fo(kDir + "object.xml", cv::FileStorage::READ);
  for (int i = 0; !fl["image_" + std::to_string(i)].empty(); ++i) {
    const std::string key = "image_" + std::to_string(i);
    std::vector<cv::Point2d> a, b;
    std::vector<cv::Point3d> o;
    fl[key] >> a, fr[key] >> b, fo[key] >> o;
    l->push_back(a), r->push_back(b), obj->push_back(o);
  }
}

constexpr int kFlags = cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_CHECK_COND |
                       cv::fisheye::CALIB_FIX_SKEW;

void expectK(const CameraModel& m, const std::vector<double>& K, double tol) {
  EXPECT_NEAR(m.fx, K[0], tol);
  EXPECT_NEAR(m.cx, K[2], tol);
  EXPECT_NEAR(m.fy, K[4], tol);
  EXPECT_NEAR(m.cy, K[5], tol);
}

void expectD(const CameraModel& m, const std::vector<double>& D, double tol) {
  ASSERT_EQ(m.coeffs.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(m.coeffs[i], D[i], tol) << "k" << i + 1;
}

TEST(CalibrateOpenCV, LeftCameraMatchesFisheyeCalibrate) {
  cv::FileStorage ev = expectedValues();
  CalibOptions opt;
  opt.model = ModelType::kKannalaBrandt;
  const CalibResult r = calibrate(loadData(1), opt);
  ASSERT_EQ(r.cameras.size(), 1u);
  const CameraModel& m = r.cameras[0].model;
  for (const char* gen : {"gen1", "gen2"}) {
    SCOPED_TRACE(gen);
    expectK(m, vec(ev["fisheyeTest_Calibration"][gen]["K"]), 1e-3);
    expectD(m, vec(ev["fisheyeTest_Calibration"][gen]["D"]), 1e-5);
  }
  // The rms as EstimateUncertainties computes it (sqrt of the mean squared corner error).
  EXPECT_NEAR(r.cameras[0].rms_px, static_cast<double>(ev["fisheyeTest_EstimateUncertainties"]["rms"]), 1e-7);
  EXPECT_TRUE(r.dropped_views.empty());
  EXPECT_EQ(r.cameras[0].views_used, 34);
  {
    const auto K1 = vec(ev["fisheyeTest_Calibration"]["gen1"]["K"]);
    const auto D1 = vec(ev["fisheyeTest_Calibration"]["gen1"]["D"]);
    std::printf("left vs gen1: dfx %.3g dfy %.3g dcx %.3g dcy %.3g px, dk %.3g %.3g %.3g %.3g, rms %.15f\n",
                m.fx - K1[0], m.fy - K1[4], m.cx - K1[2], m.cy - K1[5], m.coeffs[0] - D1[0],
                m.coeffs[1] - D1[1], m.coeffs[2] - D1[2], m.coeffs[3] - D1[3], r.cameras[0].rms_px);
  }

  // Peer: cv::fisheye::calibrate on the same input, with the suite's flags and criteria.
  std::vector<std::vector<cv::Point3d>> obj;
  std::vector<std::vector<cv::Point2d>> left, right;
  opencvInput(&obj, &left, &right);
  cv::Matx33d K;
  cv::Vec4d D;
  const double rms = cv::fisheye::calibrate(obj, left, cv::Size(1280, 800), K, D, cv::noArray(),
                                            cv::noArray(), kFlags, cv::TermCriteria(3, 20, 1e-6));
  EXPECT_NEAR(rms, r.cameras[0].rms_px, 1e-7);
  EXPECT_NEAR(m.fx, K(0, 0), 1e-3);
  EXPECT_NEAR(m.fy, K(1, 1), 1e-3);
  EXPECT_NEAR(m.cx, K(0, 2), 1e-3);
  EXPECT_NEAR(m.cy, K(1, 2), 1e-3);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(m.coeffs[i], D[i], 1e-5);
  // Per-view errors are reported for every view.
  ASSERT_EQ(r.views.size(), 34u);
  for (const ViewResidual& v : r.views) {
    EXPECT_EQ(v.residuals.size(), 48u);
    EXPECT_LT(v.rms_px, 1.0) << v.view;
  }
}

TEST(CalibrateOpenCV, StereoMatchesFisheyeStereoCalibrate) {
  cv::FileStorage ev = expectedValues();
  const cv::FileNode s = ev["fisheyeTest_stereoCalibrate"];
  CalibOptions opt;
  opt.model = ModelType::kKannalaBrandt;
  const CalibResult r = calibrate(loadData(2), opt);
  ASSERT_EQ(r.cameras.size(), 2u);
  ASSERT_TRUE(r.R && r.T);
  expectK(r.cameras[0].model, vec(s["K1"]), 1e-3);
  expectK(r.cameras[1].model, vec(s["K2"]), 1e-3);
  expectD(r.cameras[0].model, vec(s["D1"]), 1e-5);
  expectD(r.cameras[1].model, vec(s["D2"]), 1e-5);
  const std::vector<double> R = vec(s["R"]), T = vec(s["T"]);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR((*r.R)(i / 3, i % 3), R[i], 1e-5) << "R" << i;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((*r.T)(i), T[i], 1e-5) << "T" << i;
  {
    double dk = 0, dd = 0, dr = 0, dt = 0;
    for (int c = 0; c < 2; ++c) {
      const auto K = vec(s[c ? "K2" : "K1"]), D = vec(s[c ? "D2" : "D1"]);
      const CameraModel& m = r.cameras[c].model;
      for (double d : {m.fx - K[0], m.fy - K[4], m.cx - K[2], m.cy - K[5]}) dk = std::max(dk, std::fabs(d));
      for (int i = 0; i < 4; ++i) dd = std::max(dd, std::fabs(m.coeffs[i] - D[i]));
    }
    for (int i = 0; i < 9; ++i) dr = std::max(dr, std::fabs((*r.R)(i / 3, i % 3) - R[i]));
    for (int i = 0; i < 3; ++i) dt = std::max(dt, std::fabs((*r.T)(i) - T[i]));
    std::printf("stereo vs asserted: max |dK| %.3g px, |dD| %.3g, |dR| %.3g, |dT| %.3g m, rms %.15f\n", dk, dd, dr,
                dt, r.stereo_rms_px);
  }

  // Peer: cv::fisheye::stereoCalibrate, criteria of the suite.
  std::vector<std::vector<cv::Point3d>> obj;
  std::vector<std::vector<cv::Point2d>> left, right;
  opencvInput(&obj, &left, &right);
  cv::Matx33d K1, K2, Rcv;
  cv::Vec4d D1, D2;
  cv::Vec3d Tcv;
  const double rms = cv::fisheye::stereoCalibrate(obj, left, right, K1, D1, K2, D2, cv::Size(1280, 800),
                                                  Rcv, Tcv, kFlags, cv::TermCriteria(3, 12, 0));
  EXPECT_NEAR(r.stereo_rms_px, rms, 1e-6);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR((*r.R)(i / 3, i % 3), Rcv(i / 3, i % 3), 1e-5);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((*r.T)(i), Tcv(i), 1e-5);
  EXPECT_NEAR(r.cameras[1].model.fx, K2(0, 0), 1e-3);
  EXPECT_NEAR(r.cameras[1].model.cx, K2(0, 2), 1e-3);

  // The rig: world = left camera frame; the right camera's centre is -R^T T.
  const Rig rig = r.toRig();
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_EQ(rig.cameras[1].name, "right");
  const Eigen::Vector3d c = -(r.R->transpose() * *r.T);
  EXPECT_NEAR((rig.cameras[1].pose->position - c).norm(), 0.0, 1e-12);
  EXPECT_GT(rig.cameras[1].pose->position.x(), 0.09);  // the right camera is toward +x
}

}  // namespace
}  // namespace fslab
