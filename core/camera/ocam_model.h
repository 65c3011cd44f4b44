// Scaramuzza's OCamCalib model (Scaramuzza, Martinelli, Siegwart, ICVS 2006; the
// toolbox's cam2world / world2cam).
//
// OCamCalib's own frame differs from ours: its x is the image ROW (down), y the COLUMN
// (right) and z = x * y points backwards, so the optical axis is its -z:
//   ours (X, Y, Z) = OCam (y, x, -z);  cx = OCam's yc (column), cy = OCam's xc (row).
// cam2world, for a pixel (row, col):
//   [xp; yp] = [c d; e 1]^-1 [row - xc; col - yc],  rho = |(xp, yp)|,
//   ray ~ (xp, yp, pol(rho)),  pol(rho) = a0 + a1 rho + ... (a0 < 0).
// world2cam goes through invpol, a fit of rho over the angle atan(z / |(x, y)|); being a
// fit, it is only the inverse of cam2world to a few thousandths of a pixel. So here
// unprojection IS cam2world, and projection solves cam2world exactly for rho (Newton's
// method on h(rho) = rho cos(theta) + pol(rho) sin(theta), which is 0 where the pixel's
// ray has incidence theta, started at invpol's rho), so the two are each other's inverse.
// The model's domain ends where the incidence angle atan2(rho, -pol(rho)) stops growing
// with rho, i.e. where rho pol'(rho) - pol(rho) reaches 0; past 180 deg is fine.
// fx and fy are 1 (the affine c, d, e carry any scale). Parameters after fx, fy, cx, cy:
// pol, invpol, c, d, e (the rig file's order); Limits::pol_size says where pol ends.
#pragma once

#include <cmath>
#include <type_traits>

#include "core/camera/model_common.h"

namespace fslab::camera_detail {

template <>
struct Model<ModelType::kOcam> {
  static constexpr std::array<ParamField, 5> kParams{
      listParam("pol", &CameraModel::pol, 0, INT_MAX), listParam("invpol", &CameraModel::invpol, 0, INT_MAX),
      numberParam("c", &CameraModel::c), numberParam("d", &CameraModel::d), numberParam("e", &CameraModel::e)};

  template <class Fail>
  static void check(const CameraModel& m, Fail fail) {
    if (m.fx != 1.0 || m.fy != 1.0) fail(m.fx != 1.0 ? "fx" : "fy", "must be 1 for ocam");
    if (m.pol.empty()) fail("pol", "must not be empty");
    if (!(m.pol[0] < 0.0)) fail("pol[0]", "must be < 0 (OCamCalib's optical axis is -z)");
    if (m.invpol.empty()) fail("invpol", "must not be empty");
    if (!(m.c - m.d * m.e > 0.0)) fail("c", "c - d * e must be > 0 (invertible affine part)");
  }

  // rho in [0, lim.max_r] whose ray has incidence theta (<= lim.max_theta).
  template <typename P>
  static bool solveRho(const P* k, int n, const Limits& lim, double theta, double* rho) {
    const P* a = k + 4;
    const int np = lim.pol_size;
    const double st = std::sin(theta), ct = std::cos(theta);
    double lo = 0.0, hi = lim.max_r;
    double r = polyEval(k + 4 + np, n - 7 - np, theta - M_PI / 2);
    if (!(r > lo && r < hi)) r = 0.5 * hi;  // computeLimits keeps max_r finite
    for (int it = 0; it < 60; ++it) {
      const double h = r * ct + polyEval(a, np, r) * st;
      if (h == 0.0) break;
      (h > 0.0 ? hi : lo) = r;
      double next = r - h / (ct + polyDeriv(a, np, r) * st);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      const double step = std::fabs(next - r);
      r = next;
      // After a Newton step this small the remaining error is its square.
      if (step <= 1e-12 * (1.0 + r)) break;
    }
    *rho = r;
    return std::isfinite(r);
  }

  template <Assoc, typename P, typename T>
  FSLAB_FLATTEN static bool project(const P* k, int n, const Limits& lim, const T p[3], T px[2]) {
    using std::sqrt;
    const P* a = k + 4;
    const int np = lim.pol_size;
    const T R2 = p[0] * p[0] + p[1] * p[1];
    const double R2v = value(R2), zv = value(p[2]);
    T s;  // rho / |(X, Y)|
    if (zv > 0.0 && R2v <= kAxisEps2 * zv * zv) {
      s = T(-a[0]) / p[2];  // s Z + pol(s R) = 0 at R = 0
    } else {
      if (!(R2v > 0.0)) return false;
      const double Rv = std::sqrt(R2v);
      const double theta = std::atan2(Rv, zv);
      double rho;
      if (!(theta <= lim.max_theta) || !solveRho(k, n, lim, theta, &rho)) return false;
      if constexpr (std::is_arithmetic_v<T>) {
        s = T(rho / Rv);
      } else {
        // One Newton step on k(s) = s Z + pol(s R) in T from the converged value: the
        // value stays, the derivatives become the implicit function's.
        const T R = sqrt(R2);
        const T s0 = T(rho / Rv);
        const T h = s0 * p[2] + polyEval(a, np, s0 * R);
        const T dh = p[2] + R * polyDeriv(a, np, s0 * R);
        s = s0 - h / dh;
      }
    }
    const T x = s * p[1], y = s * p[0];  // OCam's row and column offsets before the affine
    px[0] = T(k[n - 1]) * x + y + T(k[2]);
    px[1] = T(k[n - 3]) * x + T(k[n - 2]) * y + T(k[3]);
    return true;
  }

  static bool unproject(const double* k, int n, const Limits& lim, const double px[2], double ray[3]) {
    const double c = k[n - 3], d = k[n - 2], e = k[n - 1];
    const double dcol = px[0] - k[2], drow = px[1] - k[3];
    const double inv_det = 1.0 / (c - d * e);
    const double xp = inv_det * (drow - d * dcol);
    const double yp = inv_det * (-e * drow + c * dcol);
    const double rho = std::sqrt(xp * xp + yp * yp);
    if (!(rho <= lim.max_r)) return false;
    const double zp = polyEval(k + 4, lim.pol_size, rho);
    const double inv_norm = 1.0 / std::sqrt(rho * rho + zp * zp);
    const double z = -zp * inv_norm;
    if (!(z >= lim.cos_max_theta)) return false;
    ray[0] = yp * inv_norm, ray[1] = xp * inv_norm, ray[2] = z;
    return true;
  }
};

}  // namespace fslab::camera_detail
