// Real fisheye stereo images (tests/data/calib/ros_image_pipeline_pr439_fisheye_stereo,
// PROVENANCE.md there): from the images alone the board is found in most views and the
// kannala_brandt calibration agrees with the ROS fisheye calibrator's K (left.yaml,
// right.yaml) within 2 px in focal length and principal point. A 9-term polynomial fits
// at least as well; double_sphere, eucm and mei are fitted and their rms reported. The
// folder holds a subset of the 46 pairs (every third one from 0002) to keep the test short.
// Compared like with like: the ROS calibrator used every view (no outlier rejection) and
// kept each camera's own intrinsics in its stereo step (CALIB_FIX_INTRINSIC).
// The same pairs as one camera's mixed frames (Yamaguchi's chapter, section 2.2): each camera's field
// shown at the full frame's size calibrates as the full images do.
// With the defaults, the pairs whose two exposures were not simultaneous are split off the
// stereo relation (stereo rms <= 0.8 px, intrinsics within 0.5 px of the single-camera
// fits, baseline 0.1174-0.1175 m for 39 mm squares); each camera's rms is that of its
// model; the projection uncertainty and the cross-validation (against OpenCV doing the
// same) are reported.
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/calib/calibrate.h"
#include "core/calib/views.h"
#include "core/io/image_io.h"
#include "core/io/mixed_frame.h"

namespace fslab {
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

// The full images' calibration with the defaults (outlier views and stereo outlier pairs
// dropped, the stereo step refining both cameras' intrinsics), solved once.
const CalibResult& fullDefault() {
  static const CalibResult r = [] {
    CalibOptions opt;
    opt.model = ModelType::kKannalaBrandt;
    return calibrate(fixture().data, opt);
  }();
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
    EXPECT_GT(r.cameras[c].single_rms_px, 0.05);
    EXPECT_LT(r.cameras[c].single_rms_px, 1.5);
    std::printf("%s kannala_brandt: fx %.3f fy %.3f cx %.3f cy %.3f k %.5f %.5f %.5f %.5f rms %.4f px (%d views)\n",
                c ? "right" : "left", m.fx, m.fy, m.cx, m.cy, m.coeffs[0], m.coeffs[1], m.coeffs[2],
                m.coeffs[3], r.cameras[c].single_rms_px, r.cameras[c].views_used);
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

// The hand-held board moved between the two cameras' exposures in some pairs: they fit the
// stereo relation at 0.5-4.5 px while each camera alone fits them at 0.1-0.4 px. Split
// off, they no longer pull the relation, and the stereo solve keeps each camera's own
// intrinsics (the pairs kept were not exposed together either, only closer to it): the
// stereo rms falls below 0.8 px. The acceptance on all 46 pairs: calibrate_ros46_test.
TEST(CalibrateRos, StereoOutlierPairsAreSplitOff) {
  const CalibResult& r = fullDefault();
  ASSERT_EQ(r.cameras.size(), 2u);
  ASSERT_TRUE(r.T);
  // The same solve keeping every pair (as OpenCV's stereoCalibrate does).
  CalibOptions keep;
  keep.model = ModelType::kKannalaBrandt;
  keep.drop_outliers = false;
  keep.uncertainty = keep.cross_validate = false;
  const CalibResult kept = calibrate(fixture().data, keep);
  std::printf("stereo rms %.4f px, baseline %.5f m; keeping every pair: %.4f px, %.5f m\n", r.stereo_rms_px,
              r.T->norm(), kept.stereo_rms_px, kept.T->norm());
  EXPECT_LE(r.stereo_rms_px, 0.8);
  EXPECT_GT(kept.stereo_rms_px, 1.0);
  // 39 mm squares (PROVENANCE.md); 0.11760 m from all 46 pairs (calibrate_ros46_test).
  // From the 9 pairs kept here 0.11798 m: one pair's relation alone scatters by 2.2 mm
  // (46 pairs, measured), so 9 pairs know the baseline to about 0.7 mm.
  EXPECT_GE(r.T->norm(), 0.1174);
  EXPECT_LE(r.T->norm(), 0.1182);
  EXPECT_FALSE(r.stereo_intrinsics_refined);
  EXPECT_TRUE(kept.stereo_intrinsics_refined);
  // The right view of left-0041.png is a camera's own outlier (1.18 px, 3 x the median).
  EXPECT_EQ(r.dropped_views, std::vector<std::string>{"left-0041.png (right)"});
  // left-0035.png is one of them (the index 35 of the 46 pairs), tied at 4.5 px.
  EXPECT_NE(std::find(r.stereo_outliers.begin(), r.stereo_outliers.end(), "left-0035.png"), r.stereo_outliers.end());
  EXPECT_LE(r.stereo_outliers.size(), 6u);
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c ? "right" : "left");
    const CameraModel& m = r.cameras[c].model;
    const CameraModel& s = r.cameras[c].single_model;
    const CameraModel& k = kept.cameras[c].model;
    std::printf("%s: stereo fx %.3f fy %.3f cx %.3f cy %.3f rms %.4f px; single fx %.3f fy %.3f cx %.3f cy %.3f rms "
                "%.4f px; keeping every pair fx %.3f fy %.3f cx %.3f cy %.3f\n", c ? "right" : "left", m.fx, m.fy,
                m.cx, m.cy, r.cameras[c].rms_px, s.fx, s.fy, s.cx, s.cy, r.cameras[c].single_rms_px, k.fx, k.fy, k.cx,
                k.cy);
    // Each camera keeps its own fit (a joint solve moved them by up to 1.75 px here, the
    // left cy; keeping every pair by up to 2.2 px).
    EXPECT_EQ(m.fx, s.fx);
    EXPECT_EQ(m.fy, s.fy);
    EXPECT_EQ(m.cx, s.cx);
    EXPECT_EQ(m.cy, s.cy);
  }
  int flagged = 0;
  for (const ViewResidual& v : r.views) {
    const bool listed = std::find(r.stereo_outliers.begin(), r.stereo_outliers.end(), v.view) != r.stereo_outliers.end();
    EXPECT_EQ(v.stereo_outlier, listed) << v.view;
    if (!v.stereo_outlier) continue;
    ++flagged;
    std::printf("stereo outlier %s (%s): %.3f px tied by the relation, %.3f px alone\n", v.view.c_str(),
                v.camera ? "right" : "left", v.tied_rms_px, v.single_rms_px);
    // Split off, the pair's views fit as they do alone.
    EXPECT_LT(v.rms_px, v.single_rms_px + 0.1) << v.view;
  }
  EXPECT_EQ(flagged, 2 * int(r.stereo_outliers.size()));
}

// Each camera's rms_px is that of the model written beside it, over the corners of its
// views with the final solve's poses; single_rms_px that of its own fit (the figure
// cv::fisheye::calibrate returns).
TEST(CalibrateRos, RmsBelongsToTheModelItIsWrittenBeside) {
  for (const CalibResult* r : {&fullDefault(), &fullKannalaBrandt()}) {
    for (int c = 0; c < 2; ++c) {
      double ss = 0.0, ss_single = 0.0;
      int n = 0;
      for (const ViewResidual& v : r->views) {
        if (v.camera != c || v.dropped) continue;
        ss += v.rms_px * v.rms_px * v.residuals.size();
        ss_single += v.single_rms_px * v.single_rms_px * v.residuals.size();
        n += int(v.residuals.size());
      }
      EXPECT_NEAR(r->cameras[c].rms_px, std::sqrt(ss / n), 1e-9);
      EXPECT_NEAR(r->cameras[c].single_rms_px, std::sqrt(ss_single / n), 1e-6);
    }
  }
  // Intrinsics kept in the stereo step: the model is the single-camera one, but its rms
  // with the stereo solve's poses is not its own fit's (1.55 against 0.43 px for the left
  // camera: the pairs that were not exposed at the same instant are kept there).
  const CalibResult& fixed = fullKannalaBrandt();
  for (int c = 0; c < 2; ++c) {
    EXPECT_DOUBLE_EQ(fixed.cameras[c].model.fx, fixed.cameras[c].single_model.fx);
    EXPECT_GT(fixed.cameras[c].rms_px, 2.0 * fixed.cameras[c].single_rms_px);
    EXPECT_GT(fullDefault().cameras[c].rms_px, fullDefault().cameras[c].single_rms_px);
  }
}

// The projection uncertainty on real views: the noise estimated from the residuals is the
// rms per coordinate (a little more, for the parameters), and the figures are those of
// the covariance propagated to each direction.
TEST(CalibrateRos, ProjectionUncertaintyOnRealViews) {
  const CalibResult& r = fullDefault();
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c ? "right" : "left");
    ASSERT_TRUE(r.cameras[c].uncertainty);
    const ProjectionUncertainty& u = *r.cameras[c].uncertainty;
    std::printf("%s: noise %.4f px, max theta seen %.1f deg, sigma:", c ? "right" : "left", u.noise_px,
                u.max_theta_seen_deg);
    for (const auto& a : u.at_angles) std::printf(" %.0f deg %.4f px", a.theta_deg, a.sigma_px);
    std::printf("\n");
    // The noise of the problem whose solution the model is: the stereo solve's when it
    // refined the intrinsics, else the camera's own fit's.
    const double rms = r.stereo_intrinsics_refined ? r.stereo_rms_px : r.cameras[c].single_rms_px;
    EXPECT_GT(u.noise_px, rms / std::sqrt(2.0));
    EXPECT_LT(u.noise_px, 1.05 * rms / std::sqrt(2.0));
    ASSERT_GE(u.at_angles.size(), 4u);
    EXPECT_EQ(u.at_angles[0].theta_deg, 0.0);
    EXPECT_NEAR(u.at_angles.back().theta_deg, u.max_theta_seen_deg, 1e-9);
    EXPECT_GT(u.max_theta_seen_deg, 60.0);
    // Up to the largest angle seen the model is pinned down to a fraction of a pixel; past
    // it (90 deg, beyond every board) it is extrapolated and several times less certain.
    for (const auto& a : u.at_angles) {
      if (a.theta_deg > u.max_theta_seen_deg) continue;
      EXPECT_GT(a.sigma_px, 0.05) << a.theta_deg;
      EXPECT_LT(a.sigma_px, 1.0) << a.theta_deg;
    }
    ASSERT_EQ(u.at_angles[3].theta_deg, 90.0);
    EXPECT_GT(u.at_angles[3].sigma_px, 3.0 * u.at_angles.back().sigma_px);
  }
}

// OpenCV's held-out figure for one camera: cv::fisheye::calibrate on the views of one
// half, then the other half's board poses with that model fixed, the rms over the
// held-out corners.
double openCvHeldOut(const CalibData& data, int camera, int fit_half) {
  std::array<std::vector<std::vector<cv::Point3d>>, 2> object;
  std::array<std::vector<std::vector<cv::Point2d>>, 2> image;
  int used = 0;
  for (const CalibView& v : data.views) {
    const BoardObservation& o = v.cameras[camera];
    if (o.pixels.size() < 6) continue;
    std::vector<cv::Point3d> X;
    std::vector<cv::Point2d> x;
    for (size_t k = 0; k < o.pixels.size(); ++k) {
      X.emplace_back(o.board_points[k].x(), o.board_points[k].y(), 0.0);
      x.emplace_back(o.pixels[k].x(), o.pixels[k].y());
    }
    object[used % 2].push_back(X);
    image[used % 2].push_back(x);
    ++used;
  }
  const cv::Size size(data.image_size[camera].x(), data.image_size[camera].y());
  cv::Matx33d K;
  cv::Vec4d D;
  std::vector<cv::Vec3d> rv, tv;
  const auto criteria = cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12);
  cv::fisheye::calibrate(object[fit_half], image[fit_half], size, K, D, rv, tv,
                         cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW, criteria);
  // The held-out views' poses with K, D fixed: fisheye::calibrate starting from them as a
  // guess and stopped before its first intrinsics update computes only its initial
  // extrinsics (homography, then its Gauss-Newton on each view's pixel error). (Its FIX_K
  // flags would zero the coefficients.)
  const int held = 1 - fit_half;
  cv::Matx33d K1 = K;
  cv::Vec4d D1 = D;
  cv::fisheye::calibrate(object[held], image[held], size, K1, D1, rv, tv,
                         cv::fisheye::CALIB_USE_INTRINSIC_GUESS | cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC |
                             cv::fisheye::CALIB_FIX_SKEW,
                         cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 0, 1e300));
  EXPECT_EQ(K1, K);
  EXPECT_EQ(D1, D);
  double ss = 0.0;
  int n = 0;
  for (size_t i = 0; i < object[held].size(); ++i) {
    std::vector<cv::Point2d> projected;
    cv::fisheye::projectPoints(object[held][i], projected, rv[i], tv[i], K, D);
    for (size_t k = 0; k < projected.size(); ++k) {
      const cv::Point2d e = projected[k] - image[held][i][k];
      ss += e.dot(e);
      ++n;
    }
  }
  return std::sqrt(ss / n);
}

// Cross-validation as OpenCV computes it on the same corners: every view used (as OpenCV
// keeps them), the even views' model on the odd ones and back.
TEST(CalibrateRos, CrossValidationAgreesWithOpenCv) {
  const CalibResult& r = fullKannalaBrandt();
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c ? "right" : "left");
    ASSERT_TRUE(r.cameras[c].cross_validation);
    const CrossValidation& cv = *r.cameras[c].cross_validation;
    const double cv_even = openCvHeldOut(fixture().data, c, 0), cv_odd = openCvHeldOut(fixture().data, c, 1);
    std::printf("%s: held-out rms %.4f / %.4f px (fits %.4f / %.4f px); OpenCV %.4f / %.4f px\n", c ? "right" : "left",
                cv.even_on_odd_rms_px, cv.odd_on_even_rms_px, cv.even_fit_rms_px, cv.odd_fit_rms_px, cv_even, cv_odd);
    EXPECT_NEAR(cv.even_on_odd_rms_px, cv_even, 0.01);
    EXPECT_NEAR(cv.odd_on_even_rms_px, cv_odd, 0.01);
    // A model that generalises: held-out within a few tenths of a pixel of the fits.
    EXPECT_LT(cv.even_on_odd_rms_px, cv.odd_fit_rms_px + 0.3);
    EXPECT_LT(cv.odd_on_even_rms_px, cv.even_fit_rms_px + 0.3);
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
    EXPECT_LT(r.cameras[c].single_rms_px, 1.5);  // each camera's own fit
    std::printf("%s from fields: fx %.3f fy %.3f cx %.3f cy %.3f rms %.4f px; full images: fx %.3f fy %.3f cx %.3f "
                "cy %.3f rms %.4f px\n",
                c ? "right" : "left", m.fx, m.fy, m.cx, m.cy, r.cameras[c].single_rms_px, f.fx, f.fy, f.cx, f.cy,
                full.cameras[c].single_rms_px);
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace fslab
