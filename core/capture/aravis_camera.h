// Aravis backend: GigE Vision and USB3 Vision cameras through Aravis 0.8's camera API.
// Pixel formats Mono8 and Mono16 are handed on as they are; Bayer 8-bit formats are
// converted to grey. On GigE the stream's receive socket buffer is set to a fixed size
// (Aravis's automatic size, the payload, drops nearly every frame under plain UDP;
// notes.md), and the buffer pool holds half a second of frames.
#pragma once

#include <string>
#include <vector>

#include "core/capture/camera_stream.h"

namespace fslab {

struct AravisOptions {
  std::string pixel_format;       // "Mono8", "Mono16", "BayerRG8", ...; "" = leave the camera's
  int x = 0, y = 0;               // region offset (only with width/height)
  int width = 0, height = 0;      // region size; 0 = leave the camera's
  double exposure_us = 0;         // 0 = leave
  double gain = -1;               // < 0 = leave
  double fps = 0;                 // 0 = leave
  int packet_size = 0;            // GigE packet size in bytes; 0 = negotiate with the camera
  bool software_trigger = false;  // frames only on softwareTrigger(); else free run
  int buffers = 0;                // 0 = half a second of frames, at least 8
  int socket_buffer_bytes = 4 << 20;  // GigE receive socket buffer (plain UDP)

  nlohmann::json toJson() const;
};

struct AravisDeviceInfo {
  std::string id, vendor, model, serial, protocol, address;
};

// Every camera Aravis finds (GigE discovery on every interface, USB3 Vision, and the
// Aravis fake camera only when enabled with arv_enable_interface("Fake")).
std::vector<AravisDeviceInfo> listAravisCameras();

// A factory that opens the camera `id` (as Aravis lists it, e.g. "Aravis-Fake-GV01") and
// applies `options`; the factory throws InputError naming the camera and the setting
// that failed.
StreamFactory aravisCamera(const std::string& id, AravisOptions options);

}  // namespace fslab
