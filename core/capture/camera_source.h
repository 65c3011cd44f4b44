// Live sources made of camera streams: two cameras paired by timestamp, or one camera
// delivering mixed frames. Each camera is driven by its own worker thread, which
//  - drops incomplete frames (counted) and counts gaps in the camera's frame counter,
//  - notices a camera that stops delivering within `lost_after` (empty pops), tells the
//    user which camera, hands the dead stream to a background teardown, and tries to
//    open it again every `reconnect_every` until it is back.
// stop() and the destructor only signal: workers finish and release their devices in
// the background (background.h).
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "core/capture/camera_stream.h"
#include "core/capture/frame_source.h"
#include "core/capture/pairing.h"

namespace fslab {

struct CameraSourceOptions {
  std::string source;                    // the SOURCE string, for settings()
  // Pairing tolerance; 0 = half the frame period (the widest window in which a frame
  // can have only one partner; synchronised cameras show their true skew in the stats).
  std::int64_t pairing_tolerance_ns = 0;
  std::size_t max_pending = 16;
  // A camera that delivers nothing (not even a damaged frame) for this long is lost;
  // at least three frame periods.
  std::chrono::milliseconds lost_after{1000};
  std::chrono::milliseconds reconnect_every{500};
  // Software trigger: one trigger to every camera at this rate (0 = free run).
  double software_trigger_fps = 0;
  bool swap_fields = false;              // mixed sources
  std::size_t max_unread_pairs = 64;     // pairs the caller has not popped; older dropped
};

std::unique_ptr<FrameSource> makeStereoCameraSource(StreamFactory left, StreamFactory right,
                                                    CameraSourceOptions options);
std::unique_ptr<FrameSource> makeMixedCameraSource(StreamFactory camera, CameraSourceOptions options);

}  // namespace fslab
