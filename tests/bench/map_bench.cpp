// The fused map's speed beside the per-frame floor pipeline (floor_bench.cpp's
// BM_FloorFrame), on the built-in walk's world rendered at 1536^2 (core/synth/walk.h):
//   BM_MapFrame      one frame of `fslab-cli map` without reading the images: the pair
//                    measured with the rig file's poses (maps cached), moved by the
//                    frame's pose (the walk's, a new one each iteration) and fused
//   BM_MapFuseOnly   the fusion alone: one frame's observations into a map of the walk
// The goal (docs/performance.md, "Fused map"): a recording at >= 30 frames/s at 1536^2 on
// 2 cores, i.e. BM_MapFrame <= 33 ms.
#include <benchmark/benchmark.h>

#include "core/floor/height_map.h"
#include "core/synth/renderer.h"
#include "core/synth/walk.h"
#include "core/tasks/map_run.h"

namespace fslab {
namespace {

struct MapFixture {
  WalkOptions options;
  Scene scene;
  RenderedScene r;
  FloorFrame frame;
  MapFixture() {
    options.image_size = 1536;
    scene = walkScene(options);
    r = renderScene(scene);
    frame.left = r.left;
    frame.right = r.right;
  }
};

MapFixture& mapFixture() {
  static MapFixture f;
  return f;
}

void BM_MapFrame(benchmark::State& state) {
  MapFixture& f = mapFixture();
  MapRun run(f.scene.rig, walkFloorParams(), MapRunOptions{});
  long k = 0;
  std::size_t samples = 0;
  for (auto _ : state) {
    const Pose pose = walkLeftPose(f.scene, f.options, k++ % f.options.frames);
    const MapRunFrame r = run.addFrame(f.frame, &pose);
    samples = r.samples;
    benchmark::DoNotOptimize(r.fused.cells);
  }
  state.counters["samples"] = double(samples);
  state.counters["cells"] = double(run.map().size());
}
BENCHMARK(BM_MapFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MapFuseOnly(benchmark::State& state) {
  MapFixture& f = mapFixture();
  FloorPipeline pipeline;
  pipeline.configure(f.scene.rig.left(), f.scene.rig.right(), walkFloorParams());
  const FloorResult res = pipeline.process(f.r.left, f.r.right);
  HeightMap map;
  long k = 0;
  for (auto _ : state) {
    const Pose rig = walkRigPose(f.options, k++ % f.options.frames);
    const MapFrameStats st =
        map.addFrame(worldObservations(res.samples, rig.orientation.toRotationMatrix(), rig.position));
    benchmark::DoNotOptimize(st.cells);
  }
  state.counters["samples"] = double(res.samples.size());
}
BENCHMARK(BM_MapFuseOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace fslab
