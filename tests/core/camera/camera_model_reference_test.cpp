// Every model against its reference on the same points: OpenCV where OpenCV has the
// model (cv::fisheye, cv::omnidir), the papers' closed forms written out here for double
// sphere and EUCM, and OCamCalib's cam2world / world2cam for ocam.
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "tests/core/camera/test_models.h"

namespace fslab {
namespace {

using testing::angleBetween;
using testing::kDeg;
using testing::rayAt;

std::vector<Eigen::Vector3d> rayGrid(double max_theta, int n_theta, int n_phi) {
  std::vector<Eigen::Vector3d> rays;
  for (int i = 0; i <= n_theta; ++i) {
    for (int j = 0; j < n_phi; ++j) {
      rays.push_back(rayAt(max_theta * i / n_theta, 2 * M_PI * (j + 0.25) / n_phi));
    }
  }
  return rays;
}

cv::Matx33d cameraMatrix(const CameraModel& m) {
  return cv::Matx33d(m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
}

TEST(KannalaBrandtReference, EqualsOpenCvFisheye) {
  for (const CameraModel& m : testing::realisticModels(ModelType::kKannalaBrandt)) {
    // cv::fisheye projects through x / z (theta < 90 deg) and undistorts only while the
    // distorted angle is below 90 deg.
    const auto rays = rayGrid(std::min(88 * kDeg, m.maxTheta()), 88, 36);
    std::vector<cv::Point3d> object;
    for (const auto& r : rays) object.emplace_back(r.x() * 2, r.y() * 2, r.z() * 2);
    std::vector<cv::Point2d> image, undistorted;
    const cv::Vec4d D(m.coeffs[0], m.coeffs[1], m.coeffs[2], m.coeffs[3]);
    cv::fisheye::projectPoints(object, image, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                               cameraMatrix(m), D);
    cv::fisheye::undistortPoints(image, undistorted, cameraMatrix(m), D);
    double worst_px = 0, worst_rad = 0;
    size_t compared = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      Eigen::Vector2d px;
      ASSERT_TRUE(m.project(2 * rays[i], &px));
      worst_px = std::max(worst_px, (px - Eigen::Vector2d(image[i].x, image[i].y)).norm());
      Eigen::Vector3d ray;
      ASSERT_TRUE(m.unproject(Eigen::Vector2d(image[i].x, image[i].y), &ray));
      // OpenCV clamps the distorted angle theta_d = g(theta) to 90 deg before inverting.
      const double theta = std::acos(rays[i].z()), t2 = theta * theta;
      const double theta_d =
          theta * (1 + t2 * (D[0] + t2 * (D[1] + t2 * (D[2] + t2 * D[3]))));
      if (theta_d > 89 * kDeg) continue;
      ++compared;
      const Eigen::Vector3d cv_ray(undistorted[i].x, undistorted[i].y, 1.0);
      worst_rad = std::max(worst_rad, angleBetween(ray, cv_ray));
    }
    EXPECT_GT(compared, rays.size() * 3 / 4);
    EXPECT_LE(worst_px, 1e-6);
    EXPECT_LE(worst_rad, 1e-9);
  }
}

TEST(MeiReference, EqualsOpenCvOmnidir) {
  for (const CameraModel& m : testing::realisticModels(ModelType::kMei)) {
    const auto rays = rayGrid(m.maxTheta() * (1 - 1e-9), 100, 36);  // past 90 deg: xi > 1
    cv::Mat object(1, static_cast<int>(rays.size()), CV_64FC3);
    for (size_t i = 0; i < rays.size(); ++i) {
      object.at<cv::Vec3d>(0, static_cast<int>(i)) = cv::Vec3d(rays[i].x(), rays[i].y(), rays[i].z());
    }
    const cv::Mat K(cameraMatrix(m)), D = (cv::Mat_<double>(1, 4) << m.coeffs[0], m.coeffs[1],
                                           m.coeffs[2], m.coeffs[3]);
    cv::Mat image, undistorted;
    cv::omnidir::projectPoints(object, image, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, m.xi, D);
    cv::omnidir::undistortPoints(image, undistorted, K, D, cv::Mat(1, 1, CV_64F, cv::Scalar(m.xi)),
                                 cv::Mat::eye(3, 3, CV_64F));
    // omnidir::undistortPoints (R = I) returns the undistorted ray as a point on a plane:
    // on Mei's unit plane, (X, Y) / (Z + xi), in the sources we read; Debian's OpenCV 4.6
    // returns (X, Y) / Z. Both are checked; one of them must hold on every point.
    double worst_px = 0, worst_mei = 0, worst_perspective = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      const cv::Vec2d cv_px = image.at<cv::Vec2d>(0, static_cast<int>(i));
      Eigen::Vector2d px;
      ASSERT_TRUE(m.project(rays[i], &px));
      worst_px = std::max(worst_px, (px - Eigen::Vector2d(cv_px[0], cv_px[1])).norm());
      Eigen::Vector3d ray;
      ASSERT_TRUE(m.unproject(Eigen::Vector2d(cv_px[0], cv_px[1]), &ray));
      const cv::Vec2d cv_u = undistorted.at<cv::Vec2d>(0, static_cast<int>(i));
      const Eigen::Vector2d cv_plane(cv_u[0], cv_u[1]);
      const Eigen::Vector2d mei_plane = ray.head<2>() / (ray.z() + m.xi);
      worst_mei = std::max(worst_mei, (mei_plane - cv_plane).norm());
      if (ray.z() > std::cos(89 * kDeg)) {
        worst_perspective = std::max(
            worst_perspective, angleBetween(ray, Eigen::Vector3d(cv_u[0], cv_u[1], 1.0)));
      }
    }
    EXPECT_LE(worst_px, 1e-6);
    EXPECT_LE(std::min(worst_mei, worst_perspective), 1e-9)
        << "unit plane " << worst_mei << ", perspective " << worst_perspective;
  }
}

// Usenko, Demmel, Cremers 2018, "The Double Sphere Camera Model": projection with d1, d2
// and the closed-form unprojection through mz.
Eigen::Vector2d dsProjectPaper(const CameraModel& m, const Eigen::Vector3d& p) {
  const double d1 = p.norm();
  const double zs = m.xi * d1 + p.z();
  const double d2 = std::sqrt(p.x() * p.x() + p.y() * p.y() + zs * zs);
  const double den = m.alpha * d2 + (1 - m.alpha) * zs;
  return {m.fx * p.x() / den + m.cx, m.fy * p.y() / den + m.cy};
}

Eigen::Vector3d dsUnprojectPaper(const CameraModel& m, const Eigen::Vector2d& px) {
  const double mx = (px.x() - m.cx) / m.fx, my = (px.y() - m.cy) / m.fy;
  const double r2 = mx * mx + my * my;
  const double a = m.alpha;
  const double mz = (1 - a * a * r2) / (a * std::sqrt(1 - (2 * a - 1) * r2) + 1 - a);
  const double k = (mz * m.xi + std::sqrt(mz * mz + (1 - m.xi * m.xi) * r2)) / (mz * mz + r2);
  return Eigen::Vector3d(k * mx, k * my, k * mz - m.xi);
}

// Khomutenko, Garcia, Martinet 2016, "An Enhanced Unified Camera Model".
Eigen::Vector2d eucmProjectPaper(const CameraModel& m, const Eigen::Vector3d& p) {
  const double d = std::sqrt(m.beta * (p.x() * p.x() + p.y() * p.y()) + p.z() * p.z());
  const double den = m.alpha * d + (1 - m.alpha) * p.z();
  return {m.fx * p.x() / den + m.cx, m.fy * p.y() / den + m.cy};
}

Eigen::Vector3d eucmUnprojectPaper(const CameraModel& m, const Eigen::Vector2d& px) {
  const double mx = (px.x() - m.cx) / m.fx, my = (px.y() - m.cy) / m.fy;
  const double r2 = mx * mx + my * my;
  const double a = m.alpha, b = m.beta;
  const double mz = (1 - b * a * a * r2) / (a * std::sqrt(1 - (2 * a - 1) * b * r2) + 1 - a);
  return Eigen::Vector3d(mx, my, mz).normalized();
}

template <class Project, class Unproject>
void expectEqualsPaper(ModelType type, Project paper_project, Unproject paper_unproject) {
  for (CameraModel m : testing::realisticModels(type)) {
    double worst_px = 0, worst_rad = 0;
    for (const auto& ray : rayGrid(m.maxTheta() * (1 - 1e-9), 120, 36)) {
      Eigen::Vector2d px;
      ASSERT_TRUE(m.project(3 * ray, &px));
      worst_px = std::max(worst_px, (px - paper_project(m, 3 * ray)).norm());
      Eigen::Vector3d back;
      ASSERT_TRUE(m.unproject(px, &back));
      worst_rad = std::max(worst_rad, angleBetween(back, paper_unproject(m, px)));
    }
    EXPECT_LE(worst_px, 1e-9);
    EXPECT_LE(worst_rad, 1e-12);
    // With the FOV open, the domain ends where the paper's mapping stops being one to one:
    // the image radius stops growing with theta, or the denominator reaches 0.
    m.max_fov_deg = 359.99;
    double theta = 0, last_r = 0;
    const double step = 1e-5;
    for (; theta < M_PI; theta += step) {
      const Eigen::Vector2d px = paper_project(m, rayAt(theta + step, 0.0));
      const double r = (px.x() - m.cx) / m.fx;
      if (!(r > last_r) || !std::isfinite(r)) break;
      last_r = r;
    }
    const double one_to_one = std::min(theta, 0.5 * 359.99 * kDeg);
    if (type == ModelType::kDoubleSphere) {
      // The paper's valid set z > -w2 d1 is slightly smaller than where the
      // mapping stops being one to one; we keep the paper's.
      const double a = m.alpha, xi = m.xi;
      const double w1 = a <= 0.5 ? a / (1 - a) : (1 - a) / a;
      const double w2 = (w1 + xi) / std::sqrt(2 * w1 * xi + xi * xi + 1);
      EXPECT_NEAR(m.maxTheta(), std::acos(-w2), 1e-12);
      EXPECT_LE(m.maxTheta(), one_to_one);
    } else {
      EXPECT_NEAR(m.maxTheta(), one_to_one, 2 * step)
          << "alpha " << m.alpha << " beta " << m.beta;
    }
  }
}

TEST(DoubleSphereReference, EqualsPaperClosedForm) {
  expectEqualsPaper(ModelType::kDoubleSphere, dsProjectPaper, dsUnprojectPaper);
}

TEST(EucmReference, EqualsPaperClosedForm) {
  expectEqualsPaper(ModelType::kEucm, eucmProjectPaper, eucmUnprojectPaper);
}

// OCamCalib's cam2world / world2cam, in OCam's frame: point2D = (row, column), 3-D x along
// rows, y along columns, z = x * y (the optical axis is -z).
struct OcamFile {
  std::vector<double> pol = {-5.517655e+002, 0.000000e+000, 8.372454e-004, -6.474789e-007,
                             1.235631e-009};
  std::vector<double> invpol = {730.949123,  315.876984,  -177.960849, -352.468231,
                                -678.144608, -615.917273, -262.086205, -42.961956};
  double xc = 381.777786, yc = 505.480427, c = 1.0, d = 0.0, e = 0.0;
  int height = 768, width = 1024;
};

Eigen::Vector3d ocamCam2World(const OcamFile& o, double row, double col) {
  const double inv_det = 1 / (o.c - o.d * o.e);
  const double xp = inv_det * ((row - o.xc) - o.d * (col - o.yc));
  const double yp = inv_det * (-o.e * (row - o.xc) + o.c * (col - o.yc));
  const double rho = std::sqrt(xp * xp + yp * yp);
  double zp = 0, power = 1;
  for (double a : o.pol) zp += a * power, power *= rho;
  return Eigen::Vector3d(xp, yp, zp).normalized();
}

Eigen::Vector2d ocamWorld2Cam(const OcamFile& o, const Eigen::Vector3d& p) {
  const double norm = std::sqrt(p.x() * p.x() + p.y() * p.y());
  const double theta = std::atan(p.z() / norm);
  double rho = 0, power = 1;
  for (double a : o.invpol) rho += a * power, power *= theta;
  const double x = p.x() / norm * rho, y = p.y() / norm * rho;
  return {x * o.c + y * o.d + o.xc, x * o.e + y + o.yc};
}

TEST(OcamReference, EqualsOcamCalibFormulas) {
  const OcamFile file;
  const CameraModel m = readOcamCalibTxt(testing::ocamSamplePath());
  double worst_rad = 0, worst_px = 0;
  int n = 0;
  for (int row = 0; row < file.height; row += 16) {
    for (int col = 0; col < file.width; col += 16, ++n) {
      const Eigen::Vector3d oc = ocamCam2World(file, row, col);
      const Eigen::Vector3d ours(oc.y(), oc.x(), -oc.z());
      Eigen::Vector3d ray;
      ASSERT_TRUE(m.unproject(Eigen::Vector2d(col, row), &ray)) << row << " " << col;
      worst_rad = std::max(worst_rad, angleBetween(ray, ours));
      const Eigen::Vector2d rc = ocamWorld2Cam(file, oc);
      Eigen::Vector2d px;
      ASSERT_TRUE(m.project(ours, &px));
      worst_px = std::max(worst_px, (px - Eigen::Vector2d(rc.y(), rc.x())).norm());
    }
  }
  EXPECT_EQ(n, 48 * 64);
  EXPECT_LE(worst_rad, 1e-6);
  EXPECT_LE(worst_px, 0.01);  // invpol is a fit of pol's inverse
  // PROVENANCE.md: pixel (row 100, column 100) lies 54.5 deg off the axis.
  Eigen::Vector3d ray;
  ASSERT_TRUE(m.unproject(Eigen::Vector2d(100, 100), &ray));
  EXPECT_NEAR(std::acos(ray.z()) / kDeg, 54.5, 0.05);
}

}  // namespace
}  // namespace fslab
