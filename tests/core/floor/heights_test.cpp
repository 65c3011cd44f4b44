// Honesty of the heights' sigma (issue 12): on synthetic scenes with sensor noise and a
// gain difference between the cameras, 90-98 % of the valid samples on the floor and on
// object tops, away from step edges, lie within 2 sigma of the true height at their own
// (X, Z) — and not so with sigma halved or doubled, so the band means something.
#include "core/floor/heights.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "core/floor/floor_pipeline.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"

namespace fslab {
namespace {

FloorParams paperParams() {
  FloorParams p;
  p.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  return p;
}

// Flat floor or object top at least `margin` from a height step (false: near a step).
bool awayFromSteps(const Scene& scene, double x, double z, double margin) {
  const double h = scene.heightAt(x, z);
  for (int k = 0; k < 16; ++k) {
    const double a = k * M_PI / 8;
    for (double r = 0.01; r <= margin + 1e-9; r += 0.01)
      if (std::abs(scene.heightAt(x + r * std::cos(a), z + r * std::sin(a)) - h) > 0.006) return false;
  }
  return true;
}

struct Coverage {
  int samples = 0;             // valid samples away from steps
  int within[3] = {0, 0, 0};   // within the band with sigma x 0.5, x 1, x 2
  double share(int k) const { return samples ? double(within[k]) / samples : 0; }
};

// Samples within `band` sigma (scaled by 0.5, 1 and 2) of the truth.
Coverage coverage(const Scene& scene, const FloorResult& result, double margin, double band = 2.0) {
  Coverage c;
  for (const FloorSample& s : result.samples) {
    if (!s.valid || !awayFromSteps(scene, s.point.x(), s.point.z(), margin)) continue;
    ++c.samples;
    const double err = std::abs(s.point.y() - scene.heightAt(s.point.x(), s.point.z()));
    const double scale[3] = {0.5, 1.0, 2.0};
    for (int k = 0; k < 3; ++k) c.within[k] += err <= band * scale[k] * s.sigma;
  }
  return c;
}

FloorResult run(const Scene& scene, const FloorParams& params) {
  const RenderedScene r = renderScene(scene);
  FloorPipeline pipeline;
  pipeline.configure(r.rig.left(), r.rig.right(), params);
  return pipeline.process(r.left, r.right);
}

// The band is honest with the true sigma and fails with half or twice it, for both
// subpixel methods.
void expectHonest(const Scene& scene, FloorParams params, const std::string& scene_name) {
  const RenderedScene r = renderScene(scene);
  for (SubpixelMethod method : {SubpixelMethod::kRefined, SubpixelMethod::kParabola}) {
    params.subpixel_method = method;
    const std::string what = scene_name + ", " + std::string(subpixelMethodName(method));
    SCOPED_TRACE(what);
    FloorPipeline pipeline;
    pipeline.configure(r.rig.left(), r.rig.right(), params);
    const FloorResult result = pipeline.process(r.left, r.right);
    // A patch is 31 px of 2.6 mm: samples within half a patch of a step see both levels.
    const double margin = 0.5 * params.patch_size * result.rect->psize();
    const Coverage c = coverage(scene, result, margin);
    std::printf("%s: %d samples, within 2 sigma: %.1f %% (sigma x0.5: %.1f %%, x2: %.1f %%)\n", what.c_str(),
                c.samples, 100 * c.share(1), 100 * c.share(0), 100 * c.share(2));
    ASSERT_GT(c.samples, 300);
    EXPECT_GE(c.share(1), 0.90);
    EXPECT_LE(c.share(1), 0.98);
    EXPECT_LT(c.share(0), 0.90);
    EXPECT_GT(c.share(2), 0.98);
  }
}

Scene floorOnly() {
  Scene s = builtinScene("floor");
  s.boxes.clear();
  s.cylinders.clear();
  s.ramps.clear();
  return s;
}

TEST(HeightSigma, FloorWithNoiseAndDarkerRightCamera) {
  Scene scene = floorOnly();
  scene.noise_sigma = 2.0;
  scene.gain_right = 0.97;
  expectHonest(scene, paperParams(), "floor, ssd, noise 2, right gain 0.97");
}

TEST(HeightSigma, BoxesWithNoiseAndDarkerRightCameraSsd) {
  Scene scene = builtinScene("floor");
  scene.noise_sigma = 2.0;
  scene.gain_right = 0.97;
  expectHonest(scene, paperParams(), "boxes, ssd, noise 2, right gain 0.97");
}

TEST(HeightSigma, BoxesWithNoiseAndGainZssd) {
  Scene scene = builtinScene("floor");
  scene.noise_sigma = 1.5;
  scene.gain_right = 0.85;
  FloorParams params = paperParams();
  params.cost = MatchCost::kZssd;
  params.corr_thresh = 85;  // the gain adds 0.15^2 of the texture's variance (floor_pipeline_test)
  expectHonest(scene, params, "boxes, zssd, noise 1.5, right gain 0.85");
}

// Integer disparities: each sigma holds the rounding (1/sqrt(12) px, the floor of an
// unknown true disparity's rounding), so it is never below that. The floor's true
// disparity is 0, an integer, where rounding loses nothing: the band then over-covers,
// and only its lower side is tested.
TEST(HeightSigma, BoxesIntegerDisparitiesHoldTheRounding) {
  Scene scene = builtinScene("floor");
  scene.noise_sigma = 2.0;
  scene.gain_right = 0.97;
  FloorParams params = paperParams();
  params.subpixel = false;
  const FloorResult result = run(scene, params);
  const Coverage c = coverage(scene, result, 0.5 * params.patch_size * result.rect->psize());
  std::printf("integer: %d samples, within 2 sigma: %.1f %%\n", c.samples, 100 * c.share(1));
  ASSERT_GT(c.samples, 300);
  EXPECT_GE(c.share(1), 0.90);
  for (const FloorSample& s : result.samples) {
    if (!s.valid) continue;
    const auto lo = triangulateFloorPixel(*result.rect, s.u, s.v, s.disparity - 0.5);
    const auto hi = triangulateFloorPixel(*result.rect, s.u, s.v, s.disparity + 0.5);
    ASSERT_TRUE(lo && hi);
    ASSERT_GE(s.sigma, 0.999 * std::abs(hi->y() - lo->y()) / std::sqrt(12.0)) << s.u << "," << s.v;
  }
}

// The sigma follows the error along the area, not only on average: in each 0.5 m band of
// distance the band holds 90-100 % of the samples and the rms sigma is within a factor
// 1.5 of the rms error (2 for the refined fit nearest the rig). (On this rig the near
// floor's errors are the larger ones: with the parabola 1.6 mm rms against 1.2 mm at 2 m,
// the sigma going from 1.7 to 0.85 mm with them; with the refined fit 0.6 and 0.23 mm.)
TEST(HeightSigma, HonestNearAndFar) {
  Scene scene = floorOnly();
  scene.noise_sigma = 2.0;
  scene.gain_right = 0.97;
  const RenderedScene r = renderScene(scene);
  for (SubpixelMethod method : {SubpixelMethod::kRefined, SubpixelMethod::kParabola}) {
    FloorParams params = paperParams();
    params.subpixel_method = method;
    FloorPipeline pipeline;
    pipeline.configure(r.rig.left(), r.rig.right(), params);
    const FloorResult result = pipeline.process(r.left, r.right);
    for (double z0 = 0; z0 > -2.0 + 1e-9; z0 -= 0.5) {
      SCOPED_TRACE("Z from " + std::to_string(z0) + " m, " + std::string(subpixelMethodName(method)));
      int n = 0, in = 0;
      double err2 = 0, sigma2 = 0;
      for (const FloorSample& s : result.samples) {
        if (!s.valid || s.point.z() > z0 || s.point.z() <= z0 - 0.5) continue;
        const double err = std::abs(s.point.y() - scene.heightAt(s.point.x(), s.point.z()));
        ++n;
        in += err <= 2 * s.sigma;
        err2 += err * err;
        sigma2 += s.sigma * s.sigma;
      }
      std::printf("%s: Z %.1f..%.1f m: %d samples, within 2 sigma %.1f %%, rms error %.2f mm, rms sigma %.2f mm\n",
                  std::string(subpixelMethodName(method)).c_str(), z0,
                  z0 - 0.5, n, 100.0 * in / std::max(n, 1), 1000 * std::sqrt(err2 / std::max(n, 1)),
                  1000 * std::sqrt(sigma2 / std::max(n, 1)));
      ASSERT_GT(n, 200);
      EXPECT_GE(double(in) / n, 0.90);
      const double ratio = std::sqrt(sigma2 / err2);
      EXPECT_GT(ratio, 1 / 1.5);
      // The refined fit's sigma over-covers in the nearest half metre (100 % within 2
      // sigma, rms sigma 1.8x the rms error of 0.6 mm): a known limit (heights.h,
      // kRefinedCorrelationShare), held to 2x there.
      const bool near_refined = method == SubpixelMethod::kRefined && z0 > -0.5;
      EXPECT_LT(ratio, near_refined ? 2.0 : 1.5);
    }
  }
}

}  // namespace
}  // namespace fslab

