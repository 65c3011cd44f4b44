// One interface for every stereo frame source: live cameras (Aravis, V4L2; two cameras
// or one camera delivering mixed frames), recordings and synthetic scenes.
//
// Conventions (here once for all of core/capture):
// - Timestamps are nanoseconds since the Unix epoch (spec, "Recording folder"): the
//   device's timestamp where its clock is the host's, otherwise the host's time of
//   arrival; CaptureSettings::timestamps says which.
// - Images are single-channel: CV_8UC1 (Mono8, YUYV luma, MJPEG, Bayer converted to grey)
//   or CV_16UC1 (Mono16). Every image handed out is complete: frames with missing
//   packets, driver errors or short payloads are counted and dropped (issue 5, "Faults").
// - A mixed frame holds the left image in rows 0, 2, 4, ... and the right image in rows
//   1, 3, 5, ... (spec, "Command line"); swap_fields exchanges them.
// - No call blocks on a dead camera: the teardown of a lost camera, which takes seconds
//   in Aravis, runs on background threads (background.h).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace fslab {

struct StereoFrame {
  long index = 0;                       // 0, 1, 2, ... per source (a recording: its own index)
  cv::Mat left, right;                  // complete images
  std::int64_t t_left_ns = 0, t_right_ns = 0;
  cv::Mat mixed;                        // mixed sources: the raw frame (left/right are its fields)
  bool swap_fields = false;             // mixed: the left camera's field is the odd rows
};

// What a source counts. Per camera: frames received complete, incomplete (dropped),
// missed (gaps in the camera's frame counter: never arrived at all), and complete frames
// that found no partner within the pairing tolerance. Skew is |t_left - t_right| of pairs.
struct CaptureStats {
  long frames_left = 0, frames_right = 0;
  long incomplete_left = 0, incomplete_right = 0;
  long missed_left = 0, missed_right = 0;
  long unpaired_left = 0, unpaired_right = 0;
  long pairs = 0;
  long unread_dropped = 0;  // pairs the caller did not pop in time (oldest dropped)
  long lost_events = 0, reconnects = 0;
  std::int64_t skew_max_ns = 0;
  double skew_mean_ns = 0;
  nlohmann::json toJson() const;
};

// Something the user should be told about, with the camera it concerns.
struct SourceEvent {
  enum class Kind { CameraLost, CameraBack, Warning };
  Kind kind = Kind::Warning;
  std::string camera;   // "left camera (Aravis-Fake-GV01)"
  std::string message;  // a sentence for the user
  std::int64_t t_ns = 0;  // host time when it was noticed
  std::string role;     // "left", "right" or "mixed" ("" for a warning about the source)
};

enum class PopStatus {
  Frame,    // `frame` holds a pair
  Timeout,  // nothing within the timeout (a live source keeps running)
  End,      // the source has nothing more (replay finished, fixed frame count reached)
};

struct PopResult {
  PopStatus status = PopStatus::Timeout;
  StereoFrame frame;
};

// What a recording's session.json says about its source.
struct CaptureSettings {
  std::string source;        // the SOURCE string (spec)
  bool mixed = false;        // one camera delivering mixed frames
  bool swap_fields = false;
  std::string timestamps;    // "device" or "host_arrival" (or "recording", "synthetic")
  nlohmann::json settings;   // backend settings after defaults (size, fps, format, ...)
  double frame_rate = 0;     // pairs per second the source is set to deliver; 0 = unknown
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Opens the devices; throws InputError naming the camera when one cannot be opened.
  virtual void start() = 0;
  // Returns at once; the threads and devices are released in the background.
  virtual void stop() = 0;
  virtual PopResult pop(std::chrono::milliseconds timeout) = 0;
  virtual CaptureStats stats() const = 0;
  // Events since the last call.
  virtual std::vector<SourceEvent> takeEvents() = 0;
  virtual CaptureSettings settings() const = 0;
};

std::string toString(SourceEvent::Kind kind);

// The host's time, nanoseconds since the Unix epoch (the clock of events and start times).
std::int64_t epochNowNs();

}  // namespace fslab
