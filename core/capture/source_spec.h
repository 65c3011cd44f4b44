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

namespace fslab {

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

// What a user asks of a live source: `fslab-cli record`'s options and the app's live-camera
// dialog are this one struct, turned into SourceOptions in one place. 0 (gain: < 0) and ""
// leave the camera's own setting.
struct CaptureRequest {
  std::string source;            // SOURCE (parseSourceSpec)
  bool swap_fields = false;      // mixed sources: the left camera in the odd rows
  int width = 0, height = 0;     // image or region size (cameras)
  int x = 0, y = 0;              // region offset (Aravis)
  double fps = 0;                // cameras, and the synthetic scene's rate
  std::string pixel_format;      // Aravis: Mono8, Mono16, BayerRG8, ...; V4L2: GREY, YUYV, MJPG
  double exposure_us = 0;        // Aravis
  double gain = -1;              // Aravis
  int packet_size = 0;           // GigE Vision, bytes
  std::string trigger = "free";  // free, or software: one trigger to both cameras per frame
  double tolerance_ms = 0;       // pairing tolerance; 0 = half a frame period
  bool realtime = false;         // recordings: replayed at their own timing

  // Throws InputError naming the setting: a bad SOURCE, a negative size, offset or packet
  // size, a non-finite or negative rate, exposure or tolerance, an unknown trigger.
  SourceSpec check() const;
  SourceOptions options() const;
  nlohmann::json toJson() const;
  // Keys as toJson writes them, all optional; InputError names a key of the wrong type.
  static CaptureRequest fromJson(const nlohmann::json& j);
};

}  // namespace fslab
