// What the main window shows: one stereo pair with its rig and landmarks. Plain data,
// built by whoever loads it (the built-in demo scene, later files and sessions) and
// handed to the window in one piece on the GUI thread.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/io/floor_params.h"

namespace fslab::ui {

struct Workspace {
  std::string title;          // shown in the window title, e.g. "demo: floor"
  cv::Mat left, right;        // CV_8UC1 (or BGR) images of the cameras "left" and "right"
  Rig rig;
  Landmarks landmarks;
  Observations observations;  // picked or detected pixels; `cameras` only for now
  std::optional<TargetArea> target_area;
};

// Renders the built-in synthetic scene `name` (core/synth) into a workspace. Slow (a
// second or more): call it in a job. `progress` may be null; throws InputError for an
// unknown name, or whatever the progress callback throws (Cancelled).
Workspace builtinSceneWorkspace(const std::string& name,
                                const std::function<void(double)>& progress);

}  // namespace fslab::ui
