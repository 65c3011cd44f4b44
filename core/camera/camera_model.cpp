// Model names, parameter checks, domain limits and the per-call entry points. The
// per-point math is in the model headers included by camera_model_impl.h.
#include "core/camera/camera_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <ceres/jet.h>

#include "core/camera/camera_model_impl.h"
#include "core/util/error.h"

namespace fslab {

std::optional<std::vector<double>> fisheyeCoeffs(const CameraModel& m) {
  switch (m.type) {
    case ModelType::kKannalaBrandt:
      return m.coeffs;
    case ModelType::kEquidistant:
      return std::vector<double>{0.0, 0.0, 0.0, 0.0};
    case ModelType::kEquisolid:
    case ModelType::kStereographic:
    case ModelType::kOrthographic:
    case ModelType::kPolynomial:
    case ModelType::kDoubleSphere:
    case ModelType::kEucm:
    case ModelType::kMei:
    case ModelType::kOcam:
      break;
  }
  return std::nullopt;
}

std::string_view modelTypeName(ModelType type) {
  switch (type) {
#define FSLAB_NAME(e, name) \
  case ModelType::e:        \
    return name;
    FSLAB_CAMERA_MODELS(FSLAB_NAME)
#undef FSLAB_NAME
  }
  return "?";
}

std::optional<ModelType> modelTypeFromName(std::string_view name) {
#define FSLAB_FROM_NAME(e, n) \
  if (name == n) return ModelType::e;
  FSLAB_CAMERA_MODELS(FSLAB_FROM_NAME)
#undef FSLAB_FROM_NAME
  return std::nullopt;
}

std::vector<ModelType> allModelTypes() {
  return {
#define FSLAB_LIST(e, name) ModelType::e,
      FSLAB_CAMERA_MODELS(FSLAB_LIST)
#undef FSLAB_LIST
  };
}

namespace camera_detail {

ParamVector::ParamVector(const CameraModel& m) {
  small_[0] = m.fx, small_[1] = m.fy, small_[2] = m.cx, small_[3] = m.cy;
  n_ = 4;
  auto push = [&](double v) {
    if (n_ < kSmall) {
      small_[n_] = v;
    } else {
      if (heap_.empty()) heap_.assign(small_, small_ + kSmall);
      heap_.push_back(v);
    }
    ++n_;
  };
  dispatch(m.type, [&](auto tag) {
    for (const ParamField& f : decltype(tag)::Impl::kParams) {
      if (f.number) {
        push(m.*f.number);
      } else {
        for (double v : m.*f.list) push(v);
      }
    }
  });
}

}  // namespace camera_detail

std::vector<double> modelParams(const CameraModel& model) {
  const camera_detail::ParamVector k(model);
  return std::vector<double>(k.data(), k.data() + k.size());
}

CameraModel modelFromParams(ModelType type, const std::vector<double>& p) {
  CameraModel m;
  m.type = type;
  m.fx = p.at(0), m.fy = p.at(1), m.cx = p.at(2), m.cy = p.at(3);
  camera_detail::dispatch(type, [&](auto tag) {
    const auto& fields = decltype(tag)::Impl::kParams;
    size_t fixed = 4;  // values of the numbers and the fixed-length lists
    int free_lists = 0;
    for (const camera_detail::ParamField& f : fields) {
      if (f.number || f.min_count == f.max_count) {
        fixed += f.number ? 1 : f.min_count;
      } else {
        ++free_lists;
      }
    }
    if (free_lists > 1 || p.size() < fixed || (free_lists == 0 && p.size() != fixed)) {
      throw std::invalid_argument("modelFromParams: " + std::to_string(p.size()) + " values for " +
                                  std::string(modelTypeName(type)));
    }
    size_t i = 4;
    for (const camera_detail::ParamField& f : fields) {
      if (f.number) {
        m.*f.number = p[i++];
        continue;
      }
      const size_t count = f.min_count == f.max_count ? f.min_count : p.size() - fixed;
      (m.*f.list).assign(p.begin() + i, p.begin() + i + count);
      i += count;
    }
  });
  return m;
}

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw InputError(field + ": " + what);
}

void checkFinite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail(field, "must be finite");
}

void checkFinite(const std::string& field, const std::vector<double>& v) {
  for (size_t i = 0; i < v.size(); ++i) checkFinite(field + "[" + std::to_string(i) + "]", v[i]);
}

// "in (-1, 1]", "> 0", ">= 0": what a number outside `valid` must be.
std::string intervalText(const camera_detail::Interval& valid) {
  auto number = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return std::string(buf);
  };
  if (valid.hi == HUGE_VAL) return (valid.lo_open ? "> " : ">= ") + number(valid.lo);
  if (valid.lo == -HUGE_VAL) return (valid.hi_open ? "< " : "<= ") + number(valid.hi);
  return std::string("in ") + (valid.lo_open ? "(" : "[") + number(valid.lo) + ", " + number(valid.hi) +
         (valid.hi_open ? ")" : "]");
}

}  // namespace

void CameraModel::validate() const {
  checkFinite("fx", fx), checkFinite("fy", fy), checkFinite("cx", cx), checkFinite("cy", cy);
  checkFinite("max_fov_deg", max_fov_deg);
  checkFinite("xi", xi), checkFinite("alpha", alpha), checkFinite("beta", beta);
  checkFinite("c", c), checkFinite("d", d), checkFinite("e", e);
  checkFinite("coeffs", coeffs), checkFinite("pol", pol), checkFinite("invpol", invpol);
  if (!(fx > 0.0)) fail("fx", "must be > 0");
  if (!(fy > 0.0)) fail("fy", "must be > 0");
  if (!(max_fov_deg > 0.0 && max_fov_deg < 360.0)) fail("max_fov_deg", "must be in (0, 360)");
  // The model's own parameters: kParams' intervals and counts, then its check().
  camera_detail::dispatch(type, [&](auto tag) {
    using Impl = typename decltype(tag)::Impl;
    for (const camera_detail::ParamField& f : Impl::kParams) {
      if (f.number) {
        if (f.valid.bounded() && !f.valid.contains(this->*f.number)) fail(f.key, "must be " + intervalText(f.valid));
        continue;
      }
      const auto count = static_cast<long long>((this->*f.list).size());
      if (count < f.min_count || count > f.max_count) {
        const std::string needs = f.min_count == f.max_count
                                      ? std::to_string(f.min_count)
                                      : std::to_string(f.min_count) + " to " + std::to_string(f.max_count);
        fail(f.key, std::string(modelTypeName(type)) + " needs " + needs + " values, got " + std::to_string(count));
      }
    }
    if constexpr (requires { Impl::check(*this, fail); }) Impl::check(*this, fail);
  });
}

namespace camera_detail {
namespace {

constexpr double kPi = M_PI;

// Smallest x in (x0, x1] with f(x) <= 0 given f(x0) > 0 >= f(x1), by bisection.
template <class F>
double bisect(F f, double x0, double x1) {
  for (int i = 0; i < 100 && x1 - x0 > 1e-15 * (1.0 + x1); ++i) {
    const double mid = 0.5 * (x0 + x1);
    (f(mid) > 0.0 ? x0 : x1) = mid;
  }
  return x0;
}

// Where g' first reaches 0 on (0, cap], or cap. A scan at cap/256 steps: a dip of g'
// below 0 narrower than that would be missed, which no lens curve has.
template <class G>
double increasingUpTo(const double* k, int n, double cap) {
  constexpr int kSteps = 256;
  double prev = 0.0;
  for (int i = 1; i <= kSteps; ++i) {
    const double t = cap * i / kSteps;
    if (!(G::dg(k, n, t) > 0.0)) {
      return bisect([&](double x) { return G::dg(k, n, x); }, prev, t);
    }
    prev = t;
  }
  return cap;
}

// Mei: the incidence angle whose ray lands at radius r on the unit plane, i.e. solves
// r = sin(theta) / (cos(theta) + xi); NaN past the fold.
double meiThetaOfRadius(double r, double xi) {
  const double s = r * xi / std::sqrt(1.0 + r * r);
  return s <= 1.0 ? std::atan(r) + std::asin(s) : NAN;
}

void ocamLimits(const CameraModel& m, double cap, Limits* lim) {
  const double* a = m.pol.data();
  const int n = static_cast<int>(m.pol.size());
  auto theta = [&](double rho) { return std::atan2(rho, -polyEval(a, n, rho)); };
  // d theta / d rho has the sign of rho pol'(rho) - pol(rho).
  auto growth = [&](double rho) { return rho * polyDeriv(a, n, rho) - polyEval(a, n, rho); };
  const double step = -a[0] / 64.0;
  double prev = 0.0;
  for (int i = 1; i <= 64 * 64; ++i) {
    const double rho = step * i;
    const bool grows = growth(rho) > 0.0;
    const double end = grows ? rho : bisect(growth, prev, rho);  // still increasing here
    if (theta(end) >= cap) {
      lim->max_r = bisect([&](double x) { return cap - theta(x); }, prev, end);
      lim->max_theta = cap;
      return;
    }
    if (!grows) {
      lim->max_theta = theta(end), lim->max_r = end;
      return;
    }
    prev = rho;
  }
  lim->max_theta = theta(prev), lim->max_r = prev;
}

}  // namespace

Limits computeLimits(const CameraModel& m) {
  // Only the polynomials' curves read the parameter vector.
  if (m.type != ModelType::kPolynomial && m.type != ModelType::kKannalaBrandt) return computeLimits(m, nullptr, 0);
  const ParamVector k(m);
  return computeLimits(m, k.data(), k.size());
}

Limits computeLimits(const CameraModel& m, const double* k, int n) {
  Limits lim;
  const double cap = std::min(0.5 * m.max_fov_deg * kPi / 180.0, kPi);
  double domain = kPi;
  switch (m.type) {
    case ModelType::kEquidistant:
    case ModelType::kEquisolid:
    case ModelType::kStereographic:
      break;
    case ModelType::kOrthographic:
      domain = 0.5 * kPi;
      break;
    case ModelType::kPolynomial:
      domain = increasingUpTo<Polynomial>(k, n, cap);
      break;
    case ModelType::kKannalaBrandt:
      domain = increasingUpTo<KannalaBrandt>(k, n, cap);
      break;
    case ModelType::kDoubleSphere: {  // Usenko et al. 2018: the valid set z > -w2 d1
      const double w1 = m.alpha <= 0.5 ? m.alpha / (1.0 - m.alpha) : (1.0 - m.alpha) / m.alpha;
      const double w2 = (w1 + m.xi) / std::sqrt(2.0 * w1 * m.xi + m.xi * m.xi + 1.0);
      domain = std::acos(-std::clamp(w2, -1.0, 1.0));
      break;
    }
    case ModelType::kEucm: {
      // z / d > -w with d = sqrt(beta sin^2 + cos^2), solved for cos(theta).
      const double w = m.alpha <= 0.5 ? m.alpha / (1.0 - m.alpha) : (1.0 - m.alpha) / m.alpha;
      const double w2b = w * w * m.beta;  // w <= 1
      domain = std::acos(-std::sqrt(w2b / (1.0 - w * w + w2b)));
      break;
    }
    case ModelType::kMei: {
      domain = std::acos(-(m.xi <= 1.0 ? m.xi : 1.0 / m.xi));
      // The radial distortion r (1 + k1 r^2 + k2 r^4) increases while
      // 1 + 3 k1 t + 5 k2 t^2 > 0 (t = r^2); its first positive root ends the domain.
      const double k1 = m.coeffs[0], k2 = m.coeffs[1];
      double t = HUGE_VAL;
      if (k2 == 0.0) {
        if (k1 < 0.0) t = -1.0 / (3.0 * k1);
      } else {
        const double disc = 9.0 * k1 * k1 - 20.0 * k2;
        if (disc >= 0.0) {
          for (double sign : {-1.0, 1.0}) {
            const double root = (-3.0 * k1 + sign * std::sqrt(disc)) / (10.0 * k2);
            if (root > 0.0) t = std::min(t, root);
          }
        }
      }
      const double theta_t = meiThetaOfRadius(std::sqrt(t), m.xi);
      if (theta_t < domain) domain = theta_t;  // false for NaN (past the fold) and inf
      break;
    }
    case ModelType::kOcam:
      ocamLimits(m, cap, &lim);
      domain = lim.max_theta;
      break;
  }
  lim.max_theta = std::min(cap, domain);
  lim.cos_max_theta = std::cos(lim.max_theta);
  if (m.type == ModelType::kPolynomial) lim.max_r = Polynomial::g(k, n, lim.max_theta);
  if (m.type == ModelType::kKannalaBrandt) lim.max_r = KannalaBrandt::g(k, n, lim.max_theta);
  lim.pol_size = static_cast<int>(m.pol.size());
  if (m.type == ModelType::kMei) {
    const double den = lim.cos_max_theta + m.xi;
    lim.max_r = den > 0.0 ? std::sin(lim.max_theta) / den : HUGE_VAL;
  }
  return lim;
}

}  // namespace camera_detail

double CameraModel::maxTheta() const { return camera_detail::computeLimits(*this).max_theta; }

bool CameraModel::project(const Eigen::Vector3d& point_in_cam, Eigen::Vector2d* pixel) const {
  return projectT(*this, point_in_cam.data(), pixel->data());
}

bool CameraModel::project(const Eigen::Vector3d& point_in_cam, Eigen::Vector2d* pixel,
                          Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const {
  using Jet = ceres::Jet<double, 3>;
  const Jet p[3] = {Jet(point_in_cam.x(), 0), Jet(point_in_cam.y(), 1),
                    Jet(point_in_cam.z(), 2)};
  Jet px[2];
  const camera_detail::ParamVector k(*this);
  const auto lim = camera_detail::computeLimits(*this, k.data(), k.size());
  if (!camera_detail::projectWithParams<camera_detail::Assoc::kProjection>(type, k.data(), k.size(), lim, p, px)) {
    return false;
  }
  *pixel = Eigen::Vector2d(px[0].a, px[1].a);
  if (d_pixel_d_point) {
    d_pixel_d_point->row(0) = px[0].v.transpose();
    d_pixel_d_point->row(1) = px[1].v.transpose();
  }
  return true;
}

bool CameraModel::unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_in_cam) const {
  const camera_detail::ParamVector k(*this);
  const auto lim = camera_detail::computeLimits(*this, k.data(), k.size());
  return camera_detail::dispatch(type, [&](auto tag) {
    return decltype(tag)::Impl::unproject(k.data(), k.size(), lim, pixel.data(), ray_in_cam->data());
  });
}

void CameraModel::projectMany(const Eigen::Matrix3Xd& points_in_cam, Eigen::Matrix2Xd* pixels,
                              std::vector<unsigned char>* ok) const {
  using camera_detail::Assoc;
  const camera_detail::ParamVector k(*this);
  const auto lim = camera_detail::computeLimits(*this, k.data(), k.size());
  const Eigen::Index n = points_in_cam.cols();
  pixels->resize(2, n);
  ok->assign(n, 0);
  camera_detail::dispatch(type, [&](auto tag) {
    using Impl = typename decltype(tag)::Impl;
    for (Eigen::Index i = 0; i < n; ++i) {
      double* px = pixels->col(i).data();
      (*ok)[i] = Impl::template project<Assoc::kProjection>(k.data(), k.size(), lim,
                                                            points_in_cam.col(i).data(), px);
      if (!(*ok)[i]) px[0] = px[1] = std::numeric_limits<double>::quiet_NaN();
    }
  });
}

void CameraModel::unprojectMany(const Eigen::Matrix2Xd& pixels, Eigen::Matrix3Xd* rays_in_cam,
                                std::vector<unsigned char>* ok) const {
  const camera_detail::ParamVector k(*this);
  const auto lim = camera_detail::computeLimits(*this, k.data(), k.size());
  const Eigen::Index n = pixels.cols();
  rays_in_cam->resize(3, n);
  ok->assign(n, 0);
  camera_detail::dispatch(type, [&](auto tag) {
    using Impl = typename decltype(tag)::Impl;
    for (Eigen::Index i = 0; i < n; ++i) {
      double* ray = rays_in_cam->col(i).data();
      (*ok)[i] = Impl::unproject(k.data(), k.size(), lim, pixels.col(i).data(), ray);
      if (!(*ok)[i]) ray[0] = ray[1] = ray[2] = std::numeric_limits<double>::quiet_NaN();
    }
  });
}

double maxThetaInImage(const CameraModel& model, int width, int height) {
  // Radial and affine models see their largest angle on the border (theta grows with a
  // norm of the pixel offset, which is convex); the whole border also covers mei's
  // tangential distortion.
  Eigen::Matrix2Xd border(2, 2 * (width + height));
  Eigen::Index k = 0;
  for (int u = 0; u < width; ++u) {
    border.col(k++) = Eigen::Vector2d(u, 0);
    border.col(k++) = Eigen::Vector2d(u, height - 1);
  }
  for (int v = 0; v < height; ++v) {
    border.col(k++) = Eigen::Vector2d(0, v);
    border.col(k++) = Eigen::Vector2d(width - 1, v);
  }
  Eigen::Matrix3Xd rays;
  std::vector<unsigned char> ok;
  model.unprojectMany(border, &rays, &ok);
  const double max_theta = model.maxTheta();
  double best = 0.0;
  for (Eigen::Index i = 0; i < k; ++i) {
    if (!ok[i]) return max_theta;  // part of the image is past the model's domain
    best = std::max(best, std::acos(std::clamp(rays(2, i), -1.0, 1.0)));
  }
  return std::min(best, max_theta);
}

}  // namespace fslab
