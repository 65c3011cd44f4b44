#include "core/capture/frame_source.h"

namespace fslab {

nlohmann::json CaptureStats::toJson() const {
  return {{"frames_left", frames_left},         {"frames_right", frames_right},
          {"incomplete_left", incomplete_left}, {"incomplete_right", incomplete_right},
          {"missed_left", missed_left},         {"missed_right", missed_right},
          {"unpaired_left", unpaired_left},     {"unpaired_right", unpaired_right},
          {"pairs", pairs},                     {"unread_dropped", unread_dropped},
          {"lost_events", lost_events},         {"reconnects", reconnects},
          {"skew_max_ns", skew_max_ns},         {"skew_mean_ns", skew_mean_ns}};
}

std::int64_t epochNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string toString(SourceEvent::Kind kind) {
  switch (kind) {
    case SourceEvent::Kind::CameraLost: return "camera_lost";
    case SourceEvent::Kind::CameraBack: return "camera_back";
    case SourceEvent::Kind::Warning: return "warning";
  }
  return "warning";
}

}  // namespace fslab
