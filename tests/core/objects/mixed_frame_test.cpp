// Mixed frames (Yamaguchi's chapter, section 2.2): splitting is the inverse of interleaving, the
// swap flag exchanges the fields, an odd height is an input error, and a field's maps
// are the full image's with v_field = (v_full - offset) / 2.
#include "core/io/mixed_frame.h"

#include <algorithm>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/objects/correction.h"
#include "core/util/error.h"

namespace fslab {
namespace {

cv::Mat noise(int seed) {
  cv::Mat m(64, 48, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

TEST(MixedFrame, SplitInvertsInterleavingAndSwapExchangesTheFields) {
  const cv::Mat left = noise(1), right = noise(2);
  for (bool swap : {false, true}) {
    const cv::Mat mixed = makeMixedFrame(left, right, swap);
    // Even rows hold the left camera unless swapped.
    EXPECT_EQ(cv::norm(mixed.row(0), (swap ? right : left).row(0), cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(mixed.row(1), (swap ? left : right).row(1), cv::NORM_INF), 0);
    const Fields f = splitMixedFrame(mixed, swap);
    ASSERT_EQ(f.left.rows, 32);
    for (int r = 0; r < 32; ++r) {
      const int lr = 2 * r + fieldLayout(true, swap).row_offset, rr = 2 * r + fieldLayout(false, swap).row_offset;
      EXPECT_EQ(cv::norm(f.left.row(r), left.row(lr), cv::NORM_INF), 0) << r;
      EXPECT_EQ(cv::norm(f.right.row(r), right.row(rr), cv::NORM_INF), 0) << r;
    }
    // Reading with the wrong flag gives the other camera's rows.
    const Fields wrong = splitMixedFrame(mixed, !swap);
    EXPECT_EQ(cv::norm(wrong.left.row(3), right.row(swap ? 6 : 7), cv::NORM_INF), 0);
  }
  EXPECT_EQ(fieldLayout(true, false).row_offset, 0);
  EXPECT_EQ(fieldLayout(false, false).row_offset, 1);
  EXPECT_EQ(fieldLayout(true, true).row_offset, 1);
}

TEST(MixedFrame, OddHeightIsAnInputError) {
  const cv::Mat odd(63, 48, CV_8UC1, cv::Scalar(0));
  try {
    checkMixedFrame(odd, "m.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.png"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("even"), std::string::npos);
  }
  EXPECT_THROW(checkMixedFrame(cv::Mat()), InputError);
}

TEST(MixedFrame, FieldMapsConvertFullFrameRowsExactly) {
  RigCamera cam;
  cam.name = "left";
  cam.width = cam.height = 480;
  cam.model.fx = cam.model.fy = 150;
  cam.model.cx = cam.model.cy = 239.5;
  cam.model.max_fov_deg = 170;
  cam.pose = Pose{};
  PerspectiveView view;
  view.size = {100, 80};
  view.focal_px = 60;
  const Eigen::Matrix3Xd rays = view.raysInWorld();
  const CorrectionMaps full = correctionMaps(cam, rays, view.size);
  for (int offset : {0, 1}) {
    const CorrectionMaps field = correctionMaps(cam, rays, view.size, FieldLayout{2, offset});
    // Same full-frame pixels; the sampling maps hold v_field = (v_full - offset) / 2.
    EXPECT_EQ(cv::norm(field.full_y, full.full_y, cv::NORM_INF), 0);
    cv::Mat fx, fy;
    cv::convertMaps(field.map1, field.map2, fx, fy, CV_32FC1);
    for (int v = 0; v < 80; v += 7) {
      for (int u = 0; u < 100; u += 9) {
        EXPECT_NEAR(fy.at<float>(v, u), (full.full_y.at<float>(v, u) - offset) / 2, 1.0 / 32 + 1e-4);
        EXPECT_NEAR(fx.at<float>(v, u), full.full_x.at<float>(v, u), 1.0 / 32 + 1e-4);
      }
    }
    // Resampling a field of a vertical ramp (4 x the full-frame row) gives the full
    // frame's value: half a row off would be 2 away.
    cv::Mat ramp(480, 480, CV_16UC1);
    for (int r = 0; r < 480; ++r) ramp.row(r).setTo(4 * r);
    const Fields f = splitMixedFrame(makeMixedFrame(ramp, ramp), false);
    const cv::Mat out = applyCorrection(offset == 0 ? f.left : f.right, field);
    for (int v = 5; v < 80; v += 11) {
      EXPECT_NEAR(out.at<unsigned short>(v, 50), 4 * full.full_y.at<float>(v, 50), 0.6) << v;
    }
  }
}

TEST(MixedFrame, FieldShownAtFullSizeKeepsFullFrameRows) {
  // A full image whose row v holds 10 v: each field stretched back holds 10 v again,
  // inside the rows the field covers (clamped beyond).
  cv::Mat full(12, 5, CV_32FC1);
  for (int v = 0; v < full.rows; ++v) full.row(v).setTo(10.0 * v);
  const Fields f = splitMixedFrame(full, false);
  for (bool left : {true, false}) {
    const FieldLayout layout = fieldLayout(left, false);
    const cv::Mat back = fieldToFullFrame(left ? f.left : f.right, layout, full.rows);
    ASSERT_EQ(back.size(), full.size());
    for (int v = 0; v < full.rows; ++v) {
      const double expected = 10.0 * std::clamp(v, layout.row_offset, full.rows - 2 + layout.row_offset);
      EXPECT_NEAR(back.at<float>(v, 2), expected, 1e-4) << (left ? "left" : "right") << " row " << v;
    }
  }
  EXPECT_THROW(fieldToFullFrame(cv::Mat(), FieldLayout{2, 0}, 4), InputError);
}

}  // namespace
}  // namespace fslab
