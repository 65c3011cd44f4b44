// One camera of a live backend (Aravis, V4L2), as the camera sources drive it. A stream
// is opened by a factory (which may be called again to reconnect), started once, popped
// from one worker thread, and stopped once; stop() may take seconds on a dead device and
// is only ever called from a background thread.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "core/capture/pairing.h"

namespace fslab {

struct StreamPop {
  enum class Status { Frame, Timeout, Lost };
  Status status = Status::Timeout;
  MonoFrame frame;  // Frame: complete or not (frame.complete)
};

class CameraStream {
 public:
  virtual ~CameraStream() = default;
  virtual std::string id() const = 0;  // as the user names it: "Aravis-Fake-GV01", "/dev/video0"
  virtual void start() = 0;
  virtual StreamPop pop(std::chrono::milliseconds timeout) = 0;
  virtual void stop() = 0;
  // One software trigger (Aravis in software-trigger mode); false if not supported.
  virtual bool softwareTrigger() { return false; }
  virtual nlohmann::json settings() const = 0;  // what the camera was set to, after defaults
  virtual double frameRate() const = 0;         // frames per second it was set to
  virtual bool gigeBlockIds() const { return false; }  // frame ids are 16-bit GigE block ids
};

// Opens (and configures) the camera; throws InputError naming it if it is not there.
using StreamFactory = std::function<std::unique_ptr<CameraStream>()>;

}  // namespace fslab
