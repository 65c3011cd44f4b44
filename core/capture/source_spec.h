// The SOURCE strings of the command line and of sessions (spec, "Command line"):
//   aravis:LEFT_ID,RIGHT_ID · aravis-mixed:ID · v4l2:/dev/videoA,/dev/videoB ·
//   v4l2-mixed:/dev/videoN · recording:DIR · synthetic:floor|road|SCENE.json
// and the one function that opens any of them, used by the CLI, the GUI and the tests.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/capture/aravis_camera.h"
#include "core/capture/camera_source.h"
#include "core/capture/frame_source.h"
#include "core/capture/replay_source.h"
#include "core/capture/synthetic_source.h"
#include "core/capture/v4l2_camera.h"

namespace fslab::capture {

struct SourceSpec {
  enum class Kind { Aravis, AravisMixed, V4l2, V4l2Mixed, Recording, Synthetic };
  Kind kind = Kind::Synthetic;
  std::vector<std::string> ids;  // camera ids / device paths (two, or one for mixed)
  std::string target;            // recording folder / scene
  std::string text;              // as given
  bool mixed() const { return kind == Kind::AravisMixed || kind == Kind::V4l2Mixed; }
};

// Throws InputError "--source 'x': ..." naming what is wrong.
SourceSpec parseSourceSpec(const std::string& text);

struct SourceOptions {
  bool swap_fields = false;
  AravisOptions aravis;
  V4l2Options v4l2;
  CameraSourceOptions camera;    // pairing, loss and reconnection
  ReplayOptions replay;
  SyntheticOptions synthetic;
};

// A source, not yet started.
std::unique_ptr<FrameSource> openSource(const SourceSpec& spec, const SourceOptions& options = {});

}  // namespace fslab::capture
