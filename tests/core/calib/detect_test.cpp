// Detection in rendered fisheye images with known geometry: the image circle of a 200
// degree lens, checkerboard corners from the centre to past 90 degrees off the axis, and
// ChArUco corners, each against the true projections; implausible grids rejected.
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/calib/detect.h"
#include "core/io/landmarks.h"
#include "core/util/error.h"
#include "tests/core/calib/synthetic_views.h"

namespace fslab {
namespace {

// Board drawing -> board plane: texture pixel = tex_from_board * (x, y, 1) (pixel-centre
// coordinates, metres in).
struct Texture {
  cv::Mat grey;  // CV_8U
  Eigen::Matrix<double, 2, 3> tex_from_board;
};

double sample(const cv::Mat& t, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= t.cols || y0 + 1 >= t.rows) return 90.0;
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int xx, int yy) { return static_cast<double>(t.at<uchar>(yy, xx)); };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) + fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

// Renders the textured board seen by `cam` (3 x 3 samples per pixel); outside the field
// of view black, elsewhere grey 90.
cv::Mat render(const CameraModel& cam, const Eigen::Vector2i& size, const Texture& tex,
               const std::array<double, 6>& pose) {
  double Rd[9];
  ceres::AngleAxisToRotationMatrix(pose.data(), Rd);
  const Eigen::Map<const Eigen::Matrix3d> R(Rd);
  const Eigen::Vector3d t(pose[3], pose[4], pose[5]), n = R.col(2);
  cv::Mat img(size.y(), size.x(), CV_8U);
  for (int v = 0; v < size.y(); ++v) {
    for (int u = 0; u < size.x(); ++u) {
      double sum = 0.0;
      for (int s = 0; s < 9; ++s) {
        const Eigen::Vector2d px(u + ((s % 3) - 1) / 3.0, v + ((s / 3) - 1) / 3.0);
        Eigen::Vector3d ray;
        if (!cam.unproject(px, &ray)) continue;  // black
        const double den = n.dot(ray);
        const double dist = den != 0.0 ? n.dot(t) / den : -1.0;
        if (!(dist > 0.0)) {
          sum += 90.0;
          continue;
        }
        const Eigen::Vector3d b = R.transpose() * (dist * ray - t);
        const Eigen::Vector2d tp = tex.tex_from_board * Eigen::Vector3d(b.x(), b.y(), 1.0);
        sum += sample(tex.grey, tp.x(), tp.y());
      }
      img.at<uchar>(v, u) = cv::saturate_cast<uchar>(sum / 9.0);
    }
  }
  if (const char* dir = std::getenv("FSLAB_DEBUG_DIR")) {  // to look at the renders
    static int n = 0;
    cv::imwrite(std::string(dir) + "/render_" + std::to_string(n++) + ".png", img);
  }
  return img;
}

constexpr int kPx = 40;  // texture pixels per square

Texture checkerboard(int cols, int rows, double square_m) {
  const int m = kPx;  // white margin
  Texture t;
  t.grey = cv::Mat((rows + 1) * kPx + 2 * m, (cols + 1) * kPx + 2 * m, CV_8U, cv::Scalar(235));
  for (int sy = 0; sy <= rows; ++sy)
    for (int sx = 0; sx <= cols; ++sx)
      if ((sx + sy) % 2 == 0) t.grey(cv::Rect(m + sx * kPx, m + sy * kPx, kPx, kPx)).setTo(20);
  // The first inner corner is at the pixel boundary m + kPx, i.e. coordinate m + kPx - 0.5.
  t.tex_from_board << kPx / square_m, 0, m + kPx - 0.5, 0, kPx / square_m, m + kPx - 0.5;
  return t;
}

CameraModel lens200() {  // equidistant, 200 degrees, image circle radius 270 * 1.745 = 471 px
  CameraModel m;
  m.type = ModelType::kEquidistant;
  m.fx = m.fy = 270.0;
  m.cx = 500.3, m.cy = 498.6;
  m.max_fov_deg = 200.0;
  return m;
}

const Eigen::Vector2i kSize(1000, 1000);

// The board (cols x rows inner corners) centred at incidence theta_deg, azimuth 30 deg,
// facing the camera with a tilt.
std::array<double, 6> poseAt(double theta_deg, int cols, int rows, double square, double dist = 0.45) {
  const double th = theta_deg * M_PI / 180.0, ph = 30.0 * M_PI / 180.0;
  const Eigen::Vector3d dir(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir).toRotationMatrix() *
                            Eigen::AngleAxisd(0.35, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  return testing::boardPose(dist * dir, R, Eigen::Vector3d(0.5 * (cols - 1) * square, 0.5 * (rows - 1) * square, 0));
}

TEST(Detect, ImageCircleOfA200DegreeLens) {
  const CameraModel cam = lens200();
  const cv::Mat img = render(cam, kSize, checkerboard(8, 6, 0.03), poseAt(30, 8, 6, 0.03));
  const auto circle = detectImageCircle(img);
  ASSERT_TRUE(circle);
  EXPECT_NEAR(circle->centre.x(), cam.cx, 1.0);
  EXPECT_NEAR(circle->centre.y(), cam.cy, 1.0);
  EXPECT_NEAR(circle->radius, cam.fx * cam.maxTheta(), 1.5);
  EXPECT_GT(circle->arc_deg, 300.0);
  // A lens whose circle covers the sensor: no circle.
  cv::Mat bright(400, 600, CV_8U, cv::Scalar(150));
  cv::randu(bright, 60, 220);
  EXPECT_FALSE(detectImageCircle(bright));
}

TEST(Detect, CheckerboardFromCentreToPast90Degrees) {
  const CameraModel cam = lens200();
  const BoardSpec board = BoardSpec::parse("checkerboard:8x6:0.03");
  const Texture tex = checkerboard(8, 6, 0.03);
  for (double theta : {0.0, 45.0, 75.0, 84.0}) {
    SCOPED_TRACE("board at " + std::to_string(theta) + " deg");
    const auto pose = poseAt(theta, 8, 6, 0.03, theta > 80 ? 0.7 : 0.45);
    const BoardDetection d = detectBoard(render(cam, kSize, tex, pose), board);
    ASSERT_TRUE(d.found) << d.reason;
    ASSERT_EQ(d.pixels.size(), 48u);
    // The grid may be numbered from either end (180-degree ambiguity).
    double err[2] = {0, 0};
    for (int k = 0; k < 48; ++k) {
      for (int flip = 0; flip < 2; ++flip) {
        Eigen::Vector2d truth;
        ASSERT_TRUE(projectBoardPoint(cam, pose, board.cornerPoint(flip ? 47 - k : k), &truth));
        err[flip] = std::max(err[flip], (d.pixels[k] - truth).norm());
      }
    }
    EXPECT_LT(std::min(err[0], err[1]), 0.35);
  }
}

TEST(Detect, CharucoInAFisheyeImage) {
  const CameraModel cam = lens200();
  const BoardSpec board = BoardSpec::parse("charuco:7x5:0.04:0.03:DICT_5X5_100");
  // OpenCV's drawing (4.6): corner id y * (cols - 1) + x at ((x + 1), (y + 1)) squares
  // from the drawing's top-left, x right, y down.
  const int m = kPx;
  const auto dict = cv::aruco::getPredefinedDictionary(*arucoDictionaryFromName("DICT_5X5_100"));
  const auto cb = cv::aruco::CharucoBoard::create(7, 5, 0.04f, 0.03f, dict);
  Texture tex;
  cb->draw(cv::Size(7 * kPx * 2 + 2 * m, 5 * kPx * 2 + 2 * m), tex.grey, m, 1);
  const double ppm = 2 * kPx / 0.04;  // 80 texture px per square
  // Our board (0, 0) = OpenCV corner id 0, one square (80 texture px) in from the top-left.
  tex.tex_from_board << ppm, 0, m + 2 * kPx - 0.5, 0, ppm, m + 2 * kPx - 0.5;
  for (double theta : {0.0, 55.0}) {
    SCOPED_TRACE("board at " + std::to_string(theta) + " deg");
    const auto pose = poseAt(theta, 6, 4, 0.04, 0.2);
    const BoardDetection d = detectBoard(render(cam, kSize, tex, pose), board);
    ASSERT_TRUE(d.found) << d.reason;
    EXPECT_GE(d.ids.size(), 18u);
    double worst = 0.0;
    for (size_t i = 0; i < d.ids.size(); ++i) {
      Eigen::Vector2d truth;
      ASSERT_TRUE(projectBoardPoint(cam, pose, board.cornerPoint(d.ids[i]), &truth));
      worst = std::max(worst, (d.pixels[i] - truth).norm());
    }
    EXPECT_LT(worst, 0.5);
  }
}

TEST(Detect, ImplausibleGridsAreRejected) {
  std::vector<Eigen::Vector2d> grid;
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) grid.emplace_back(100 + 30 * x + 0.5 * y * y, 80 + 28 * y + 0.3 * x);
  EXPECT_EQ(checkGrid(grid, 8, 6, {}), "");
  auto swapped = grid;
  std::swap(swapped[10], swapped[11]);
  EXPECT_NE(checkGrid(swapped, 8, 6, {}), "");
  auto jumped = grid;
  jumped[20] += Eigen::Vector2d(25, 0);
  EXPECT_NE(checkGrid(jumped, 8, 6, {}), "");
  // No board at all.
  cv::Mat noise(120, 160, CV_8U);  // small: the detectors search noise slowly
  cv::randu(noise, 0, 255);
  EXPECT_FALSE(detectBoard(noise, BoardSpec::parse("checkerboard:8x6:0.03")).found);
  EXPECT_THROW(BoardSpec::parse("checkerboard:8:0.03"), InputError);
  EXPECT_THROW(BoardSpec::parse("charuco:7x5:0.04:0.05:DICT_5X5_100"), InputError);
}

}  // namespace
}  // namespace fslab
