// Uses fslab's installed core as another lab's program would: renders the built-in floor
// scene (known geometry), measures it with the floor-plane pipeline, and checks the
// heights against the scene's truth. Exit 0 when they agree, 1 when not.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/floor/floor_pipeline.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"

int main() {
  const fslab::Scene scene = fslab::builtinScene("floor");
  const fslab::RenderedScene r = fslab::renderScene(scene);
  fslab::FloorParams params;
  params.target_area = fslab::TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  fslab::FloorPipeline pipeline;
  pipeline.configure(r.rig.left(), r.rig.right(), params);
  const fslab::FloorResult result = pipeline.process(r.left, r.right);
  std::vector<double> errors;
  for (const fslab::FloorSample& s : result.samples)
    if (s.valid) errors.push_back(std::abs(s.point.y() - scene.heightAt(s.point.x(), s.point.z())));
  if (errors.empty()) {
    std::printf("no sample matched\n");
    return 1;
  }
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  const double median_mm = 1000 * errors[errors.size() / 2];
  std::printf("%zu samples, %.1f %% matched, median |error| %.2f mm\n", result.samples.size(),
              100 * result.valid_fraction, median_mm);
  return result.valid_fraction > 0.5 && median_mm < 3.0 ? 0 : 1;
}
