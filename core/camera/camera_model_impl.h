// The per-point projection of every model, inline, for hot loops and for least squares.
//
//   template <typename T>
//   bool fslab::projectT(const CameraModel&, const T point_in_cam[3], T pixel[2]);
//
// T is double, float or ceres::Jet (the model's parameters stay double). Include
// ceres/jet.h before using it with Jets; this header does not need Ceres.
//
//   template <Assoc A, typename P, typename T>
//   bool fslab::camera_detail::projectWithParams(ModelType, const P* k, int n, const Limits&,
//                                                const T point_in_cam[3], T pixel[2]);
//
// The same formula on a parameter vector k (modelParams' layout), for the calibration
// solver: P = T = ceres::Jet differentiates with respect to the parameters too. The scalar
// parts decide the domain checks only, so autodiff sees one smooth formula per point,
// also on the optical axis. projectT computes the model's limits (maxTheta) on every
// call, which for polynomial, kannala_brandt and ocam is a scan of the curve: in loops
// over many points use the overload taking camera_detail::Limits, or projectMany.
//
// Which models go past 180 degrees FOV: equidistant, equisolid, stereographic (< 360),
// polynomial and kannala_brandt (while g increases), double_sphere and eucm (up to their
// w bounds, see sphere_models.h), mei with xi > 1, ocam. orthographic stops at 180
// (theta <= 90 deg); mei with xi <= 1 stops at theta < acos(-xi).
#pragma once

#include <utility>

#include "core/camera/camera_model.h"
#include "core/camera/model_common.h"
#include "core/camera/ocam_model.h"
#include "core/camera/radial_models.h"
#include "core/camera/sphere_models.h"

namespace fslab {
namespace camera_detail {

template <ModelType kType>
struct ModelTag {
  static constexpr ModelType type = kType;
  using Impl = Model<kType>;
};

// Calls f(ModelTag<type>{}) for the model's type: the one switch over models, so that
// loops run inside f with the model fixed at compile time.
template <class F>
inline decltype(auto) dispatch(ModelType type, F&& f) {
  switch (type) {
#define FSLAB_CASE(e, name) \
  case ModelType::e:        \
    return std::forward<F>(f)(ModelTag<ModelType::e>{});
    FSLAB_CAMERA_MODELS(FSLAB_CASE)
#undef FSLAB_CASE
  }
  return std::forward<F>(f)(ModelTag<ModelType::kEquidistant>{});  // unreachable
}

// A model's parameter vector (modelParams' layout), on the stack where it fits: for
// per-point calls.
class ParamVector {
 public:
  explicit ParamVector(const CameraModel& model);
  const double* data() const { return heap_.empty() ? small_ : heap_.data(); }
  int size() const { return n_; }

 private:
  static constexpr int kSmall = 16;  // every calibratable model
  double small_[kSmall];
  std::vector<double> heap_;
  int n_ = 0;
};

template <Assoc A, typename P, typename T>
inline bool projectWithParams(ModelType type, const P* k, int n, const Limits& limits,
                              const T point_in_cam[3], T pixel[2]) {
  return dispatch(type, [&](auto tag) {
    return decltype(tag)::Impl::template project<A>(k, n, limits, point_in_cam, pixel);
  });
}

}  // namespace camera_detail

template <typename T>
inline bool projectT(const CameraModel& model, const camera_detail::Limits& limits,
                     const T point_in_cam[3], T pixel[2]) {
  const camera_detail::ParamVector k(model);
  return camera_detail::projectWithParams<camera_detail::Assoc::kProjection>(
      model.type, k.data(), k.size(), limits, point_in_cam, pixel);
}

template <typename T>
inline bool projectT(const CameraModel& model, const T point_in_cam[3], T pixel[2]) {
  const camera_detail::ParamVector k(model);
  return camera_detail::projectWithParams<camera_detail::Assoc::kProjection>(
      model.type, k.data(), k.size(), camera_detail::computeLimits(model, k.data(), k.size()), point_in_cam,
      pixel);
}

}  // namespace fslab
