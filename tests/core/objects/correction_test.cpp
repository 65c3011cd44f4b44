// Correction images: the latitude-longitude rectification puts a scene point on the same
// row of both rectified images with disparity >= 0 (exactly, for cameras that are not
// parallel too), its pixel maps back into each fisheye image where the camera model
// projects the point, and a perspective view samples the fisheye image where a pinhole
// with the same rays would.
#include "core/objects/correction.h"

#include <random>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace fslab {
namespace {

RigCamera camera(const std::string& name, double x, const Eigen::Quaterniond& q, double fov = 170) {
  RigCamera c;
  c.name = name;
  c.width = c.height = 960;
  c.model.type = ModelType::kEquidistant;
  c.model.fx = c.model.fy = 479.5 / (fov / 2 * M_PI / 180);
  c.model.cx = c.model.cy = 479.5;
  c.model.max_fov_deg = fov;
  c.pose = Pose{Eigen::Vector3d(x, 4.0, 0.0), q};
  return c;
}

const Eigen::Quaterniond kDown(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));

// Bilinear lookup of a CV_32FC1 map at a rectified pixel.
double at(const cv::Mat& m, double u, double v) {
  const int iu = static_cast<int>(u), iv = static_cast<int>(v);
  const double a = u - iu, b = v - iv;
  return (1 - a) * (1 - b) * m.at<float>(iv, iu) + a * (1 - b) * m.at<float>(iv, iu + 1) +
         (1 - a) * b * m.at<float>(iv + 1, iu) + a * b * m.at<float>(iv + 1, iu + 1);
}

class LonglatTest : public ::testing::TestWithParam<double> {};  // right camera's toe-in, deg

TEST_P(LonglatTest, PointsShareRowsAndMapBackIntoTheFisheyeImages) {
  const double toe = GetParam() * M_PI / 180;
  const RigCamera left = camera("left", -0.25, kDown);
  const RigCamera right = camera("right", 0.25,
      (Eigen::Quaterniond(Eigen::AngleAxisd(toe, Eigen::Vector3d::UnitY())) * kDown).normalized());
  const LonglatRectification rect(left, right, 1.0, 0.0);
  EXPECT_EQ(rect.width(), 961);
  EXPECT_EQ(rect.height(), 961);
  const Eigen::Matrix3Xd rays = rect.raysInWorld();
  const cv::Size size(rect.width(), rect.height());
  const CorrectionMaps ml = correctionMaps(left, rays, size), mr = correctionMaps(right, rays, size);

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xz(-8, 8), y(0, 2.5);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(xz(rng), y(rng), xz(rng));
    const Eigen::Vector2d pl = rect.pixelOfWorldRay(p - rect.leftCenter());
    const Eigen::Vector2d pr = rect.pixelOfWorldRay(p - rect.rightCenter());
    EXPECT_NEAR(pl.y(), pr.y(), 1e-9);   // epipolar rows
    EXPECT_GE(pl.x() - pr.x(), -1e-9);   // disparity >= 0
    if (pl.x() < 1 || pr.x() < 1 || pl.x() > size.width - 2 || pl.y() < 1 || pl.y() > size.height - 2) continue;
    if (!ml.valid.at<unsigned char>(int(pl.y()), int(pl.x())) ||
        !mr.valid.at<unsigned char>(int(pr.y()), int(pr.x())) ||
        !ml.valid.at<unsigned char>(int(pl.y()) + 1, int(pl.x()) + 1) ||
        !mr.valid.at<unsigned char>(int(pr.y()) + 1, int(pr.x()) + 1)) continue;
    Eigen::Vector2d fl, fr;
    ASSERT_TRUE(left.model.project(left.pose->camFromWorld(p), &fl));
    ASSERT_TRUE(right.model.project(right.pose->camFromWorld(p), &fr));
    // Bilinear interpolation of the maps: within a small fraction of a pixel.
    EXPECT_NEAR(at(ml.full_x, pl.x(), pl.y()), fl.x(), 0.05);
    EXPECT_NEAR(at(ml.full_y, pl.x(), pl.y()), fl.y(), 0.05);
    EXPECT_NEAR(at(mr.full_x, pr.x(), pr.y()), fr.x(), 0.05);
    EXPECT_NEAR(at(mr.full_y, pr.x(), pr.y()), fr.y(), 0.05);
    // And the ray of the rectified pixel is the ray to the point.
    EXPECT_LT((rect.rayInWorld(pl.x(), pl.y()) - (p - rect.leftCenter()).normalized()).norm(), 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

INSTANTIATE_TEST_SUITE_P(ToeIn, LonglatTest, ::testing::Values(0.0, 2.0));

TEST(Longlat, KeepsTheWholeFieldOfViewOfA214DegreeLens) {
  const RigCamera left = camera("left", -0.25, kDown, 214), right = camera("right", 0.25, kDown, 214);
  const LonglatRectification rect(left, right, 1.0, 0.0);
  // Rows reach beta = +-107 degrees: a ray 105 degrees off the axis, across the
  // baseline, lies inside the rectified image and is seen by the left camera.
  const Eigen::Vector3d ray_cam(0, std::sin(105 * M_PI / 180), std::cos(105 * M_PI / 180));
  const Eigen::Vector2d px = rect.pixelOfWorldRay(left.pose->rayToWorld(ray_cam));
  ASSERT_GE(px.y(), 0);
  ASSERT_LT(px.y(), rect.height());
  const CorrectionMaps ml = correctionMaps(left, rect.raysInWorld(), {rect.width(), rect.height()});
  EXPECT_TRUE(ml.valid.at<unsigned char>(int(std::lround(px.y())), int(std::lround(px.x()))));
}

// The triangulation tabulates the sines and cosines of longitude and latitude: the
// same rays, bit for bit, as rayInWorld(u, v) (so the point cloud is unchanged).
TEST(Longlat, RaysFromTabulatedAnglesAreIdentical) {
  const RigCamera left = camera("left", -0.25, kDown, 170), right = camera("right", 0.25, kDown, 170);
  const LonglatRectification rect(left, right, 1.0, 0.0);
  for (int v = 0; v < rect.height(); v += 37) {
    for (int u = 0; u < rect.width(); u += 29) {
      for (const float d : {0.0f, 3.25f, 17.6f}) {
        const double lon = rect.longitude(u - d), lat = rect.latitude(v);
        const Eigen::Vector3d a = rect.rayInWorld(u - d, v);
        const Eigen::Vector3d b = rect.rayInWorld(std::sin(lon), std::cos(lon), std::sin(lat), std::cos(lat));
        ASSERT_EQ(a, b) << u << " " << v << " " << d;
      }
    }
  }
}

TEST(Perspective, SamplesWhereThePinholeRaysLand) {
  const RigCamera left = camera("left", 0, kDown);
  PerspectiveView view;
  view.world_from_view = left.pose->orientation.toRotationMatrix();  // along the optical axis
  view.focal_px = 200;
  view.size = {320, 240};
  const CorrectionMaps m = correctionMaps(left, view.raysInWorld(), view.size);
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{0, 0}, {160, 120}, {300, 20}, {10, 230}}) {
    const Eigen::Vector3d ray((u - 159.5) / 200, (v - 119.5) / 200, 1);
    Eigen::Vector2d px;
    ASSERT_TRUE(left.model.project(ray, &px));
    EXPECT_NEAR(m.full_x.at<float>(v, u), px.x(), 1e-3);
    EXPECT_NEAR(m.full_y.at<float>(v, u), px.y(), 1e-3);
  }
  // An image that is u + v in the fisheye image reads back as the map's u + v.
  cv::Mat ramp(960, 960, CV_8UC1);
  for (int r = 0; r < 960; ++r)
    for (int c = 0; c < 960; ++c) ramp.at<unsigned char>(r, c) = static_cast<unsigned char>((r + c) / 8);
  const cv::Mat out = applyCorrection(ramp, m);
  EXPECT_NEAR(out.at<unsigned char>(120, 160), (m.full_x.at<float>(120, 160) + m.full_y.at<float>(120, 160)) / 8, 1.0);
}

TEST(Correction, CameraWithoutPoseIsAnInputError) {
  RigCamera left = camera("left", -0.25, kDown), right = camera("right", 0.25, kDown);
  right.pose.reset();
  EXPECT_THROW(LonglatRectification(left, right, 1.0, 0.0), InputError);
}

}  // namespace
}  // namespace fslab
