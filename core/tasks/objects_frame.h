// One frame of objects above the background (Yamaguchi, "Three Dimensional Measurement
// Using Fisheye Stereo Vision"), as `fslab-cli objects` and the app's objects view both
// run it: a pipeline for the rig and the parameters (its correction maps), the background
// surface from one or more frames of the empty scene with its warnings, then each frame's
// objects with theirs.
//
//   ObjectsFrameTask task(rig, params, swap_fields);
//   task.setBackground(empty_frames);
//   const ObjectsFrameResult r = task.run(frame, std::nullopt);
//
// The CLI makes one task for a run (every frame of a recording); the app's controller
// keeps it while the parameters stay, so that a new frame is only measured.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/objects/objects_params.h"
#include "core/objects/objects_pipeline.h"

namespace fslab {

struct ObjectsFrameResult {
  ObjectsResult result;
  // The rectification's and the background's numbers, as the report gives them.
  int rectified_width = 0, rectified_height = 0;
  double rect_step_deg = 0;
  double background_filled_fraction = 0;
  std::vector<Warning> warnings;  // the frame's (objectsWarnings), with its index
};

class ObjectsFrameTask {
 public:
  // Builds the pipeline's maps. InputError for a rig or parameters that do not fit, its
  // message prefixed with `context` when given ("objects.json with rig.json: ").
  ObjectsFrameTask(const Rig& rig, const ObjectsParams& params, bool swap_fields, const std::string& context = "");

  // The empty scene's frames (pairs or mixed frames); replaces the background.
  void setBackground(const std::vector<FrameImages>& frames);
  // The background's warnings (backgroundWarnings), once per background.
  const std::vector<Warning>& backgroundWarnings() const { return background_warnings_; }

  // Measures one frame (`index`: a recording's). Needs a background.
  ObjectsFrameResult run(const FrameImages& frame, std::optional<long> index);

  const ObjectsParams& params() const { return pipeline_.params(); }
  const ObjectsPipeline& pipeline() const { return pipeline_; }

 private:
  static ObjectsPipeline make(const Rig& rig, const ObjectsParams& params, bool swap_fields, const std::string& context);

  ObjectsPipeline pipeline_;
  std::vector<Warning> background_warnings_;
};

}  // namespace fslab
