// Realistic parameter sets for every camera model, shared by the camera tests.
#pragma once

#include <cmath>

#include <string>
#include <vector>

#include "core/camera/camera_model.h"
#include "core/camera/ocam_import.h"

namespace fslab::testing {

// A unit ray at incidence theta and azimuth phi (rad), and the angle between two rays.
constexpr double kDeg = M_PI / 180.0;

inline Eigen::Vector3d rayAt(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

inline double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}


inline std::string ocamSamplePath() {
  return FSLAB_TEST_DATA_DIR "/ocamcalib_fisheye_sample/calib_results_fisheye.txt";
}

inline CameraModel makeModel(ModelType type, double fx, double fy, double cx, double cy,
                             double fov_deg) {
  CameraModel m;
  m.type = type;
  m.fx = fx, m.fy = fy, m.cx = cx, m.cy = cy, m.max_fov_deg = fov_deg;
  return m;
}

// One or more sets per model; the first has FOV 214 deg where the model allows it.
inline std::vector<CameraModel> realisticModels(ModelType type) {
  using M = ModelType;
  std::vector<CameraModel> out;
  switch (type) {
    case M::kEquidistant:  // the paper's 1536 x 1536, 214 deg lens (spec example)
      out.push_back(makeModel(type, 407.7, 407.7, 767.5, 767.5, 214));
      out.push_back(makeModel(type, 300.0, 301.5, 640.2, 400.7, 180));
      break;
    case M::kEquisolid:
      out.push_back(makeModel(type, 430.0, 430.0, 767.5, 767.5, 214));
      break;
    case M::kStereographic:
      out.push_back(makeModel(type, 300.0, 300.0, 767.5, 767.5, 214));
      break;
    case M::kOrthographic:  // sin(theta) flattens at 90 deg; keep clear of it
      out.push_back(makeModel(type, 700.0, 700.0, 767.5, 767.5, 160));
      break;
    case M::kPolynomial: {  // a measured curve's shape: c1 = 1, fx carries the scale
      CameraModel m = makeModel(type, 400.0, 400.0, 767.5, 767.5, 214);
      m.coeffs = {1.0, 0.02, -0.06, 0.012, -0.0015};
      out.push_back(m);
      break;
    }
    case M::kKannalaBrandt: {
      CameraModel wide = makeModel(type, 410.0, 410.0, 767.5, 767.5, 214);
      wide.coeffs = {0.02, -0.003, 0.0004, -0.00002};
      out.push_back(wide);
      // OpenCV's fisheyeTest.Calibration result (calib-3_stereo_from_JY, 1280 x 800).
      CameraModel jy = makeModel(type, 558.478087865323, 560.506767351568, 620.458515360843,
                                 381.939424848348, 180);
      jy.coeffs = {-0.0014613319981768, -0.00329861110580401, 0.00605760088590183,
                   -0.00374209380722371};
      out.push_back(jy);
      break;
    }
    case M::kDoubleSphere: {
      CameraModel a = makeModel(type, 350.0, 349.2, 767.5, 766.0, 214);
      a.xi = -0.2, a.alpha = 0.59;
      out.push_back(a);
      CameraModel b = makeModel(type, 640.0, 640.0, 767.5, 767.5, 214);
      b.xi = 0.6, b.alpha = 0.6;
      out.push_back(b);
      CameraModel c = makeModel(type, 300.0, 300.0, 640.0, 512.0, 190);
      c.xi = 0.1, c.alpha = 0.4;
      out.push_back(c);
      break;
    }
    case M::kEucm: {
      CameraModel a = makeModel(type, 410.0, 409.0, 767.5, 767.5, 214);
      a.alpha = 0.63, a.beta = 1.04;
      out.push_back(a);
      CameraModel b = makeModel(type, 380.0, 380.0, 640.0, 512.0, 200);
      b.alpha = 0.45, b.beta = 0.9;
      out.push_back(b);
      break;
    }
    case M::kMei: {
      CameraModel a = makeModel(type, 860.0, 861.0, 767.5, 767.5, 214);
      a.xi = 1.1, a.coeffs = {-0.02, 0.005, 0.0005, -0.0003};
      out.push_back(a);
      // cv::omnidir::calibrate on the omnidir tutorial's points (skew dropped).
      CameraModel b = makeModel(type, 409.251, 410.836, 630.310, 432.111, 200);
      b.xi = 1.0552, b.coeffs = {-0.00738, 0.01186, 0.02279, -0.00418};
      out.push_back(b);
      break;
    }
    case M::kOcam:
      out.push_back(readOcamCalibTxt(ocamSamplePath()));
      break;
  }
  return out;
}

}  // namespace fslab::testing
