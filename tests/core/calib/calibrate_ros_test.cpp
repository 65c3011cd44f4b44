// Real fisheye stereo images (tests/data/calib/ros_image_pipeline_pr439_fisheye_stereo,
// PROVENANCE.md there): from the images alone the board is found in most views and the
// kannala_brandt calibration agrees with the ROS fisheye calibrator's K (left.yaml,
// right.yaml) within 2 px in focal length and principal point. A 9-term polynomial fits
// at least as well; double_sphere, eucm and mei are fitted and their rms reported. The
// folder holds a subset of the 46 pairs (every third one from 0002) to keep the test short.
// Compared like with like: the ROS calibrator used every view (no outlier rejection) and
// kept each camera's own intrinsics in its stereo step (CALIB_FIX_INTRINSIC).
// The same pairs as one camera's mixed frames (seed 001, section 2.2): each camera's field
// shown at the full frame's size calibrates as the full images do.
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/calib/calibrate.h"
#include "core/calib/views.h"
#include "core/io/image_io.h"
#include "core/io/mixed_frame.h"

namespace fslab::calib {
namespace {
namespace fs = std::filesystem;

const fs::path kDir = fs::path(FSLAB_TEST_DATA_DIR) / "calib" / "ros_image_pipeline_pr439_fisheye_stereo";

struct Fixture {
  CalibData data;
  DetectionReport report;
  Fixture() {
    const auto left = expandImageArgs({(kDir / "left-*.png").string()});
    const auto right = expandImageArgs({(kDir / "right-*.png").string()});
    // The square size is not recorded (PROVENANCE.md); 39 mm is the inferred value. It
    // scales the translations only.
    data = detectCalibData(left, right, BoardSpec::parse("checkerboard:8x6:0.039"), {}, &report);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// ROS calibrator's K (left.yaml, right.yaml).
struct RosK {
  double fx, fy, cx, cy;
};
const RosK kRos[2] = {{290.738946, 290.825658, 399.936425, 273.618354},
                      {290.519306, 290.371639, 397.967038, 270.054928}};

// kannala_brandt compared like with like with the ROS calibrator (every view used, each
// camera's own intrinsics kept in the stereo step).
CalibOptions likeRos() {
  CalibOptions opt;
  opt.model = ModelType::kKannalaBrandt;
  opt.drop_outliers = false;
  opt.stereo_fix_intrinsics = true;
  return opt;
}

// The full images' calibration with likeRos(), solved once for the tests that use it.
const CalibResult& fullKannalaBrandt() {
  static const CalibResult r = calibrate(fixture().data, likeRos());
  return r;
}

TEST(CalibrateRos, CornersFoundInMostViews) {
  const Fixture& f = fixture();
  for (int c = 0; c < 2; ++c) {
    int found = 0;
    for (const auto& im : f.report.cameras[c]) found += im.found;
    const int n = static_cast<int>(f.report.cameras[c].size());
    ASSERT_GE(n, 12);
    EXPECT_GE(found, n * 8 / 10) << (c ? "right" : "left");
    RecordProperty(c ? "right_found" : "left_found", std::to_string(found) + "/" + std::to_string(n));
  }
}

TEST(CalibrateRos, KannalaBrandtAgreesWithRosCalibrator) {
  const CalibResult& r = fullKannalaBrandt();
  ASSERT_EQ(r.cameras.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c ? "right" : "left");
    const CameraModel& m = r.cameras[c].model;
    EXPECT_NEAR(m.fx, kRos[c].fx, 2.0);
    EXPECT_NEAR(m.fy, kRos[c].fy, 2.0);
    EXPECT_NEAR(m.cx, kRos[c].cx, 2.0);
    EXPECT_NEAR(m.cy, kRos[c].cy, 2.0);
    EXPECT_GT(r.cameras[c].rms_px, 0.05);
    EXPECT_LT(r.cameras[c].rms_px, 1.5);
    std::printf("%s kannala_brandt: fx %.3f fy %.3f cx %.3f cy %.3f k %.5f %.5f %.5f %.5f rms %.4f px (%d views)\n",
                c ? "right" : "left", m.fx, m.fy, m.cx, m.cy, m.coeffs[0], m.coeffs[1], m.coeffs[2],
                m.coeffs[3], r.cameras[c].rms_px, r.cameras[c].views_used);
  }
  ASSERT_TRUE(r.T);
  std::printf("stereo rms %.4f px, baseline %.4f m\n", r.stereo_rms_px, r.T->norm());
  // Cameras side by side: the right one toward +x of the left, roughly parallel.
  const Eigen::Vector3d right_centre = -(r.R->transpose() * *r.T);
  EXPECT_GT(right_centre.x(), 0.05);
  EXPECT_LT(right_centre.x(), 1.0);
  EXPECT_LT(r.stereo_rms_px, 2.0);  // hand-held board: the pairs are not exactly simultaneous
}

TEST(CalibrateRos, OtherModelsFitAndPolynomialAtLeastAsWell) {
  CalibData left_only = fixture().data;
  left_only.num_cameras = 1;
  double rms_kb = 0.0;
  for (ModelType t : {ModelType::kKannalaBrandt, ModelType::kPolynomial, ModelType::kDoubleSphere,
                      ModelType::kEucm, ModelType::kMei}) {
    CalibOptions opt;
    opt.model = t;
    opt.drop_outliers = false;  // the same views for every model
    const CalibResult r = calibrate(left_only, opt);
    const double rms = r.cameras[0].rms_px;
    std::printf("left %-15s rms %.4f px  fx %.3f cx %.3f cy %.3f\n", std::string(modelTypeName(t)).c_str(), rms,
                r.cameras[0].model.fx, r.cameras[0].model.cx, r.cameras[0].model.cy);
    EXPECT_LT(rms, 1.5) << modelTypeName(t);
    EXPECT_NO_THROW(r.cameras[0].model.validate());
    if (t == ModelType::kKannalaBrandt) rms_kb = rms;
    if (t == ModelType::kPolynomial) {
      EXPECT_LE(rms, rms_kb + 1e-9);
    }
  }
}

// What the app saves as calibration views from a mixed source (MainWindow::
// captureCalibrationView): each camera's field of the mixed frame, shown at the full size
// (fieldToFullFrame). Half the rows are interpolated, so corners are less sharp vertically;
// the intrinsics must still agree with the full images' and the ROS calibrator's.
TEST(CalibrateRos, FieldsOfMixedFramesCalibrateLikeFullImages) {
  const auto left = expandImageArgs({(kDir / "left-*.png").string()});
  const auto right = expandImageArgs({(kDir / "right-*.png").string()});
  ASSERT_EQ(left.size(), right.size());
  const fs::path out = fs::path(testing::TempDir()) / "fslab_calib_fields";
  fs::remove_all(out);
  fs::create_directories(out);
  std::vector<fs::path> field_left, field_right;
  for (std::size_t i = 0; i < left.size(); ++i) {
    // The images have 503 rows; a mixed frame has an even number: the last row is left out.
    const cv::Mat l = readGreyImage(left[i]), r = readGreyImage(right[i]);
    const cv::Mat mixed = makeMixedFrame(l.rowRange(0, l.rows & ~1), r.rowRange(0, r.rows & ~1));
    const Fields f = splitMixedFrame(mixed, false);
    field_left.push_back(out / left[i].filename());
    field_right.push_back(out / right[i].filename());
    ASSERT_TRUE(cv::imwrite(field_left.back().string(), fieldToFullFrame(f.left, fieldLayout(true, false), mixed.rows)));
    ASSERT_TRUE(cv::imwrite(field_right.back().string(), fieldToFullFrame(f.right, fieldLayout(false, false), mixed.rows)));
  }
  DetectionReport report;
  const CalibData fields = detectCalibData(field_left, field_right, BoardSpec::parse("checkerboard:8x6:0.039"), {},
                                           &report);
  for (int c = 0; c < 2; ++c) {
    int found = 0, found_full = 0;
    for (const auto& im : report.cameras[c]) found += im.found;
    for (const auto& im : fixture().report.cameras[c]) found_full += im.found;
    EXPECT_GE(found, found_full - 2) << (c ? "right" : "left") << ": boards found in the fields' views";
  }
  const CalibResult r = calibrate(fields, likeRos());
  const CalibResult& full = fullKannalaBrandt();
  ASSERT_EQ(r.cameras.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c ? "right" : "left");
    const CameraModel& m = r.cameras[c].model;
    const CameraModel& f = full.cameras[c].model;
    // Measured: within 0.3 px of the full images' (a field placed one row off moves cy by 1).
    EXPECT_NEAR(m.fx, f.fx, 1.0);
    EXPECT_NEAR(m.fy, f.fy, 1.0);
    EXPECT_NEAR(m.cx, f.cx, 0.6);
    EXPECT_NEAR(m.cy, f.cy, 0.6);
    EXPECT_NEAR(m.fx, kRos[c].fx, 3.0);
    EXPECT_NEAR(m.cy, kRos[c].cy, 3.0);
    EXPECT_LT(r.cameras[c].rms_px, 1.5);
    std::printf("%s from fields: fx %.3f fy %.3f cx %.3f cy %.3f rms %.4f px; full images: fx %.3f fy %.3f cx %.3f "
                "cy %.3f rms %.4f px\n",
                c ? "right" : "left", m.fx, m.fy, m.cx, m.cy, r.cameras[c].rms_px, f.fx, f.fy, f.cx, f.cy,
                full.cameras[c].rms_px);
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace fslab::calib
