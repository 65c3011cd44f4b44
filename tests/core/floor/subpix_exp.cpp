// scratch experiment: parabola vs LK refinement
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>
#include <gtest/gtest.h>
#include <Eigen/Dense>
#include "core/floor/floor_pipeline.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"

namespace fslab {
namespace {
enum class Region { kFloor, kTop, kEdge };
Region classify(const Scene& scene, double x, double z) {
  const double h = scene.heightAt(x, z);
  for (int k = 0; k < 16; ++k) {
    const double a = k * M_PI / 8;
    for (double r : {0.01, 0.02})
      if (std::abs(scene.heightAt(x + r * std::cos(a), z + r * std::sin(a)) - h) > 0.006) return Region::kEdge;
  }
  return h > 0.005 ? Region::kTop : Region::kFloor;
}
double q(std::vector<double> v, double p) { std::sort(v.begin(), v.end()); return v.empty()?NAN: v[std::min(v.size()-1, size_t(p*(v.size()-1)+0.5))]; }

double sampleRow(const uchar* r, int w, double x) {
  int x0 = (int)std::floor(x); double f = x - x0;
  if (x0 < 0 || x0 + 1 >= w) return NAN;
  return r[x0] * (1 - f) + r[x0 + 1] * f;
}

// LK with gain/offset, iterations; returns delta total
double lk(const cv::Mat& L, const cv::Mat& R, int u, int v, double d0, int half, int iters, bool gain, double* sig, bool sym=false) {
  double d = d0;
  for (int it = 0; it < iters; ++it) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero(); Eigen::Vector3d bvec = Eigen::Vector3d::Zero();
    double sll = 0; int n = 0;
    for (int y = v - half; y <= v + half; ++y) {
      const uchar* l = L.ptr<uchar>(y); const uchar* r = R.ptr<uchar>(y);
      for (int x = u - half; x <= u + half; ++x) {
        double rv = sampleRow(r, R.cols, x + d), rp = sampleRow(r, R.cols, x + d + 1), rm = sampleRow(r, R.cols, x + d - 1);
        double g = 0.5 * (rp - rm);
        if (sym) g = 0.5 * g + 0.25 * (double(l[x+1]) - l[x-1]);
        Eigen::Vector3d j(gain ? rv : 0, 1, g);
        double lv = l[x] - (gain ? 0 : rv);
        A += j * j.transpose(); bvec += j * lv; sll += lv*lv; ++n;
      }
    }
    if (!gain) { A(0,0) = 1; }
    Eigen::Vector3d p = A.ldlt().solve(bvec);
    double a = gain ? p(0) : 1;
    double step = p(2) / a;
    // residual
    double res = (sll - p.dot(bvec)) / (n - 3);
    if (sig) *sig = std::sqrt(res / A(2,2)) / a; // rough
    d += step;
    if (std::abs(step) < 1e-4) break;
  }
  return d;
}

TEST(Exp, Compare) {
  Scene scene = builtinScene("floor");
  scene.noise_sigma = 1.5; scene.gain_right = 0.96;
  RenderedScene r = renderScene(scene);
  FloorParams p; p.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  FloorPipeline pl; pl.configure(r.rig.left(), r.rig.right(), p);
  FloorResult res = pl.process(r.left, r.right);
  p.subpixel_method = SubpixelMethod::kParabola; pl.configure(r.rig.left(), r.rig.right(), p);
  FloorResult pres = pl.process(r.left, r.right);
  p.subpixel = false; pl.configure(r.rig.left(), r.rig.right(), p);
  FloorResult ires = pl.process(r.left, r.right);
  const int half = 15;
  const char* names[] = {"parabola", "lk1 gain h15", "refined(pipeline)", "lk5", "lk5 h10"};
  std::vector<double> fl[5], tp[5], tf[5];
  for (size_t i = 0; i < res.samples.size(); ++i) {
    const FloorSample& s = res.samples[i];
    const FloorSample& si = ires.samples[i];
    if (!s.valid || !si.valid) continue;
    Region reg = classify(scene, s.point.x(), s.point.z());
    if (reg == Region::kEdge) continue;
    double d[5];
    d[0] = pres.samples[i].disparity; if (!pres.samples[i].valid) continue;
    d[1] = lk(res.rect_left, res.rect_right, s.u, s.v, si.disparity, half, 1, true, nullptr);
    d[2] = s.disparity;
    d[3] = lk(res.rect_left, res.rect_right, s.u, s.v, si.disparity, half, 5, true, nullptr);
    d[4] = lk(res.rect_left, res.rect_right, s.u, s.v, si.disparity, 10, 5, true, nullptr);
    for (int k = 0; k < 5; ++k) {
      auto pt = triangulateFloorPixel(*res.rect, s.u, s.v, d[k]);
      double e = std::abs(pt->y() - scene.heightAt(pt->x(), pt->z()));
      (reg == Region::kFloor ? fl[k] : tp[k]).push_back(e);
      if (reg == Region::kTop) { bool far = true; double h = scene.heightAt(s.point.x(), s.point.z());
        for (int a = 0; a < 16; ++a) for (double rr = 0.01; rr <= 0.045; rr += 0.005) far = far && std::abs(scene.heightAt(s.point.x() + rr*std::cos(a*M_PI/8), s.point.z() + rr*std::sin(a*M_PI/8)) - h) < 0.006;
        if (far) tf[k].push_back(e); }
    }
  }
  for (int k = 0; k < 5; ++k)
    std::printf("%-22s floor n=%zu p50 %.2f p90 %.2f mm | top n=%zu p50 %.2f p90 %.2f mm\n", names[k], fl[k].size(),
                1000*q(fl[k],.5), 1000*q(fl[k],.9), tp[k].size(), 1000*q(tp[k],.5), 1000*q(tp[k],.9)); for (int k = 0; k < 5; ++k) std::printf("%-22s far tops n=%zu p50 %.2f p90 %.2f\n", names[k], tf[k].size(), 1000*q(tf[k],.5), 1000*q(tf[k],.9));
}
}  // namespace
}  // namespace fslab
