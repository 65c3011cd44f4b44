// What a recording lost to its cameras: each loss (the camera named, when it was
// noticed, how many pairs were recorded before it) and, when the camera came back, the
// gap it left in the recording (from the last pair before to the first pair after, and
// the frame periods in between without a pair). `fslab-cli record` and the app feed it
// the source's events and the pairs they record, print its sentences and keep its JSON
// in session.json (`capture_stats.outcome`, `capture_stats.gaps`; docs/formats.md).
//
// Times: events carry the host's time when the loss was noticed; pairs carry their frame
// times (the left timestamp; a mixed frame's own), which are the host's clock or within
// a second of it (frame_source.h). "Since the start" is since the recording's start_time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/capture/frame_source.h"

namespace fslab {

// One loss of a camera, and the gap in the recording that it left.
struct CameraGap {
  std::string role;          // "left", "right" or "mixed"
  std::string camera;        // "right camera (Aravis-Fake-GV02)"
  std::string message;       // the loss as the source reported it
  long pairs_before = 0;     // pairs recorded before the loss
  std::int64_t from_ns = 0;  // the last pair before the loss, or the recording's start
  std::int64_t lost_ns = 0;  // when the loss was noticed
  std::int64_t back_ns = 0;  // when the camera was back; 0: not back
  std::int64_t to_ns = 0;    // the first pair after it came back; 0: none (yet)
  bool back() const { return back_ns != 0; }
};

enum class RecordingOutcome {
  Complete,    // no camera was lost
  Gaps,        // every camera lost came back: the recording goes on after each gap
  CameraLost,  // a camera was lost and is not back
};
std::string toString(RecordingOutcome outcome);  // "complete", "gaps", "camera_lost"

class LossLog {
 public:
  // `frame_rate`: the source's (CaptureSettings::frame_rate); 0 = unknown, then no
  // pairs_missed is given.
  LossLog(std::int64_t start_ns, double frame_rate);

  void event(const SourceEvent& e);  // CameraLost and CameraBack; other kinds are ignored
  void pair(const StereoFrame& f);   // a pair the recording took, in order

  long pairs() const { return pairs_; }
  const std::vector<CameraGap>& gaps() const { return gaps_; }
  RecordingOutcome outcome() const;
  // How long the camera lost longest ago and not back has been away at `now_ns`; 0 if none.
  double awaySeconds(std::int64_t now_ns) const;
  // Frame periods without a pair in `gap`: up to its first pair after, or, while it has
  // none, up to `now_ns`. -1 if the frame rate is unknown.
  long pairsMissed(const CameraGap& gap, std::int64_t now_ns) const;

  // {"outcome", "frame_rate", "gaps": [...]} as session.json's capture_stats keep them.
  nlohmann::json toJson(std::int64_t end_ns) const;
  // One sentence per gap, for stderr and the app's status bar; `ended`: the recording is
  // over ("did not come back" rather than "not back yet").
  std::vector<std::string> describe(std::int64_t now_ns, bool ended) const;

 private:
  double since(std::int64_t t_ns) const { return (t_ns - start_ns_) / 1e9; }

  std::int64_t start_ns_;
  double frame_rate_;
  long pairs_ = 0;
  std::int64_t last_pair_ns_ = 0;
  std::vector<CameraGap> gaps_;  // in the order of the losses
};

}  // namespace fslab
