// Camera model and calibration speed, every model on the same points:
//   BM_Projection/model      projectMany of 100k rays spread over the model's field of view
//   BM_ProjectionJacobian/model  CameraModel::project with the 2x3 Jacobian, per point
//   BM_Unprojection/model    unprojectMany of those rays' pixels
//   BM_Calibration/model     a single-camera calibration (no uncertainty, no
//                            cross-validation) of 15 noise-free synthetic board views
// Models are numbered in FSLAB_CAMERA_MODELS order; ocam is not calibrated here.
// Results: docs/performance.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "core/calib/calibrate.h"
#include "tests/core/calib/synthetic_views.h"
#include "tests/core/camera/test_models.h"

namespace fslab {
namespace {

CameraModel benchModel(benchmark::State& state) {
  const ModelType type = allModelTypes().at(static_cast<size_t>(state.range(0)));
  state.SetLabel(std::string(modelTypeName(type)));
  return testing::realisticModels(type).front();
}

Eigen::Matrix3Xd raysInView(const CameraModel& m, int n) {
  Eigen::Matrix3Xd rays(3, n);
  const double max_theta = m.maxTheta() * 0.999;
  for (int i = 0; i < n; ++i) {
    // Equal-area spiral over the cap up to max_theta.
    const double t = (i + 0.5) / n;
    const double theta = std::acos(1.0 - t * (1.0 - std::cos(max_theta)));
    rays.col(i) = testing::rayAt(theta, i * 2.399963229728653);
  }
  return rays;
}

void allModels(benchmark::internal::Benchmark* b) {
  for (size_t i = 0; i < allModelTypes().size(); ++i) b->Arg(static_cast<int>(i));
}

void BM_Projection(benchmark::State& state) {
  const CameraModel m = benchModel(state);
  const Eigen::Matrix3Xd rays = raysInView(m, 100000);
  Eigen::Matrix2Xd pixels;
  std::vector<unsigned char> ok;
  for (auto _ : state) {
    m.projectMany(rays, &pixels, &ok);
    benchmark::DoNotOptimize(pixels.data());
  }
  state.SetItemsProcessed(state.iterations() * rays.cols());
}
BENCHMARK(BM_Projection)->Apply(allModels)->Unit(benchmark::kMillisecond);

void BM_ProjectionJacobian(benchmark::State& state) {
  const CameraModel m = benchModel(state);
  const Eigen::Matrix3Xd rays = raysInView(m, 10000);
  Eigen::Vector2d px;
  Eigen::Matrix<double, 2, 3> J;
  for (auto _ : state) {
    for (Eigen::Index i = 0; i < rays.cols(); ++i) {
      benchmark::DoNotOptimize(m.project(rays.col(i), &px, &J));
    }
  }
  state.SetItemsProcessed(state.iterations() * rays.cols());
}
BENCHMARK(BM_ProjectionJacobian)->Apply(allModels)->Unit(benchmark::kMillisecond);

void BM_Unprojection(benchmark::State& state) {
  const CameraModel m = benchModel(state);
  Eigen::Matrix2Xd pixels;
  std::vector<unsigned char> ok;
  m.projectMany(raysInView(m, 100000), &pixels, &ok);
  Eigen::Matrix3Xd rays;
  for (auto _ : state) {
    m.unprojectMany(pixels, &rays, &ok);
    benchmark::DoNotOptimize(rays.data());
  }
  state.SetItemsProcessed(state.iterations() * pixels.cols());
}
BENCHMARK(BM_Unprojection)->Apply(allModels)->Unit(benchmark::kMillisecond);

void BM_Calibration(benchmark::State& state) {
  CameraModel truth = benchModel(state);
  const Eigen::Vector2i size(1280, 960);
  truth.fx *= 0.8, truth.fy *= 0.8, truth.cx = 641.3, truth.cy = 478.6;
  const CalibData data = testing::syntheticData(truth, size, 15, 80, 0.0, 11);
  CalibOptions opt;
  opt.model = truth.type;
  opt.uncertainty = false;
  opt.cross_validate = false;
  if (truth.type == ModelType::kPolynomial) opt.polynomial_terms = static_cast<int>(truth.coeffs.size());
  for (auto _ : state) benchmark::DoNotOptimize(calibrate(data, opt).cameras[0].rms_px);
}
BENCHMARK(BM_Calibration)->DenseRange(0, 8)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fslab
