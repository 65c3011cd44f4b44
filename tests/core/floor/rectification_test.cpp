// Floor-plane rectification geometry against the floor-plane rectification paper's Table 2 and the conditions of
// section III.B.
#include "core/floor/rectification.h"

#include <algorithm>
#include <cstdio>
#include <tuple>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/synth/scene.h"
#include "core/util/error.h"
#include "tests/support/input_error.h"

namespace fslab {
namespace {

FloorParams paperParams() {
  FloorParams p;
  p.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  p.height_resolution = 0.02;
  p.patch_size = 31;
  return p;
}

struct Table2Row {
  Eigen::Vector3d left, right;  // Table 1 optical centres
  double psize_mm;
  int width, height;
};

// Table 1 positions, Table 2 psize and rectified sizes.
const Table2Row kTable2[] = {
    {{-0.243, 1.205, -1.839}, {-0.396, 1.213, -1.832}, 2.59, 707, 850},
    {{-0.240, 1.204, -1.626}, {-0.394, 1.212, -1.619}, 2.60, 699, 842},
    {{-0.251, 1.209, -1.427}, {-0.404, 1.206, -1.422}, 2.57, 675, 827},
};

TEST(FloorRectification, ReproducesTable2) {
  for (const Table2Row& row : kTable2) {
    const FloorRectification rect(row.left, row.right, paperParams());
    EXPECT_NEAR(rect.psize() * 1000.0, row.psize_mm, 0.005 * row.psize_mm);
    EXPECT_NEAR(rect.width(), row.width, 0.01 * row.width);
    EXPECT_NEAR(rect.height(), row.height, 0.01 * row.height);
  }
}

TEST(FloorRectification, AxesFollowTheSpec) {
  const FloorRectification rect(kTable2[0].left, kTable2[0].right, paperParams());
  // +u from the right optical centre's side toward the left one's, on Y = 0.
  EXPECT_GT(rect.ex().dot(kTable2[0].left - kTable2[0].right), 0.0);
  EXPECT_NEAR(rect.ex().y(), 0.0, 1e-12);
  EXPECT_NEAR(rect.ex().norm(), 1.0, 1e-12);
  // +v = (+u) x (0, 1, 0).
  EXPECT_LT((rect.ey() - rect.ex().cross(Eigen::Vector3d::UnitY())).norm(), 1e-12);
  // The x axis lies in the plane through LCp, RCp and Op.
  const Eigen::Vector3d n = (kTable2[0].right - kTable2[0].left).cross(rect.origin() - kTable2[0].left);
  EXPECT_NEAR(n.normalized().dot(rect.ex()), 0.0, 1e-12);
}

TEST(FloorRectification, PixelOfInvertsFloorPoint) {
  for (const Table2Row& row : kTable2) {
    const FloorRectification rect(row.left, row.right, paperParams());
    for (double u : {0.0, 100.5, 350.0, 700.0}) {
      for (double v : {0.0, 211.25, 849.0}) {
        const Eigen::Vector3d q = rect.floorPoint(u, v);
        EXPECT_NEAR(q.y(), 0.0, 1e-12);
        const Eigen::Vector2d uv = rect.pixelOf(q);
        EXPECT_NEAR(uv.x(), u, 1e-8);
        EXPECT_NEAR(uv.y(), v, 1e-8);
      }
    }
  }
}

// Condition 1: a 3D point's central projections onto the floor from LCp and RCp fall in
// the same row (rows fan out for pose 3, whose baseline is not horizontal). Condition 5:
// one pixel of disparity is height_resolution at Op.
TEST(FloorRectification, SameRowAndDisparityScale) {
  for (const Table2Row& row : kTable2) {
    const FloorRectification rect(row.left, row.right, paperParams());
    auto project = [](const Eigen::Vector3d& c, const Eigen::Vector3d& p) {
      return Eigen::Vector3d(c + (c.y() / (c.y() - p.y())) * (p - c));
    };
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(-0.9, 0.15, -1.8), Eigen::Vector3d(0.2, 0.07, 0.0),
                                     Eigen::Vector3d(-0.4, 0.2, -1.0), Eigen::Vector3d(-1.1, -0.1, -0.3)}) {
      const Eigen::Vector2d l = rect.pixelOf(project(row.left, p));
      const Eigen::Vector2d r = rect.pixelOf(project(row.right, p));
      EXPECT_NEAR(l.y(), r.y(), 1e-7) << p.transpose();
      // Positive disparity above the floor, negative below.
      EXPECT_EQ(r.x() - l.x() > 0, p.y() > 0) << p.transpose();
    }
    const Eigen::Vector3d raised = rect.origin() + Eigen::Vector3d(0, 0.02, 0);
    const double disparity = rect.pixelOf(project(row.right, raised)).x() - rect.pixelOf(project(row.left, raised)).x();
    // Not exactly 1: the raised point's projections lie on a row a hair off y' = 0.
    EXPECT_NEAR(disparity, 1.0, 1e-6);
  }
}

TEST(FloorRectification, ColumnsStayParallelRowsFan) {
  const Table2Row& row = kTable2[2];  // the rolled pose
  const FloorRectification rect(row.left, row.right, paperParams());
  // Columns: moving down a column moves along ey.
  const Eigen::Vector3d col = rect.floorPoint(300, 600) - rect.floorPoint(300, 100);
  EXPECT_NEAR(col.normalized().dot(rect.ey()), 1.0, 1e-12);
  // Rows: the direction changes with v.
  const Eigen::Vector3d top = (rect.floorPoint(600, 0) - rect.floorPoint(0, 0)).normalized();
  const Eigen::Vector3d bottom = (rect.floorPoint(600, 800) - rect.floorPoint(0, 800)).normalized();
  EXPECT_GT(std::acos(std::min(1.0, top.dot(bottom))), 1e-4);
}

TEST(FloorRectification, RejectsDegenerateGeometry) {
  FloorParams p = paperParams();
  EXPECT_THROW(FloorRectification(Eigen::Vector3d(0, 0.1, 0), Eigen::Vector3d(0.15, 0.1, 0), p), InputError);
  EXPECT_THROW(FloorRectification(Eigen::Vector3d(0, 1.2, 0), Eigen::Vector3d(0, 1.4, 0), p), InputError);
  p.height_resolution = 0.0;
  EXPECT_THROW(FloorRectification(kTable2[0].left, kTable2[0].right, p), InputError);
  p = paperParams();
  p.height_resolution = 1e-6;  // absurd image size
  EXPECT_THROW(FloorRectification(kTable2[0].left, kTable2[0].right, p), InputError);
}

// The message names the keys that make the image too large and the limit (it blamed
// height_resolution alone, also for a huge width or patch_size).
TEST(FloorRectification, ATooLargeImageNamesTheTargetAreaAndTheLimit) {
  FloorParams p = paperParams();
  p.target_area.width = 100.0;  // about 38 600 px at Table 2's 2.59 mm
  const std::string e =
      testing::errorOf([&] { FloorRectification(kTable2[0].left, kTable2[0].right, p); });
  EXPECT_THAT(e, ::testing::StartsWith("target_area: its rectified image would be "));
  EXPECT_THAT(e, ::testing::HasSubstr(" px, more than the limit of 20000 px a side: target_area.width 100 m and "
                                      "length 2 m at a pixel size of 0.0025"));
  EXPECT_THAT(e, ::testing::EndsWith("m (from height_resolution 0.02 m); make the target area smaller or "
                                     "height_resolution larger"));
}

}  // namespace
}  // namespace fslab

namespace fslab {
namespace {

// The interpolated maps (MapGrid's default) against the exact ones (step 1) on every
// built-in scene's rig, its truth area as the target area, and a mask over part of the
// left image: where both are valid the map entries differ by at most max_error px;
// validity differs only where the exact position lies within max_error of the image
// border or of the edge of a masked pixel (so interpolation may flip it).
TEST(RectificationMaps, InterpolatedMapsMatchExactMapsWithinTheBound) {
  const MapGrid grid;
  for (const std::string& name : builtinSceneNames()) {
    const Scene scene = builtinScene(name);
    RigCamera left = scene.rig.left(), right = scene.rig.right();
    left.mask = cv::Mat(left.height, left.width, CV_8U, cv::Scalar(255));
    cv::circle(left.mask, {left.width / 3, left.height / 2}, left.width / 9, cv::Scalar(0), cv::FILLED);
    FloorParams params;
    params.target_area = TargetArea{Eigen::Vector3d(scene.truth_area.x, 0.0, scene.truth_area.z),
                                    scene.truth_area.width, scene.truth_area.length, 0.0};
    params.height_resolution = name == "floor" ? 0.02 : 0.1;  // road scenes: ~1000 px a side
    params.patch_size = 31;
    const FloorRectification rect(left.pose->position, right.pose->position, params);
    const RectificationMaps exact = buildRectificationMaps(rect, left, right, MapGrid{1, 0.0});
    const RectificationMaps fast = buildRectificationMaps(rect, left, right, grid);
    double worst = 0;
    long compared = 0, flipped = 0;
    for (const auto& [cam, em, fm, ev, fv] :
         {std::tuple{&left, &exact.left_map, &fast.left_map, &exact.left_valid, &fast.left_valid},
          std::tuple{&right, &exact.right_map, &fast.right_map, &exact.right_valid, &fast.right_valid}}) {
      for (int v = 0; v < rect.height(); ++v)
        for (int u = 0; u < rect.width(); ++u) {
          const bool e = ev->at<uchar>(v, u) != 0, f = fv->at<uchar>(v, u) != 0;
          const cv::Vec2f a = em->at<cv::Vec2f>(v, u), b = fm->at<cv::Vec2f>(v, u);
          if (e && f) {
            worst = std::max(worst, double(cv::norm(a - b)));
            ++compared;
            continue;
          }
          if (e == f) continue;
          ++flipped;
          // A flip needs the exact position within the bound of a border or a pixel edge.
          const cv::Vec2f p = e ? a : b;  // where valid: exact, else the interpolated one
          const double to_edge = std::min({std::abs(p[0] - std::round(p[0])), std::abs(p[1] - std::round(p[1])),
                                           std::abs(p[0]), std::abs(p[1]), std::abs(p[0] - (cam->width - 1)),
                                           std::abs(p[1] - (cam->height - 1))});
          EXPECT_LE(to_edge, 1.1 * grid.max_error) << name << " at " << u << "," << v;
        }
    }
    std::printf("%s: %dx%d, %ld compared, worst %.5f px, %ld flipped\n", name.c_str(), rect.width(), rect.height(),
                compared, worst, flipped);
    EXPECT_GT(compared, 10000) << name;
    // The bound is checked at each cell's centre and edge midpoints; elsewhere in a cell
    // the error can exceed it a little; measured with the default grid (6 px, 0.02 px):
    // floor 0.0158 px, road 0.0139 px, no cell projected pixel by pixel.
    EXPECT_LE(worst, 1.1 * grid.max_error) << name;
    EXPECT_LE(flipped, compared / 10000) << name;
    EXPECT_EQ(cv::countNonZero(exact.in_target != fast.in_target), 0) << name;
  }
}

}  // namespace
}  // namespace fslab
