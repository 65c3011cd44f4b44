// All 46 real fisheye stereo pairs of the ROS calibrator (PROVENANCE.md in
// tests/data/calib/ros_image_pipeline_pr439_fisheye_stereo), from the corners fslab's
// detector finds in them (tests/data/calib/ros_fisheye_corners, written by
// make_ros_corners; the images are not in the repository, except 15 pairs, on which the
// detector must still find the stored corners). kannala_brandt, the defaults:
// - the pairs whose two exposures were not simultaneous are named and split off the
//   stereo relation, and each camera's own outlier views are named;
// - the stereo solve then keeps each camera's own intrinsics (stereo rms <= 0.8 px);
// - the relation is OpenCV's cv::fisheye::stereoCalibrate (CALIB_FIX_INTRINSIC) on the
//   same pairs; the baseline 0.1176 m (39 mm squares, an inference) — mrcal on the same
//   pairs gives 0.11762-0.11767 m (docs/calibration.md, "Stereo intrinsics");
// - keeping them costs nothing measurable: each camera's own fit predicts held-out views
//   as well as the intrinsics a joint stereo solve refines.
#include <algorithm>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "core/calib/bundle.h"
#include "core/calib/init.h"
#include "core/calib/point_files.h"
#include "tests/core/calib/ros_corners.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;

const fs::path kImageDir =
    fs::path(FSLAB_TEST_DATA_DIR) / "calib" / "ros_image_pipeline_pr439_fisheye_stereo";

CalibData stored() {
  const fs::path d = testing::rosCornerDir();
  return loadPointFiles(d / "left.yaml", d / "right.yaml", d / "object.yaml", testing::kRosImageSize);
}

CalibOptions kannalaBrandt() {
  CalibOptions opt;
  opt.model = ModelType::kKannalaBrandt;
  return opt;
}

const CalibResult& fullDefault() {
  static const CalibResult r = calibrate(stored(), kannalaBrandt());
  return r;
}

// The pairs the defaults split off: each fits the relation at 0.5-4.8 px per camera where
// each camera alone fits it at 0.14-0.74 px (the 12, 35, 37, 45 among them; its 41
// is dropped as each camera's own outlier, at 1.2 px alone).
const std::vector<std::string> kUnsynchronised = {"image_2",  "image_4",  "image_7",  "image_12", "image_13",
                                                  "image_15", "image_19", "image_22", "image_24", "image_28",
                                                  "image_35", "image_37", "image_42", "image_44", "image_45"};

TEST(CalibrateRos46, DetectorStillFindsTheStoredCorners) {
  const CalibData now = testing::detectRosPairs(kImageDir);
  const CalibData saved = stored();
  ASSERT_EQ(saved.views.size(), 46u);
  ASSERT_EQ(now.views.size(), 15u);
  double worst_all = 0.0;
  for (const CalibView& v : now.views) {
    const int i = testing::rosPairIndex(v.name);
    ASSERT_LT(i, 46) << v.name;
    for (int c = 0; c < 2; ++c) {
      const auto& px = v.cameras[c].pixels;
      const auto& want = saved.views[i].cameras[c].pixels;
      ASSERT_EQ(px.size(), want.size()) << v.name << " camera " << c;
      double worst = 0.0, worst_board = 0.0;
      for (size_t k = 0; k < px.size(); ++k) {
        worst = std::max(worst, (px[k] - want[k]).norm());
        worst_board = std::max(worst_board, (v.cameras[c].board_points[k] - saved.views[i].cameras[c].board_points[k]).norm());
      }
      EXPECT_LE(worst, 0.01) << v.name << " camera " << c;
      worst_all = std::max(worst_all, worst);
      EXPECT_LE(worst_board, 1e-9) << v.name << " camera " << c;
    }
  }
  std::printf("15 pairs detected again: the stored corners within %.5f px\n", worst_all);
}

TEST(CalibrateRos46, UnsynchronisedPairsNamedAndIntrinsicsKept) {
  const CalibResult& r = fullDefault();
  ASSERT_EQ(r.cameras.size(), 2u);
  ASSERT_TRUE(r.T);
  EXPECT_EQ(r.stereo_outliers, kUnsynchronised);
  EXPECT_EQ(r.dropped_views, (std::vector<std::string>{"image_40 (left)", "image_41 (left)", "image_0 (right)",
                                                       "image_40 (right)", "image_41 (right)"}));
  EXPECT_FALSE(r.stereo_intrinsics_refined);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("keeps its own intrinsics"), std::string::npos) << r.warnings[0];
  std::printf("stereo rms %.4f px, baseline %.5f m, %zu pairs split off\n", r.stereo_rms_px, r.T->norm(),
              r.stereo_outliers.size());
  EXPECT_LE(r.stereo_rms_px, 0.8);
  EXPECT_GE(r.T->norm(), 0.1174);
  EXPECT_LE(r.T->norm(), 0.1177);
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c ? "right" : "left");
    const CameraModel& m = r.cameras[c].model;
    const CameraModel& s = r.cameras[c].single_model;
    EXPECT_EQ(m.type, ModelType::kKannalaBrandt);
    EXPECT_NEAR(m.fx, s.fx, 0.5);
    EXPECT_NEAR(m.fy, s.fy, 0.5);
    EXPECT_NEAR(m.cx, s.cx, 0.5);
    EXPECT_NEAR(m.cy, s.cy, 0.5);
  }
  for (const ViewResidual& v : r.views) {
    const bool listed = std::count(kUnsynchronised.begin(), kUnsynchronised.end(), v.view) > 0;
    EXPECT_EQ(v.stereo_outlier, listed) << v.view;
    if (v.stereo_outlier) { EXPECT_GT(v.tied_rms_px, 2.0 * v.single_rms_px) << v.view; }
  }
}

// cv::fisheye::stereoCalibrate with each camera's fit fixed, on the pairs fslab keeps,
// gives the same relation (views seen alone do not inform it when the intrinsics are fixed).
TEST(CalibrateRos46, RelationIsOpenCvsOnTheSamePairs) {
  const CalibResult& r = fullDefault();
  const CalibData data = stored();
  std::set<std::string> skip(kUnsynchronised.begin(), kUnsynchronised.end());
  for (const std::string& d : r.dropped_views) skip.insert(d.substr(0, d.find(' ')));
  std::vector<std::vector<cv::Point3d>> object;
  std::vector<std::vector<cv::Point2d>> image[2];
  for (const CalibView& v : data.views) {
    if (skip.count(v.name)) continue;
    object.emplace_back();
    for (const auto& X : v.cameras[0].board_points) object.back().emplace_back(X.x(), X.y(), X.z());
    for (int c = 0; c < 2; ++c) {
      image[c].emplace_back();
      for (const auto& p : v.cameras[c].pixels) image[c].back().emplace_back(p.x(), p.y());
    }
  }
  ASSERT_EQ(object.size(), 46u - 15u - 3u);
  cv::Matx33d K[2];
  cv::Vec4d D[2];
  for (int c = 0; c < 2; ++c) {
    const CameraModel& m = r.cameras[c].model;
    K[c] = cv::Matx33d(m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
    D[c] = cv::Vec4d(m.coeffs[0], m.coeffs[1], m.coeffs[2], m.coeffs[3]);
  }
  cv::Matx33d R;
  cv::Vec3d T;
  const double rms = cv::fisheye::stereoCalibrate(
      object, image[0], image[1], K[0], D[0], K[1], D[1], cv::Size(800, 503), R, T,
      cv::fisheye::CALIB_FIX_INTRINSIC | cv::fisheye::CALIB_FIX_SKEW,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12));
  std::printf("OpenCV on the %zu pairs kept: rms %.4f px, baseline %.5f m; fslab %.5f m\n", object.size(), rms,
              cv::norm(T), r.T->norm());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR((*r.T)(i), T(i), 2e-5) << i;
    for (int j = 0; j < 3; ++j) EXPECT_NEAR((*r.R)(i, j), R(i, j), 2e-5) << i << "," << j;
  }
}

// The rms of a camera model over observations, each view's board pose solved with the
// model fixed.
double heldOutRms(const CameraModel& model, const std::vector<const BoardObservation*>& obs) {
  std::vector<double> intr = paramsFromModel(model);
  double ss = 0.0;
  int n = 0;
  for (const BoardObservation* o : obs) {
    std::vector<Eigen::Vector3d> rays(o->pixels.size());
    for (size_t k = 0; k < rays.size(); ++k) EXPECT_TRUE(model.unproject(o->pixels[k], &rays[k]));
    const std::optional<PoseVec> start = poseFromRays(o->board_points, rays);
    EXPECT_TRUE(start);
    std::vector<PoseVec> pose{start.value_or(PoseVec{0, 0, 0, 0, 0, 1})};
    const double rms = solveMono(model.type, &intr, &pose, {o}, SolveSettings{}, /*fix_intrinsics=*/true);
    ss += rms * rms * o->pixels.size();
    n += static_cast<int>(o->pixels.size());
  }
  return std::sqrt(ss / n);
}

// What keeping the intrinsics costs: solved on the even pairs (then the odd), each camera's
// own fit predicts the other half's views as well as the intrinsics a joint stereo solve
// refines (measured: within 0.0035 px, better in two cases of four, worse in two; the
// halves' own held-out rms differ by 0.02-0.05 px). The joint solve moves the intrinsics
// by up to 1 px along directions the views hardly constrain.
TEST(CalibrateRos46, OwnIntrinsicsPredictHeldOutViewsAsWellAsRefined) {
  const CalibData data = stored();
  CalibOptions refine = kannalaBrandt();
  refine.keep_intrinsics_if_unsynchronised = false;
  refine.uncertainty = refine.cross_validate = false;
  for (int half = 0; half < 2; ++half) {
    CalibData train = data;
    train.views.clear();
    std::array<std::vector<const BoardObservation*>, 2> held;
    for (size_t v = 0; v < data.views.size(); ++v) {
      if (static_cast<int>(v % 2) == half) {
        train.views.push_back(data.views[v]);
      } else {
        for (int c = 0; c < 2; ++c) held[c].push_back(&data.views[v].cameras[c]);
      }
    }
    const CalibResult r = calibrate(train, refine);
    ASSERT_TRUE(r.stereo_intrinsics_refined);
    ASSERT_FALSE(r.stereo_outliers.empty());
    for (int c = 0; c < 2; ++c) {
      SCOPED_TRACE(std::string(c ? "right" : "left") + (half ? ", odd half" : ", even half"));
      // The held-out half's own outlier views (40, 41 in both, 0 in the right camera) are
      // not evidence about the intrinsics.
      std::vector<const BoardObservation*> obs;
      for (size_t i = 0; i < held[c].size(); ++i) {
        const size_t v = 2 * i + (1 - half);
        if (v != 40 && v != 41 && !(c == 1 && v == 0)) obs.push_back(held[c][i]);
      }
      const double own = heldOutRms(r.cameras[c].single_model, obs);
      const double refined = heldOutRms(r.cameras[c].model, obs);
      std::printf("%s camera, trained on the %s views: held-out rms %.4f px own fit, %.4f px refined\n",
                  c ? "right" : "left", half ? "odd" : "even", own, refined);
      EXPECT_NEAR(own, refined, 0.01);
      const CameraModel& m = r.cameras[c].model;
      const CameraModel& s = r.cameras[c].single_model;
      std::printf("   refined - own: fx %+.3f fy %+.3f cx %+.3f cy %+.3f px\n", m.fx - s.fx, m.fy - s.fy,
                  m.cx - s.cx, m.cy - s.cy);
    }
  }
}

}  // namespace
}  // namespace fslab
