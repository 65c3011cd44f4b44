// What every per-model header shares: the parameter vector, the per-call limits, the
// scalar part of a value (double, float or ceres::Jet, also nested), polynomial
// evaluation, and how the focal length joins the last product.
//
// Each model is a struct camera_detail::Model<ModelType::k...> with
//   static constexpr std::array<ParamField, N> kParams;  // its parameters after fx..cy
//   static void check(const CameraModel&, Fail);  // optional: conditions beyond kParams'
//                                                 // intervals and counts; fail(key, what)
//   template <Assoc A, typename P, typename T>
//   static bool project(const P* k, int n, const Limits&, const T p[3], T px[2]);
//   static bool unproject(const double* k, int n, const Limits&, const double px[2], double ray[3]);
// k is the model's parameter vector of n values, [fx, fy, cx, cy, then kParams in order]
// (modelParams in camera_model.h). P, the parameters' scalar, is double (projection,
// pose) or T itself (the calibration solver differentiates with respect to them); T is
// double, float or ceres::Jet with ceres-compatible math (found by ADL). Every parameter
// enters a formula as T(k[i]), so that P = double gives the constants' arithmetic and
// P = T the variables' with the same rounding. `project` branches on scalar parts only
// for domain checks and for the first-order form on the optical axis, where both
// branches have the correct value and first derivative. `unproject` is double only and
// returns a unit ray.
#pragma once

#include <array>
#include <climits>
#include <cmath>
#include <type_traits>
#include <vector>

#include "core/camera/camera_model.h"

namespace fslab::camera_detail {

// The values a number may take, from lo to hi, each end open or closed; an infinite end
// bounds nothing. CameraModel::validate refuses a number outside it and the calibration
// solver keeps the number inside (an open end moved in by 1e-9).
struct Interval {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = false, hi_open = false;

  constexpr bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  constexpr bool bounded() const { return lo != -HUGE_VAL || hi != HUGE_VAL; }
};

// One parameter of a model after fx, fy, cx, cy: its key in a rig file, where
// CameraModel holds it (a number, or a list of min_count..max_count numbers), for a list
// whose length may vary its form in messages, and for a number its valid values.
struct ParamField {
  const char* key;
  double CameraModel::*number = nullptr;
  std::vector<double> CameraModel::*list = nullptr;
  int min_count = 1, max_count = 1;
  const char* form = "";
  Interval valid = {};
};

inline constexpr ParamField numberParam(const char* key, double CameraModel::*field, Interval valid = {}) {
  return {key, field, nullptr, 1, 1, "", valid};
}
inline constexpr ParamField listParam(const char* key, std::vector<double> CameraModel::*field,
                                      int min_count, int max_count, const char* form = "") {
  return {key, nullptr, field, min_count, max_count, form, {}};
}

// Constants of one model that every point needs; computed once per call of
// projectMany / unprojectMany (computeLimits in camera_model.cpp).
struct Limits {
  double max_theta = 0.0;      // CameraModel::maxTheta() (rad)
  double cos_max_theta = 1.0;  // cos(max_theta)
  // The radius at max_theta in the model's own image plane, where a model needs it:
  // polynomial, kannala_brandt: g(max_theta); mei: the undistorted radius on the unit
  // plane; ocam: rho (px, after the affine part). Otherwise +inf.
  double max_r = HUGE_VAL;
  // ocam: the length of pol in the parameter vector (invpol follows it).
  int pol_size = 0;

  // No field-of-view test: the calibration solver's (a calibration target's corners are
  // in the view by construction), so a formula fails only where it has no value.
  static Limits unbounded() { return {HUGE_VAL, -HUGE_VAL, HUGE_VAL, 0}; }
};

Limits computeLimits(const CameraModel& model);
// The same from the model's parameter vector k of n values (modelParams' layout), where
// the caller has it already.
Limits computeLimits(const CameraModel& model, const double* k, int n);

// The real part of a double, float or (nested) ceres::Jet, without including ceres.
template <typename T>
inline double value(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return value(x.a);
  }
}

// A parameter as a T; in a double formula (ocam's root finding) a Jet parameter's value.
template <typename T, typename P>
inline T as(const P& x) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_arithmetic_v<P>) {
    return T(value(x));
  } else {
    return T(x);
  }
}

// sum_{i=0}^{n-1} a[i] x^i (Horner).
template <typename P, typename T>
inline T polyEval(const P* a, int n, const T& x) {
  T sum = as<T>(a[n - 1]);
  for (int i = n - 2; i >= 0; --i) sum = sum * x + as<T>(a[i]);
  return sum;
}

// d/dx sum_{i=0}^{n-1} a[i] x^i.
template <typename P, typename T>
inline T polyDeriv(const P* a, int n, const T& x) {
  if (n < 2) return T(0.0);
  T sum = as<T>(double(n - 1) * a[n - 1]);
  for (int i = n - 2; i >= 1; --i) sum = sum * x + as<T>(double(i) * a[i]);
  return sum;
}

// Below this (r / z)^2 a point counts as on the optical axis: the radial models then use
// g(theta) / r = g'(0) / z, which is exact to first order (the next term is (r/z)^2 times
// smaller) and keeps autodiff free of atan2'(0, z) / sqrt'(0) NaNs.
inline constexpr double kAxisEps2 = 1e-20;

// How the focal length joins the last product of a pixel, u = fx s x + cx (radial
// models) or u = fx x / den + cx (double_sphere, eucm): kProjection computes (fx s) x and
// (fx x) / den, kSolver fx (s x) and fx (x / den). The formulas were written twice
// before, once for projection and once for the calibration solver, with these two
// orders; each caller keeps its own, so that maps, poses and calibrations stay
// bit-identical to what they were (the two differ by an ulp of the pixel).
enum class Assoc { kProjection, kSolver };

template <Assoc A, typename T>
inline T focalTimes(const T& f, const T& s, const T& x, const T& c) {
  if constexpr (A == Assoc::kProjection) {
    return f * s * x + c;
  } else {
    return f * (s * x) + c;
  }
}

template <Assoc A, typename T>
inline T focalOver(const T& f, const T& x, const T& den, const T& c) {
  if constexpr (A == Assoc::kProjection) {
    return f * x / den + c;
  } else {
    return f * (x / den) + c;
  }
}

// On every model's `project`: the whole formula inlined into it (Jet arithmetic, ceres'
// atan2, focalTimes), which GCC's inliner otherwise stops short of once the per-model
// layers nest (the Jacobian's per-point call ran at half speed, docs/performance.md).
// Inlining changes no rounding: the build is baseline x86-64, without FMA contraction.
#if defined(__GNUC__)
#define FSLAB_FLATTEN [[gnu::flatten]]
#else
#define FSLAB_FLATTEN
#endif

template <ModelType>
struct Model;

}  // namespace fslab::camera_detail
