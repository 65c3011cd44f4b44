// Ray-casting renderer of synthetic fisheye stereo images with ground truth.
#pragma once

#include <filesystem>
#include <functional>

#include <opencv2/core.hpp>

#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/synth/scene.h"

namespace fslab {

struct RenderedScene {
  cv::Mat left, right;       // CV_8UC1, the rig's image size
  Rig rig;                   // the scene's rig; masks set when rig_in_view
  Landmarks landmarks;
  Observations observations; // true pixel positions of visible landmarks
};

// Renders both cameras of the scene's rig. `progress(fraction)` may be null.
RenderedScene renderScene(const Scene& scene,
                          const std::function<void(double)>& progress = nullptr);

// Writes left.png, right.png, rig.json (+ masks), landmarks.json, observations.json,
// scene.json and truth.json into `dir` (created if needed). See docs/synthetic-scenes.md.
void writeRenderedScene(const std::filesystem::path& dir, const Scene& scene,
                        const RenderedScene& rendered);

}  // namespace fslab
