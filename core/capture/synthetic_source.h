// A synthetic stereo source for demos and tests: a scene (built-in "floor", "road", or
// a scene file) rendered through its rig, with motion: the scene's first box (one is
// added at the truth area's centre if it has none) travels round a circle on the base
// plane, one step per frame, `motion_steps` steps per turn. The steps are rendered once,
// on a background thread, and then repeat; timestamps advance by exactly one period.
#pragma once

#include <memory>
#include <string>

#include "core/capture/frame_source.h"

namespace fslab {

struct SyntheticOptions {
  double fps = 10;
  int motion_steps = 8;
  double motion_radius_m = 0.15;
  bool realtime = true;       // frames at fps; false: as fast as popped
  long frames = 0;            // then End; 0 = endless
  double image_scale = 1.0;   // < 1 renders a smaller image (the rig scaled alike)
};

// `scene`: "floor", "road", "road-background" or a scene JSON file (docs/synthetic-scenes.md).
std::unique_ptr<FrameSource> makeSyntheticSource(const std::string& scene, SyntheticOptions options = {});

}  // namespace fslab
