// What every per-model header shares: the per-call limits, the scalar part of a value
// (double, float or ceres::Jet, also nested), and polynomial evaluation.
//
// Each model is a struct camera_detail::Model<ModelType::k...> with
//   template <typename T>
//   static bool project(const CameraModel&, const Limits&, const T p[3], T px[2]);
//   static bool unproject(const CameraModel&, const Limits&, const double px[2], double ray[3]);
// `project` works on any scalar with ceres-compatible math (found by ADL). It branches on
// scalar parts only for domain checks and for the first-order form on the optical axis,
// where both branches have the correct value and first derivative. `unproject` is
// double only and returns a unit ray.
#pragma once

#include <cmath>
#include <type_traits>

#include "core/camera/camera_model.h"

namespace fslab::camera_detail {

// Constants of one model that every point needs; computed once per call of
// projectMany / unprojectMany (computeLimits in camera_model.cpp).
struct Limits {
  double max_theta = 0.0;      // CameraModel::maxTheta() (rad)
  double cos_max_theta = 1.0;  // cos(max_theta)
  // The radius at max_theta in the model's own image plane, where a model needs it:
  // polynomial, kannala_brandt: g(max_theta); mei: the undistorted radius on the unit
  // plane; ocam: rho (px, after the affine part). Otherwise +inf.
  double max_r = HUGE_VAL;
};

Limits computeLimits(const CameraModel& model);

// The real part of a double, float or (nested) ceres::Jet, without including ceres.
template <typename T>
inline double value(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return value(x.a);
  }
}

// sum_{i=0}^{n-1} a[i] x^i (Horner).
template <typename T>
inline T polyEval(const double* a, int n, const T& x) {
  T sum = T(a[n - 1]);
  for (int i = n - 2; i >= 0; --i) sum = sum * x + T(a[i]);
  return sum;
}

// d/dx sum_{i=0}^{n-1} a[i] x^i.
template <typename T>
inline T polyDeriv(const double* a, int n, const T& x) {
  if (n < 2) return T(0.0);
  T sum = T((n - 1) * a[n - 1]);
  for (int i = n - 2; i >= 1; --i) sum = sum * x + T(i * a[i]);
  return sum;
}

// Below this (r / z)^2 a point counts as on the optical axis: the radial models then use
// g(theta) / r = g'(0) / z, which is exact to first order (the next term is (r/z)^2 times
// smaller) and keeps autodiff free of atan2'(0, z) / sqrt'(0) NaNs.
inline constexpr double kAxisEps2 = 1e-20;

}  // namespace fslab::camera_detail
