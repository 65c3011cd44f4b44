#include "ui/workspace.h"

#include "core/synth/renderer.h"
#include "core/synth/scene.h"

namespace fslab::ui {

Workspace builtinSceneWorkspace(const std::string& name,
                                const std::function<void(double)>& progress) {
  const synth::Scene scene = synth::builtinScene(name);
  synth::RenderedScene rendered = synth::renderScene(scene, progress);
  Workspace w;
  w.title = "demo: " + name;
  w.left = rendered.left;
  w.right = rendered.right;
  w.rig = std::move(rendered.rig);
  w.landmarks = std::move(rendered.landmarks);
  w.observations = std::move(rendered.observations);
  // The scene's truth area is the floor scene's target area (seed 000), axis-aligned.
  TargetArea area;
  area.center = Eigen::Vector3d(scene.truth_area.x, 0.0, scene.truth_area.z);
  area.width = scene.truth_area.width;    // along X
  area.length = scene.truth_area.length;  // along Z (direction 0)
  w.target_area = area;
  return w;
}

}  // namespace fslab::ui
