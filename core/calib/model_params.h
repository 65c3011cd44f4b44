// Camera models as parameter vectors, for calibration: the projection templated on the
// PARAMETERS as well as the point, so Ceres can differentiate with respect to both.
//
// Layout: params = [fx, fy, cx, cy, extra...], extra per model:
//   equidistant, equisolid, stereographic, orthographic:  (none)
//   polynomial:      c1..cn (n <= 9); c1 is held at 1 while calibrating (fx carries the scale)
//   kannala_brandt:  k1, k2, k3, k4
//   double_sphere:   xi, alpha
//   eucm:            alpha, beta
//   mei:             xi, k1, k2, p1, p2
// The formulas are those of core/camera (radial_models.h, sphere_models.h), written once
// more with parameters of type T; model_params_test checks that both give the same pixel
// for every model. Unlike CameraModel::project, no field-of-view test is made here (a
// calibration target's corners are in the view by construction): the function fails only
// where a formula has no value (a denominator <= 0).
#pragma once

#include <cmath>
#include <vector>

#include "core/camera/camera_model.h"
#include "core/camera/model_common.h"

namespace fslab::calib {

// The number of parameters of a model; `poly_terms` is n for polynomial.
int numParams(ModelType type, int poly_terms = 9);

// Parameter vector of a model (its layout above) and back. paramsFromModel throws
// InputError for ocam, which is imported, never calibrated here.
std::vector<double> paramsFromModel(const CameraModel& model);
CameraModel modelFromParams(ModelType type, const std::vector<double>& params);

// Indices of parameters that a calibration keeps constant (polynomial's c1).
std::vector<int> constantParams(ModelType type);

namespace detail {

template <typename T>
inline T radialG(ModelType type, const T* k, int n, const T& t) {
  using std::sin;
  using std::tan;
  switch (type) {
    case ModelType::kEquisolid:
      return T(2.0) * sin(t * T(0.5));
    case ModelType::kStereographic:
      return T(2.0) * tan(t * T(0.5));
    case ModelType::kOrthographic:
      return sin(t);
    case ModelType::kPolynomial: {  // theta * (c1 + c2 theta + ... + cn theta^(n-1))
      const T* c = k + 4;
      const int m = n - 4;
      T sum = c[m - 1];
      for (int i = m - 2; i >= 0; --i) sum = sum * t + c[i];
      return t * sum;
    }
    case ModelType::kKannalaBrandt: {
      const T* d = k + 4;
      const T t2 = t * t;
      return t * (T(1.0) + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3]))));
    }
    default:
      return t;  // equidistant
  }
}

}  // namespace detail

// Projects a point in the camera frame with the parameter vector `k` of `n` values.
template <typename T>
inline bool projectWithParams(ModelType type, const T* k, int n, const T p[3], T px[2]) {
  using camera_detail::value;
  using std::atan2;
  using std::sqrt;
  const T& fx = k[0];
  const T& fy = k[1];
  const T& cx = k[2];
  const T& cy = k[3];
  T mx, my;  // normalised image coordinates
  switch (type) {
    case ModelType::kDoubleSphere: {  // Usenko et al. 2018, eq. 40-41
      const T& xi = k[4];
      const T& alpha = k[5];
      const T r2 = p[0] * p[0] + p[1] * p[1];
      const T d1 = sqrt(r2 + p[2] * p[2]);
      const T kz = xi * d1 + p[2];
      const T d2 = sqrt(r2 + kz * kz);
      const T den = alpha * d2 + (T(1.0) - alpha) * kz;
      if (!(value(den) > 0.0)) return false;
      mx = p[0] / den, my = p[1] / den;
      break;
    }
    case ModelType::kEucm: {  // Khomutenko et al. 2016, eq. 3
      const T& alpha = k[4];
      const T& beta = k[5];
      const T d = sqrt(beta * (p[0] * p[0] + p[1] * p[1]) + p[2] * p[2]);
      const T den = alpha * d + (T(1.0) - alpha) * p[2];
      if (!(value(den) > 0.0)) return false;
      mx = p[0] / den, my = p[1] / den;
      break;
    }
    case ModelType::kMei: {  // Mei & Rives 2007; radial-tangential as cv::omnidir
      const T& xi = k[4];
      const T norm = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      const T den = p[2] + xi * norm;
      if (!(value(den) > 0.0)) return false;
      const T x = p[0] / den, y = p[1] / den;
      const T r2 = x * x + y * y;
      const T radial = T(1.0) + r2 * (k[5] + r2 * k[6]);
      const T xy2 = T(2.0) * x * y;
      mx = x * radial + k[7] * xy2 + k[8] * (r2 + T(2.0) * x * x);
      my = y * radial + k[7] * (r2 + T(2.0) * y * y) + k[8] * xy2;
      break;
    }
    default: {  // radial: g(theta) / r times (x, y)
      const T r2 = p[0] * p[0] + p[1] * p[1];
      const double r2v = value(r2), zv = value(p[2]);
      T scale;
      if (zv > 0.0 && r2v <= camera_detail::kAxisEps2 * zv * zv) {
        const T dg0 = type == ModelType::kPolynomial ? k[4] : T(1.0);
        scale = dg0 / p[2];
      } else {
        if (!(r2v > 0.0)) return false;
        const T r = sqrt(r2);
        scale = detail::radialG(type, k, n, atan2(r, p[2])) / r;
      }
      mx = scale * p[0], my = scale * p[1];
      break;
    }
  }
  px[0] = fx * mx + cx;
  px[1] = fy * my + cy;
  return true;
}

}  // namespace fslab::calib
