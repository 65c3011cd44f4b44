// Radial models (spec, "Camera models"): a ray at incidence angle theta and azimuth phi
// maps to  u = cx + fx g(theta) cos(phi),  v = cy + fy g(theta) sin(phi).
//
//   equidistant     g = theta                      domain theta < 180 deg
//   equisolid       g = 2 sin(theta / 2)           domain theta < 180 deg
//   stereographic   g = 2 tan(theta / 2)           domain theta < 180 deg (FOV < 360)
//   orthographic    g = sin(theta)                 domain theta <= 90 deg (FOV <= 180)
//   polynomial      g = sum_{i=1..n} c_i theta^i   up to where g' first reaches 0
//   kannala_brandt  g = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
//                   (cv::fisheye), up to where g' first reaches 0
//
// Parameters after fx, fy, cx, cy: polynomial [c1..cn], kannala_brandt [k1, k2, k3, k4].
// Unprojection inverts g in closed form, or for the polynomials by Newton's method on
// theta, safeguarded by bisection inside [0, max_theta], where g increases
// (computeLimits caps max_theta where g' reaches 0, so the root there is unique).
#pragma once

#include <cmath>

#include "core/camera/model_common.h"

namespace fslab::camera_detail {

// u = cx + fx * (g(theta) / r) * x, with r = |(x, y)|; G supplies g and g'(0).
template <class G, Assoc A, typename P, typename T>
inline bool projectRadial(const P* k, int n, const Limits& lim, const T p[3], T px[2]) {
  using std::atan2;
  using std::sqrt;
  const T r2 = p[0] * p[0] + p[1] * p[1];
  const double r2v = value(r2), zv = value(p[2]);
  T scale;  // g(theta) / r
  if (zv > 0.0 && r2v <= kAxisEps2 * zv * zv) {
    scale = T(G::dg0(k)) / p[2];
  } else {
    if (!(r2v > 0.0)) return false;  // on the axis behind the camera, zero or NaN
    const T r = sqrt(r2);
    const T theta = atan2(r, p[2]);
    if (!(value(theta) <= lim.max_theta)) return false;
    scale = G::g(k, n, theta) / r;
  }
  px[0] = focalTimes<A>(T(k[0]), scale, p[0], T(k[2]));
  px[1] = focalTimes<A>(T(k[1]), scale, p[1], T(k[3]));
  return true;
}

template <class G>
inline bool unprojectRadial(const double* k, int n, const Limits& lim, const double px[2],
                            double ray[3]) {
  const double mx = (px[0] - k[2]) / k[0], my = (px[1] - k[3]) / k[1];
  const double r = std::sqrt(mx * mx + my * my);
  double theta;
  if (!G::invert(k, n, lim, r, &theta) || !(theta <= lim.max_theta)) return false;
  if (r == 0.0) {
    ray[0] = 0.0, ray[1] = 0.0, ray[2] = 1.0;
    return true;
  }
  const double s = std::sin(theta) / r;
  ray[0] = s * mx, ray[1] = s * my, ray[2] = std::cos(theta);
  return true;
}

// g(theta) = r for g increasing on [0, lim.max_theta], g(0) = 0, lim.max_r = g(max_theta).
template <class G>
inline bool invertByNewton(const double* k, int n, const Limits& lim, double r, double* theta) {
  if (!(r >= 0.0 && r <= lim.max_r)) return false;
  double lo = 0.0, hi = lim.max_theta;
  double t = std::fmin(r / G::dg0(k), hi);
  for (int it = 0; it < 60; ++it) {
    const double f = G::g(k, n, t) - r;
    if (f == 0.0) break;
    (f > 0.0 ? hi : lo) = t;
    const double d = G::dg(k, n, t);
    double next = t - f / d;
    // Leave Newton for bisection when it steps out of the bracket (or d <= 0).
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::fabs(next - t);
    t = next;
    // After a Newton step this small the remaining error is its square.
    if (step <= 1e-12 * (1.0 + t) || hi - lo <= 1e-15) break;
  }
  *theta = t;
  return true;
}

struct Equidistant {
  static constexpr std::array<ParamField, 0> kParams{};
  template <typename P, typename T>
  static T g(const P*, int, const T& t) { return t; }
  template <typename P>
  static P dg0(const P*) { return P(1.0); }
  static bool invert(const double*, int, const Limits&, double r, double* t) {
    *t = r;
    return true;
  }
};

struct Equisolid {
  static constexpr std::array<ParamField, 0> kParams{};
  template <typename P, typename T>
  static T g(const P*, int, const T& t) {
    using std::sin;
    return T(2.0) * sin(t * T(0.5));
  }
  template <typename P>
  static P dg0(const P*) { return P(1.0); }
  static bool invert(const double*, int, const Limits&, double r, double* t) {
    if (!(r <= 2.0)) return false;
    *t = 2.0 * std::asin(0.5 * r);
    return true;
  }
};

struct Stereographic {
  static constexpr std::array<ParamField, 0> kParams{};
  template <typename P, typename T>
  static T g(const P*, int, const T& t) {
    using std::tan;
    return T(2.0) * tan(t * T(0.5));
  }
  template <typename P>
  static P dg0(const P*) { return P(1.0); }
  static bool invert(const double*, int, const Limits&, double r, double* t) {
    *t = 2.0 * std::atan(0.5 * r);
    return true;
  }
};

struct Orthographic {
  static constexpr std::array<ParamField, 0> kParams{};
  template <typename P, typename T>
  static T g(const P*, int, const T& t) {
    using std::sin;
    return sin(t);
  }
  template <typename P>
  static P dg0(const P*) { return P(1.0); }
  static bool invert(const double*, int, const Limits&, double r, double* t) {
    if (!(r <= 1.0)) return false;
    *t = std::asin(r);
    return true;
  }
};

// k[4..n) = [c1..cn]: g = theta * (c1 + c2 theta + ... + cn theta^(n-1)).
struct Polynomial {
  static constexpr std::array<ParamField, 1> kParams{
      listParam("coeffs", &CameraModel::coeffs, 1, 9, "[c1, ..., cn]")};
  template <typename P, typename T>
  static T g(const P* k, int n, const T& t) {
    return t * polyEval(k + 4, n - 4, t);
  }
  static double dg(const double* k, int n, double t) {
    const double* c = k + 4;
    const int m = n - 4;
    double sum = m * c[m - 1];
    for (int i = m - 1; i >= 1; --i) sum = sum * t + i * c[i - 1];
    return sum;
  }
  template <typename P>
  static P dg0(const P* k) { return k[4]; }
  static bool invert(const double* k, int n, const Limits& lim, double r, double* t) {
    return invertByNewton<Polynomial>(k, n, lim, r, t);
  }
  template <class Fail>
  static void check(const CameraModel& m, Fail fail) {
    if (!(m.coeffs[0] > 0.0)) fail("coeffs[0]", "c1 must be > 0");
  }
};

// k[4..8) = [k1, k2, k3, k4], as cv::fisheye.
struct KannalaBrandt {
  static constexpr std::array<ParamField, 1> kParams{
      listParam("coeffs", &CameraModel::coeffs, 4, 4, "[k1, k2, k3, k4]")};
  template <typename P, typename T>
  static T g(const P* k, int, const T& t) {
    const P* d = k + 4;
    const T t2 = t * t;
    return t * (T(1.0) + t2 * (T(d[0]) + t2 * (T(d[1]) + t2 * (T(d[2]) + t2 * T(d[3])))));
  }
  static double dg(const double* k, int, double t) {
    const double* d = k + 4;
    const double t2 = t * t;
    return 1.0 + t2 * (3.0 * d[0] + t2 * (5.0 * d[1] + t2 * (7.0 * d[2] + t2 * 9.0 * d[3])));
  }
  template <typename P>
  static P dg0(const P*) { return P(1.0); }
  static bool invert(const double* k, int n, const Limits& lim, double r, double* t) {
    return invertByNewton<KannalaBrandt>(k, n, lim, r, t);
  }
};

#define FSLAB_RADIAL_MODEL(kType, G)                                                         \
  template <>                                                                                \
  struct Model<ModelType::kType> {                                                           \
    using Curve = G;                                                                         \
    static constexpr auto kParams = G::kParams;                                              \
    template <class Fail, class C = G> /* C: G, dependent for the requires */               \
    static void check(const CameraModel& m, Fail fail) {                                     \
      if constexpr (requires { C::check(m, fail); }) C::check(m, fail);                      \
    }                                                                                        \
    template <Assoc A, typename P, typename T>                                               \
    FSLAB_FLATTEN static bool project(const P* k, int n, const Limits& l, const T p[3], T px[2]) { \
      return projectRadial<G, A>(k, n, l, p, px);                                            \
    }                                                                                        \
    static bool unproject(const double* k, int n, const Limits& l, const double px[2],       \
                          double ray[3]) {                                                   \
      return unprojectRadial<G>(k, n, l, px, ray);                                           \
    }                                                                                        \
  };
FSLAB_RADIAL_MODEL(kEquidistant, Equidistant)
FSLAB_RADIAL_MODEL(kEquisolid, Equisolid)
FSLAB_RADIAL_MODEL(kStereographic, Stereographic)
FSLAB_RADIAL_MODEL(kOrthographic, Orthographic)
FSLAB_RADIAL_MODEL(kPolynomial, Polynomial)
FSLAB_RADIAL_MODEL(kKannalaBrandt, KannalaBrandt)
#undef FSLAB_RADIAL_MODEL

}  // namespace fslab::camera_detail
