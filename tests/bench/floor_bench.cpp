// Floor pipeline speed beside its OpenCV peers on the same synthetic floor-scene pair
// (the floor-plane rectification paper's setup, 1536^2, 214 degrees):
//   BM_FloorMatchDense   our bidirectional SSD, patch 31, +-10 px, every usable pixel
//                        (/threads/vectorised/method: 0 threads = OpenCV's default, all
//                        cores; method 0 refined, 1 parabola)
//   BM_StereoBM          cv::StereoBM, minDisparity -16, numDisparities 32, blockSize 31
//                        (/threads, likewise)
//   BM_StereoSGBM        cv::StereoSGBM on the same rectified pair
//   BM_FloorFrame*       remap + match + heights for a whole frame, maps cached
//                        (/dense/method: refined or parabola subpixel)
//   BM_FloorRebuildAndDenseFrame  new target area -> new maps, then a dense frame
//   BM_FloorMapsOnly/step  the maps alone, interpolated on the default grid or exact
//   BM_ConventionalPipeline  cv::fisheye stereo rectification to pinhole, StereoSGBM,
//                        reprojection, transform to world, a height grid; its height
//                        error on object tops and coverage are reported as counters
// Results: docs/performance.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "core/floor/floor_pipeline.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"

namespace fslab {
namespace {

struct Fixture {
  Scene scene = builtinScene("floor");
  RenderedScene r;
  FloorParams params;
  FloorPipeline pipeline;
  FloorResult rectified;
  Fixture() {
    r = renderScene(scene);
    params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
    pipeline.configure(r.rig.left(), r.rig.right(), params);
    rectified = pipeline.process(r.left, r.right);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// Runs a benchmark on state.range(0) threads of OpenCV's pool (0: OpenCV's default, all
// cores), restoring the default afterwards; labels the run with the count.
class ThreadCount {
 public:
  explicit ThreadCount(benchmark::State& state) : saved_(cv::getNumThreads()) {
    if (state.range(0) > 0) cv::setNumThreads(static_cast<int>(state.range(0)));
    state.SetLabel(std::to_string(cv::getNumThreads()) + " thread(s)");
  }
  ~ThreadCount() { cv::setNumThreads(saved_); }

 private:
  int saved_;
};

// The dense match; the second argument 0 forces the portable path (what runs on a CPU
// without AVX2), 1 lets the AVX2 kernel run where the CPU has it; the third is the
// subpixel method, 0 refined (the default), 1 parabola (the matcher before issue 15).
void BM_FloorMatchDense(benchmark::State& state) {
  Fixture& f = fixture();
  ThreadCount threads(state);
  MatchOptions o = MatchOptions::fromFloorParams(f.params);
  o.sample = 1;
  o.vectorised = state.range(1) != 0;
  o.subpixel_method = state.range(2) == 0 ? SubpixelMethod::kRefined : SubpixelMethod::kParabola;
  const auto& maps = *f.rectified.maps;
  for (auto _ : state) {
    cv::Mat d = matchBidirectional(f.rectified.rect_left, f.rectified.rect_right, maps.left_valid,
                                   maps.right_valid, maps.usable, o);
    benchmark::DoNotOptimize(d.data);
  }
  state.counters["pixels"] = f.rectified.rect_left.total();
  state.SetLabel(std::to_string(cv::getNumThreads()) + " thread(s)" + (o.vectorised ? "" : ", portable") + ", " +
                 std::string(subpixelMethodName(o.subpixel_method)));
}
BENCHMARK(BM_FloorMatchDense)
    ->Args({0, 1, 0})
    ->Args({0, 1, 1})
    ->Args({1, 1, 0})
    ->Args({1, 1, 1})
    ->Args({0, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_StereoBM(benchmark::State& state) {
  Fixture& f = fixture();
  ThreadCount threads(state);
  auto bm = cv::StereoBM::create(32, 31);
  bm->setMinDisparity(-16);
  cv::Mat disp;
  for (auto _ : state) {
    bm->compute(f.rectified.rect_left, f.rectified.rect_right, disp);
    benchmark::DoNotOptimize(disp.data);
  }
}
BENCHMARK(BM_StereoBM)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StereoSGBM(benchmark::State& state) {
  Fixture& f = fixture();
  auto sgbm = cv::StereoSGBM::create(-16, 32, 7, 8 * 49, 32 * 49);
  cv::Mat disp;
  for (auto _ : state) {
    sgbm->compute(f.rectified.rect_left, f.rectified.rect_right, disp);
    benchmark::DoNotOptimize(disp.data);
  }
}
BENCHMARK(BM_StereoSGBM)->Unit(benchmark::kMillisecond)->UseRealTime();

// /dense/method: dense (1) or the sample grid (0); the subpixel method, 0 = refined (the
// default), 1 = parabola (the paper's estimator, what BM_FloorFrame measured before
// issue 15).
void BM_FloorFrame(benchmark::State& state) {
  Fixture& f = fixture();
  const bool dense = state.range(0) != 0;
  FloorParams params = f.params;
  params.subpixel_method = state.range(1) == 0 ? SubpixelMethod::kRefined : SubpixelMethod::kParabola;
  FloorPipeline pipeline;
  pipeline.configure(f.r.rig.left(), f.r.rig.right(), params);
  for (auto _ : state) {
    FloorResult res = pipeline.process(f.r.left, f.r.right, {.dense = dense, .grid = false});
    benchmark::DoNotOptimize(res.samples.data());
  }
  state.SetLabel(std::string(dense ? "dense, " : "sample 20, ") +
                 std::string(subpixelMethodName(params.subpixel_method)));
}
BENCHMARK(BM_FloorFrame)
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_FloorRebuildAndDenseFrame(benchmark::State& state) {
  Fixture& f = fixture();
  FloorPipeline pipeline;
  FloorParams params = f.params;
  int k = 0;
  for (auto _ : state) {
    // A drag: the target area moves by 1 cm each step, so every step needs new maps.
    params.target_area.center.x() = -0.4 + 0.01 * (k++ % 10);
    pipeline.configure(f.r.rig.left(), f.r.rig.right(), params);
    FloorResult res = pipeline.process(f.r.left, f.r.right, {.dense = true, .grid = false});
    benchmark::DoNotOptimize(res.disparity.data);
  }
}
BENCHMARK(BM_FloorRebuildAndDenseFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// The maps of both cameras, rebuilt into the same buffers as FloorPipeline does; the
// argument is MapGrid::step (6: interpolated between exact nodes, the default; 1: every
// pixel projected exactly).
void BM_FloorMapsOnly(benchmark::State& state) {
  Fixture& f = fixture();
  MapGrid grid;
  grid.step = static_cast<int>(state.range(0));
  RectificationMaps maps;
  for (auto _ : state) {
    FloorRectification rect(f.r.rig.left().pose->position, f.r.rig.right().pose->position, f.params);
    buildRectificationMaps(rect, f.r.rig.left(), f.r.rig.right(), &maps, grid);
    benchmark::DoNotOptimize(maps.usable.data);
  }
  state.SetLabel(grid.step == 1 ? "exact" : "grid " + std::to_string(grid.step));
}
BENCHMARK(BM_FloorMapsOnly)->Arg(6)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The pipeline a user would otherwise build with OpenCV alone.
void BM_ConventionalPipeline(benchmark::State& state) {
  Fixture& f = fixture();
  const RigCamera& L = f.r.rig.left();
  const RigCamera& R = f.r.rig.right();
  // The equidistant model is cv::fisheye's with D = 0.
  cv::Matx33d K1(L.model.fx, 0, L.model.cx, 0, L.model.fy, L.model.cy, 0, 0, 1);
  cv::Matx33d K2(R.model.fx, 0, R.model.cx, 0, R.model.fy, R.model.cy, 0, 0, 1);
  cv::Vec4d D(0, 0, 0, 0);
  // right_from_left = right_cam_from_world * world_from_left_cam.
  const Eigen::Matrix3d Rwl = L.pose->orientation.toRotationMatrix();
  const Eigen::Matrix3d Rwr = R.pose->orientation.toRotationMatrix();
  const Eigen::Matrix3d Rrl = Rwr.transpose() * Rwl;
  const Eigen::Vector3d trl = Rwr.transpose() * (L.pose->position - R.pose->position);
  cv::Matx33d Rcv;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rcv(i, j) = Rrl(i, j);
  cv::Vec3d Tcv(trl.x(), trl.y(), trl.z());
  const cv::Size size(L.width, L.height), out_size(1024, 1024);
  cv::Mat R1, R2, P1, P2, Q;
  cv::fisheye::stereoRectify(K1, D, K2, D, size, Rcv, Tcv, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, out_size,
                             0.0, 1.0);
  // stereoRectify's automatic focal length comes from the image border, which for a
  // 214-degree lens lies beyond 90 degrees and has no pinhole image: keep its rotations
  // and choose the pinhole views a user would: 1024^2, +-60 degrees.
  {
    const double f = 0.5 * out_size.width / std::tan(60.0 * M_PI / 180.0);
    const double c = 0.5 * (out_size.width - 1);
    const double baseline = trl.norm();
    P1 = (cv::Mat_<double>(3, 4) << f, 0, c, 0, 0, f, c, 0, 0, 0, 1, 0);
    P2 = (cv::Mat_<double>(3, 4) << f, 0, c, -f * baseline, 0, f, c, 0, 0, 0, 1, 0);
    Q = (cv::Mat_<double>(4, 4) << 1, 0, 0, -c, 0, 1, 0, -c, 0, 0, 0, f, 0, 0, 1.0 / baseline, 0);
  }
  cv::Mat m1x, m1y, m2x, m2y;
  cv::fisheye::initUndistortRectifyMap(K1, D, R1, P1, out_size, CV_32FC1, m1x, m1y);
  cv::fisheye::initUndistortRectifyMap(K2, D, R2, P2, out_size, CV_32FC1, m2x, m2y);
  auto sgbm = cv::StereoSGBM::create(0, 128, 7, 8 * 49, 32 * 49, 1, 0, 10, 100, 2, cv::StereoSGBM::MODE_SGBM);
  Eigen::Matrix3d R1e;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R1e(i, j) = R1.at<double>(i, j);
  const Eigen::Matrix3d world_from_rect = Rwl * R1e.transpose();
  const TargetArea& area = f.params.target_area;
  const double cell = f.params.grid_cell;
  const int cols = static_cast<int>(std::ceil(area.width / cell)), rows = static_cast<int>(std::ceil(area.length / cell));
  std::vector<double> sum, count;
  for (auto _ : state) {
    cv::Mat l, r, disp, xyz;
    cv::remap(f.r.left, l, m1x, m1y, cv::INTER_LINEAR);
    cv::remap(f.r.right, r, m2x, m2y, cv::INTER_LINEAR);
    sgbm->compute(l, r, disp);
    cv::Mat dispf;
    disp.convertTo(dispf, CV_32F, 1.0 / 16.0);
    cv::reprojectImageTo3D(dispf, xyz, Q, true);
    sum.assign(size_t(cols) * rows, 0.0);
    count.assign(size_t(cols) * rows, 0.0);
    for (int v = 0; v < xyz.rows; ++v)
      for (int u = 0; u < xyz.cols; ++u) {
        const cv::Vec3f p = xyz.at<cv::Vec3f>(v, u);
        if (dispf.at<float>(v, u) <= 0 || std::abs(p[2]) > 1000) continue;
        const Eigen::Vector3d w = world_from_rect * Eigen::Vector3d(p[0], p[1], p[2]) + L.pose->position;
        const int i = static_cast<int>(std::floor((w.x() - (area.center.x() - area.width / 2)) / cell));
        const int j = static_cast<int>(std::floor((w.z() - (area.center.z() - area.length / 2)) / cell));
        if (i < 0 || j < 0 || i >= cols || j >= rows) continue;
        sum[size_t(j) * cols + i] += w.y();
        count[size_t(j) * cols + i] += 1;
      }
  }
  // Accuracy of the last run: cell means against the truth at cell centres.
  std::vector<double> top_err, all_err;
  int covered = 0;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const size_t k = size_t(j) * cols + i;
      if (count[k] == 0) continue;
      ++covered;
      const double x = area.center.x() - area.width / 2 + (i + 0.5) * cell;
      const double z = area.center.z() - area.length / 2 + (j + 0.5) * cell;
      const double truth = f.scene.heightAt(x, z);
      const double err = std::abs(sum[k] / count[k] - truth);
      all_err.push_back(err);
      if (truth > 0.005) top_err.push_back(err);
    }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  state.counters["coverage_pct"] = 100.0 * covered / (double(cols) * rows);
  state.counters["top_median_err_mm"] = 1000.0 * median(top_err);
  state.counters["all_median_err_mm"] = 1000.0 * median(all_err);
}
BENCHMARK(BM_ConventionalPipeline)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// Our pipeline's figures for the same grid, for the comparison table.
void BM_OursGridAccuracy(benchmark::State& state) {
  Fixture& f = fixture();
  FloorResult res;
  for (auto _ : state) res = f.pipeline.process(f.r.left, f.r.right, {.dense = true, .grid = true});
  std::vector<double> top_err, all_err;
  int covered = 0;
  for (const HeightCell& c : res.grid->cells) {
    if (c.count == 0) continue;
    ++covered;
    const double truth = f.scene.heightAt(c.center_xz.x(), c.center_xz.y());
    all_err.push_back(std::abs(c.mean - truth));
    if (truth > 0.005) top_err.push_back(std::abs(c.mean - truth));
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  state.counters["coverage_pct"] = 100.0 * covered / double(res.grid->cells.size());
  state.counters["top_median_err_mm"] = 1000.0 * median(top_err);
  state.counters["all_median_err_mm"] = 1000.0 * median(all_err);
}
BENCHMARK(BM_OursGridAccuracy)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace fslab
