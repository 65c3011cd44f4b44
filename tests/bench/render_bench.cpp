// Synthetic-scene rendering speed. Target: the built-in floor scene, a 1536 x 1536 pair
// at supersample 2, in under 5 s on the project's 2-core machine. "CPU" is the process's
// CPU time over all render threads; "Time" is wall-clock.
#include <benchmark/benchmark.h>

#include "core/synth/renderer.h"
#include "core/synth/scene.h"

namespace {

void renderBuiltin(benchmark::State& state, const char* name) {
  fslab::Scene scene = fslab::builtinScene(name);
  scene.supersample = static_cast<int>(state.range(0));
  for (auto _ : state) {
    fslab::RenderedScene r = fslab::renderScene(scene);
    benchmark::DoNotOptimize(r.left.data);
  }
}

void BM_RenderFloorScene(benchmark::State& state) { renderBuiltin(state, "floor"); }
void BM_RenderRoadScene(benchmark::State& state) { renderBuiltin(state, "road"); }

}  // namespace

BENCHMARK(BM_RenderFloorScene)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_RenderRoadScene)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(2)->MeasureProcessCPUTime()->UseRealTime();
