// Objects pipeline speed (Yamaguchi's chapter) beside OpenCV's omnidirectional stereo on the same
// 960^2 synthetic road pair (170-degree equidistant lenses, 0.5 m baseline, 4 m up):
//   BM_ObjectsFrame          our whole per-frame pipeline: correction images (maps
//                            cached), ZNCC row matching with the left-right check,
//                            triangulation, background subtraction, clustering, models
//   BM_ObjectsMeasure        the same without extraction (correction + match + points)
//   BM_OmnidirStereoReconstruct  cv::omnidir::stereoReconstruct, RECTIFY_LONGLATI, SGBM
//                            (112 disparities, block 9) on a `mei` model fitted to the
//                            same lens by least squares over theta (fit error reported)
// Times: wall (real) and the whole process's CPU time (all threads). Counters: the mean
// wall time of each of our stages (ObjectsTimings), OpenCV's thread count; height
// errors |Y - true height| of each method's points against the scene (median and 90th
// percentile over points 0.1 m or more from any height edge, within 6 m of the rig),
// and the share of such points on object tops within 5 cm.
// Results: docs/performance.md, "Objects (Yamaguchi's chapter)".
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/objects/objects_pipeline.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"

namespace fslab {
namespace {

// The mei (unified) model maps theta to r = gamma sin(theta) / (cos(theta) + xi); fit
// gamma and xi to the equidistant r = f theta over the field of view. For a fixed xi the
// best gamma is linear least squares; xi by golden-section search.
struct MeiFit {
  double xi = 0, gamma = 0, rms_px = 0, max_px = 0;
};

MeiFit fitMei(double f, double max_theta) {
  auto evaluate = [&](double xi, MeiFit* out) {
    double ss = 0, sr = 0;
    const int n = 400;
    for (int i = 1; i <= n; ++i) {
      const double t = max_theta * i / n, s = std::sin(t) / (std::cos(t) + xi);
      ss += s * s, sr += s * f * t;
    }
    const double gamma = sr / ss;
    double e2 = 0, emax = 0;
    for (int i = 1; i <= n; ++i) {
      const double t = max_theta * i / n, e = gamma * std::sin(t) / (std::cos(t) + xi) - f * t;
      e2 += e * e, emax = std::max(emax, std::abs(e));
    }
    if (out) *out = MeiFit{xi, gamma, std::sqrt(e2 / n), emax};
    return e2;
  };
  double a = 0, b = 5;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 100; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (evaluate(c, nullptr) < evaluate(d, nullptr)) {
      b = d;
    } else {
      a = c;
    }
  }
  MeiFit fit;
  evaluate((a + b) / 2, &fit);
  return fit;
}

struct Fixture {
  Scene scene = builtinScene("road");
  RenderedScene road, bg;
  std::unique_ptr<ObjectsPipeline> pipeline;
  MeiFit mei;
  Fixture() {
    road = renderScene(scene);
    bg = renderScene(builtinScene("road-background"));
    pipeline = std::make_unique<ObjectsPipeline>(road.rig, ObjectsParams{});
    pipeline->setBackground(std::vector<FrameImages>{FrameImages::pair(bg.left, bg.right)});
    const CameraModel& m = road.rig.left().model;
    mei = fitMei(m.fx, m.max_fov_deg / 2 * M_PI / 180);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// Height-error statistics of world points against the scene.
struct HeightErrors {
  double median = NAN, p90 = NAN, top_within_5cm = 0;
  int points = 0;
};

HeightErrors heightErrors(const Scene& scene, const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> all;
  int top = 0, top_good = 0;
  for (const Eigen::Vector3d& p : points) {
    if (std::hypot(p.x(), p.z()) > 6) continue;
    const double h = scene.heightAt(p.x(), p.z());
    bool edge = false;
    for (int k = 0; k < 8 && !edge; ++k) {
      const double a = k * M_PI / 4;
      edge = std::abs(scene.heightAt(p.x() + 0.1 * std::cos(a), p.z() + 0.1 * std::sin(a)) - h) > 0.01;
    }
    if (edge) continue;
    const double e = std::abs(p.y() - h);
    all.push_back(e);
    if (h > 0.5) ++top, top_good += e < 0.05;
  }
  HeightErrors r;
  r.points = static_cast<int>(all.size());
  if (all.empty()) return r;
  std::sort(all.begin(), all.end());
  r.median = all[all.size() / 2];
  r.p90 = all[all.size() * 9 / 10];
  r.top_within_5cm = top ? double(top_good) / top : 0;
  return r;
}

void report(benchmark::State& state, const HeightErrors& e) {
  state.counters["height_err_median_mm"] = e.median * 1000;
  state.counters["height_err_p90_mm"] = e.p90 * 1000;
  state.counters["top_within_5cm"] = e.top_within_5cm;
  state.counters["eval_points"] = e.points;
}

void BM_ObjectsFrame(benchmark::State& state) {
  Fixture& f = fixture();
  const FrameImages frame = FrameImages::pair(f.road.left, f.road.right);
  ObjectsResult r;
  ObjectsTimings sum;
  for (auto _ : state) {
    r = f.pipeline->process(frame);
    benchmark::DoNotOptimize(r.objects.data());
    sum.rectify_ms += r.timings.rectify_ms, sum.match_ms += r.timings.match_ms;
    sum.triangulate_ms += r.timings.triangulate_ms, sum.extract_ms += r.timings.extract_ms;
  }
  // Mean wall time of each stage (ObjectsTimings) per frame.
  const double n = std::max<double>(1, state.iterations());
  state.counters["rectify_ms"] = sum.rectify_ms / n;
  state.counters["match_ms"] = sum.match_ms / n;
  state.counters["triangulate_ms"] = sum.triangulate_ms / n;
  state.counters["extract_ms"] = sum.extract_ms / n;
  state.counters["objects"] = r.objects.size();
  state.counters["cv_threads"] = cv::getNumThreads();  // our parallel stages run on OpenCV's pool
  report(state, heightErrors(f.scene, r.measurement.cloud.points));
}
BENCHMARK(BM_ObjectsFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->MinTime(3);

void BM_ObjectsMeasure(benchmark::State& state) {
  Fixture& f = fixture();
  const FrameImages frame = FrameImages::pair(f.road.left, f.road.right);
  StereoMeasurement m;
  for (auto _ : state) {
    m = f.pipeline->measure(frame);
    benchmark::DoNotOptimize(m.cloud.points.data());
  }
  state.counters["match_ms"] = m.timings.match_ms;
}
BENCHMARK(BM_ObjectsMeasure)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->MinTime(3);

void BM_OmnidirStereoReconstruct(benchmark::State& state) {
  Fixture& f = fixture();
  const RigCamera& L = f.road.rig.left();
  const RigCamera& R = f.road.rig.right();
  cv::Matx33d K(f.mei.gamma, 0, L.model.cx, 0, f.mei.gamma, L.model.cy, 0, 0, 1);
  const cv::Matx14d D(0, 0, 0, 0);
  const cv::Mat xi = (cv::Mat_<double>(1, 1) << f.mei.xi);
  // OpenCV's stereo extrinsics: x_right = R x_left + T.
  const Eigen::Matrix3d rl = L.pose->orientation.toRotationMatrix(), rr = R.pose->orientation.toRotationMatrix();
  const Eigen::Matrix3d r_rl = rr.transpose() * rl;
  const Eigen::Vector3d t_rl = rr.transpose() * (L.pose->position - R.pose->position);
  cv::Mat Rm, Tm;
  cv::eigen2cv(r_rl, Rm);
  cv::eigen2cv(t_rl, Tm);
  const cv::Size size(961, 961);
  // Longitude-latitude angles over [0, pi] on both axes.
  const cv::Matx33d Knew(size.width / M_PI, 0, 0, 0, size.height / M_PI, 0, 0, 0, 1);
  cv::Mat disparity, rec1, rec2, cloud;
  for (auto _ : state) {
    cv::omnidir::stereoReconstruct(f.road.left, f.road.right, K, D, xi, K, D, xi, Rm, Tm,
                                   cv::omnidir::RECTIFY_LONGLATI, 112, 9, disparity, rec1, rec2, size, Knew, cloud,
                                   cv::omnidir::XYZ);
    benchmark::DoNotOptimize(cloud.data);
  }
  // Its cloud is in the left camera's rectified frame (R1 from omnidir::stereoRectify).
  cv::Mat R1, R2;
  cv::omnidir::stereoRectify(Rm, Tm, R1, R2);
  Eigen::Matrix3d r1;
  cv::cv2eigen(R1, r1);
  const Eigen::Matrix3d world_from_rect1 = rl * r1.transpose();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < static_cast<int>(cloud.total()); ++i) {
    const cv::Vec3f p = cloud.at<cv::Vec3f>(i);
    pts.push_back(world_from_rect1 * Eigen::Vector3d(p[0], p[1], p[2]) + L.pose->position);
  }
  report(state, heightErrors(f.scene, pts));
  state.counters["mei_xi"] = f.mei.xi;
  state.counters["cv_threads"] = cv::getNumThreads();  // the pool OpenCV may use inside
  state.counters["mei_fit_rms_px"] = f.mei.rms_px;
  state.counters["mei_fit_max_px"] = f.mei.max_px;
}
BENCHMARK(BM_OmnidirStereoReconstruct)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->MinTime(3);

}  // namespace
}  // namespace fslab
