// Writing recording folders (spec, "Recording folder"; read back by core/io/recording.h).
// A writer thread takes frames from a bounded queue; push() never blocks: when the disk
// falls behind and the queue is full, the new frame is dropped and counted (the index
// column then shows the gap — nothing disappears silently from the middle of the file).
// Each image goes to a temporary name and is renamed into place when complete; only then
// is the frame's row appended to frames.csv and flushed, so a recording cut off at any
// moment is readable up to its last row.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/capture/frame_source.h"

namespace fslab {

struct RecordingOptions {
  std::string image_format = "png";  // "png" or "pgm" (where PNG cannot keep up)
  int png_compression = 1;           // zlib level: fastest that still compresses
  std::size_t queue_capacity = 32;   // frames waiting for the disk
  // fsync every image and every row: survives a power cut, at a cost in throughput.
  // Without it a recording survives the process dying (crash, kill, disk full).
  bool durable = false;
};

class RecordingWriter {
 public:
  // Creates `dir` (it must not exist or be empty) and writes session.json: `session`
  // (rig, software version: whatever the caller adds) completed with the source's
  // settings and the start time. Throws InputError naming the folder.
  RecordingWriter(const std::filesystem::path& dir, const CaptureSettings& source,
                  nlohmann::json session, RecordingOptions options = {});
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Queues a frame (mixed sources: its `mixed` image; stereo: left and right). False if
  // it was dropped (queue full, or the writer stopped after a write error).
  bool push(const StereoFrame& frame);
  // Writes what is queued, closes frames.csv and rewrites session.json with the end
  // time, `stats` and the writer's counts. Idempotent.
  void finish(const nlohmann::json& stats = nullptr);

  std::int64_t startNs() const { return start_ns_; }  // session.json's start_time_ns
  long written() const { return written_; }
  long dropped() const { return dropped_; }
  // The first write error ("" if none); after one the writer takes no more frames.
  std::string error() const;

 private:
  void run();
  void writeFrame(const StereoFrame& frame);
  void writeImage(const std::filesystem::path& rel, const cv::Mat& image);

  std::filesystem::path dir_;
  RecordingOptions options_;
  nlohmann::json session_;
  bool mixed_ = false;
  std::int64_t start_ns_ = 0;
  std::FILE* csv_ = nullptr;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<StereoFrame> queue_;
  bool closing_ = false, finished_ = false;
  std::atomic<long> written_{0}, dropped_{0};
  std::string error_;
  std::thread thread_;
};

// The current time as ISO 8601 UTC with milliseconds: "2026-12-13T20:58:06.123Z".
std::string isoTimeUtc(std::int64_t epoch_ns);

// A source event as session.json's stats keep it: {"kind", "camera", "message", "time"}.
nlohmann::json toJson(const SourceEvent& event);

}  // namespace fslab
