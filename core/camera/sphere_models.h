// Models that project through one or two unit spheres (or a spheroid), each exactly as
// its paper writes it. mx = (u - cx) / fx, my = (v - cy) / fy, r2 = mx^2 + my^2.
//
// double_sphere (Usenko, Demmel, Cremers 2018, "The Double Sphere Camera Model"; Kalibr "ds"):
//   d1 = |p|, d2 = |(x, y, xi d1 + z)|,  u = fx x / (alpha d2 + (1 - alpha)(xi d1 + z)) + cx
//   valid for z > -w2 d1 (the paper's valid set), i.e. theta < acos(-w2): past 180 deg
//   FOV for most real lenses. That set is a little smaller than where the mapping really
//   stops being one to one (by 1-7 deg for our test lenses); we keep the paper's.
//   Unprojection (closed form): mz = (1 - alpha^2 r2) /
//   (alpha sqrt(1 - (2 alpha - 1) r2) + 1 - alpha), ray = (mz xi + sqrt(mz^2 + (1 - xi^2) r2))
//   / (mz^2 + r2) (mx, my, mz) - (0, 0, xi), for r2 <= 1 / (2 alpha - 1) when alpha > 0.5.
// eucm (Khomutenko, Garcia, Martinet 2016, "An Enhanced Unified Camera Model"; Kalibr "eucm"):
//   d = sqrt(beta (x^2 + y^2) + z^2),  u = fx x / (alpha d + (1 - alpha) z) + cx,
//   injective for z / d > -w, w = alpha / (1 - alpha) for alpha <= 0.5, else (1 - alpha) / alpha.
//   Unprojection: mz = (1 - beta alpha^2 r2) / (alpha sqrt(1 - (2 alpha - 1) beta r2) + 1 - alpha),
//   ray ~ (mx, my, mz), for r2 <= 1 / (beta (2 alpha - 1)) when alpha > 0.5.
// mei (Mei & Rives 2007, as cv::omnidir): the point on the unit sphere is projected from
//   (0, 0, -xi) to the plane, xu = x / (z + xi |p|), then radial-tangential distortion
//   (k1, k2, p1, p2) and K. Injective for z / |p| > -xi (xi <= 1) or > -1 / xi (xi > 1),
//   so a FOV past 180 deg needs xi > 1. Unprojection undoes the distortion by Newton's method
//   in 2D and lifts to the sphere: f = (xi + sqrt(1 + (1 - xi^2) r2)) / (r2 + 1),
//   ray = (f xu, f yu, f - xi).
// Parameters after fx, fy, cx, cy: double_sphere [xi, alpha], eucm [alpha, beta],
// mei [xi, k1, k2, p1, p2].
#pragma once

#include <cmath>

#include "core/camera/model_common.h"

namespace fslab::camera_detail {

// z >= cos(max_theta) |p|, on scalar parts; false for the zero vector and NaN.
inline bool insideFov(const Limits& lim, double zv, double normv) {
  return normv > 0.0 && zv >= lim.cos_max_theta * normv;
}

template <>
struct Model<ModelType::kDoubleSphere> {
  static constexpr std::array<ParamField, 2> kParams{
      numberParam("xi", &CameraModel::xi, {-1.0, 1.0, true, false}),
      numberParam("alpha", &CameraModel::alpha, {0.0, 1.0})};
  template <Assoc A, typename P, typename T>
  FSLAB_FLATTEN static bool project(const P* k, int, const Limits& lim, const T p[3], T px[2]) {
    using std::sqrt;
    const T r2 = p[0] * p[0] + p[1] * p[1];
    const T d1 = sqrt(r2 + p[2] * p[2]);
    if (!insideFov(lim, value(p[2]), value(d1))) return false;
    const T alpha = T(k[5]);
    const T kz = T(k[4]) * d1 + p[2];
    const T d2 = sqrt(r2 + kz * kz);
    const T den = alpha * d2 + (T(1.0) - alpha) * kz;
    if (!(value(den) > 0.0)) return false;
    px[0] = focalOver<A>(T(k[0]), p[0], den, T(k[2]));
    px[1] = focalOver<A>(T(k[1]), p[1], den, T(k[3]));
    return true;
  }
  static bool unproject(const double* k, int, const Limits& lim, const double px[2], double ray[3]) {
    const double mx = (px[0] - k[2]) / k[0], my = (px[1] - k[3]) / k[1];
    const double r2 = mx * mx + my * my;
    const double xi = k[4], a = k[5];
    const double s = 1.0 - (2.0 * a - 1.0) * r2;
    if (!(s >= 0.0)) return false;
    const double mz = (1.0 - a * a * r2) / (a * std::sqrt(s) + 1.0 - a);
    const double q = mz * mz + (1.0 - xi * xi) * r2;
    if (!(q >= 0.0)) return false;
    const double f = (mz * xi + std::sqrt(q)) / (mz * mz + r2);
    double x = f * mx, y = f * my, z = f * mz - xi;
    const double n = std::sqrt(x * x + y * y + z * z);
    x /= n, y /= n, z /= n;
    if (!insideFov(lim, z, 1.0)) return false;
    ray[0] = x, ray[1] = y, ray[2] = z;
    return true;
  }
};

template <>
struct Model<ModelType::kEucm> {
  static constexpr std::array<ParamField, 2> kParams{
      numberParam("alpha", &CameraModel::alpha, {0.0, 1.0}),
      numberParam("beta", &CameraModel::beta, {0.0, HUGE_VAL, true, false})};
  template <Assoc A, typename P, typename T>
  FSLAB_FLATTEN static bool project(const P* k, int, const Limits& lim, const T p[3], T px[2]) {
    using std::sqrt;
    const T r2 = p[0] * p[0] + p[1] * p[1];
    const double zv = value(p[2]);
    if (!insideFov(lim, zv, std::sqrt(value(r2) + zv * zv))) return false;
    const T alpha = T(k[4]);
    const T d = sqrt(T(k[5]) * r2 + p[2] * p[2]);
    const T den = alpha * d + (T(1.0) - alpha) * p[2];
    if (!(value(den) > 0.0)) return false;
    px[0] = focalOver<A>(T(k[0]), p[0], den, T(k[2]));
    px[1] = focalOver<A>(T(k[1]), p[1], den, T(k[3]));
    return true;
  }
  static bool unproject(const double* k, int, const Limits& lim, const double px[2], double ray[3]) {
    const double mx = (px[0] - k[2]) / k[0], my = (px[1] - k[3]) / k[1];
    const double r2 = mx * mx + my * my;
    const double a = k[4], b = k[5];
    const double s = 1.0 - (2.0 * a - 1.0) * b * r2;
    if (!(s >= 0.0)) return false;
    const double mz = (1.0 - b * a * a * r2) / (a * std::sqrt(s) + 1.0 - a);
    const double n = std::sqrt(r2 + mz * mz);
    if (!insideFov(lim, mz / n, 1.0)) return false;
    ray[0] = mx / n, ray[1] = my / n, ray[2] = mz / n;
    return true;
  }
};

template <>
struct Model<ModelType::kMei> {
  static constexpr std::array<ParamField, 2> kParams{
      numberParam("xi", &CameraModel::xi, {0.0, HUGE_VAL}),
      listParam("coeffs", &CameraModel::coeffs, 4, 4, "[k1, k2, p1, p2]")};
  template <Assoc A, typename P, typename T>
  FSLAB_FLATTEN static bool project(const P* k, int, const Limits& lim, const T p[3], T px[2]) {
    using std::sqrt;
    const T norm = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (!insideFov(lim, value(p[2]), value(norm))) return false;
    const T den = p[2] + T(k[4]) * norm;
    if (!(value(den) > 0.0)) return false;
    const T xu = p[0] / den, yu = p[1] / den;
    T xd, yd;
    distort(k, xu, yu, &xd, &yd);
    px[0] = T(k[0]) * xd + T(k[2]);
    px[1] = T(k[1]) * yd + T(k[3]);
    return true;
  }

  template <typename P, typename T>
  static void distort(const P* k, const T& x, const T& y, T* xd, T* yd) {
    const P* d = k + 5;  // k1, k2, p1, p2
    const T r2 = x * x + y * y;
    const T radial = T(1.0) + r2 * (T(d[0]) + r2 * T(d[1]));
    const T xy2 = T(2.0) * x * y;
    *xd = x * radial + T(d[2]) * xy2 + T(d[3]) * (r2 + T(2.0) * x * x);
    *yd = y * radial + T(d[2]) * (r2 + T(2.0) * y * y) + T(d[3]) * xy2;
  }

  static bool unproject(const double* k, int, const Limits& lim, const double px[2], double ray[3]) {
    const double xd = (px[0] - k[2]) / k[0], yd = (px[1] - k[3]) / k[1];
    double x, y;
    if (!undistort(k, lim, xd, yd, &x, &y)) return false;
    const double r2 = x * x + y * y, xi = k[4];
    const double q = 1.0 + (1.0 - xi * xi) * r2;
    if (!(q >= 0.0)) return false;
    const double f = (xi + std::sqrt(q)) / (r2 + 1.0);
    const double z = f - xi;
    if (!insideFov(lim, z, 1.0)) return false;
    ray[0] = f * x, ray[1] = f * y, ray[2] = z;
    return true;
  }

  // Newton's method on distort(x, y) = (xd, yd), started at the distorted point. Fails if
  // it does not converge or ends outside the radius where the distortion is invertible.
  static bool undistort(const double* k, const Limits& lim, double xd, double yd, double* xu,
                        double* yu) {
    const double k1 = k[5], k2 = k[6], p1 = k[7], p2 = k[8];
    double x = xd, y = yd;
    // After a Newton step this small the remaining error is its square: rounding level.
    const double tol = 1e-12 * (1.0 + std::fabs(xd) + std::fabs(yd));
    bool converged = false;
    for (int it = 0; it < 40 && !converged; ++it) {
      double fx, fy;
      distort(k, x, y, &fx, &fy);
      const double ex = fx - xd, ey = fy - yd;
      const double r2 = x * x + y * y;
      const double radial = 1.0 + r2 * (k1 + r2 * k2);
      const double dradial = 2.0 * k1 + 4.0 * k2 * r2;  // d radial / d(x or y), over x or y
      const double j00 = radial + x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
      const double j01 = x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
      const double j11 = radial + y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
      const double det = j00 * j11 - j01 * j01;
      if (!(det > 0.0)) return false;
      const double dx = (j11 * ex - j01 * ey) / det, dy = (j00 * ey - j01 * ex) / det;
      x -= dx, y -= dy;
      converged = std::fabs(dx) + std::fabs(dy) <= tol;
    }
    if (!converged || !(x * x + y * y <= lim.max_r * lim.max_r)) return false;
    *xu = x, *yu = y;
    return true;
  }
};

}  // namespace fslab::camera_detail
