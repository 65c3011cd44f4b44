#include "core/capture/loss_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/capture/recording_writer.h"

namespace fslab {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

}  // namespace

std::string toString(RecordingOutcome outcome) {
  switch (outcome) {
    case RecordingOutcome::Complete: return "complete";
    case RecordingOutcome::Gaps: return "gaps";
    case RecordingOutcome::CameraLost: return "camera_lost";
  }
  return "camera_lost";
}

LossLog::LossLog(std::int64_t start_ns, double frame_rate) : start_ns_(start_ns), frame_rate_(frame_rate) {}

void LossLog::event(const SourceEvent& e) {
  auto same = [&](const CameraGap& g) { return e.role.empty() ? g.camera == e.camera : g.role == e.role; };
  if (e.kind == SourceEvent::Kind::CameraLost) {
    // Lost again before a pair came after its return: still the same gap in the recording.
    for (CameraGap& g : gaps_) {
      if (same(g) && g.back() && g.to_ns == 0) {
        g.back_ns = 0;
        g.message = e.message;
        return;
      }
    }
    CameraGap g;
    g.role = e.role;
    g.camera = e.camera;
    g.message = e.message;
    g.pairs_before = pairs_;
    g.from_ns = last_pair_ns_ != 0 ? last_pair_ns_ : start_ns_;
    g.lost_ns = e.t_ns;
    gaps_.push_back(std::move(g));
  } else if (e.kind == SourceEvent::Kind::CameraBack) {
    for (CameraGap& g : gaps_)
      if (same(g) && !g.back()) g.back_ns = e.t_ns;
  }
}

void LossLog::pair(const StereoFrame& f) {
  ++pairs_;
  last_pair_ns_ = f.t_left_ns;
  // A pair needs every camera: one popped while a camera is away was made before the loss
  // was noticed (it waited in the source's queue).
  const bool away = std::any_of(gaps_.begin(), gaps_.end(), [](const CameraGap& g) { return !g.back(); });
  for (CameraGap& g : gaps_) {
    if (g.to_ns != 0) continue;
    if (away && !g.back()) {
      g.pairs_before = pairs_;
      g.from_ns = f.t_left_ns;
    } else if (!away) {
      g.to_ns = f.t_left_ns;
    }
  }
}

RecordingOutcome LossLog::outcome() const {
  if (gaps_.empty()) return RecordingOutcome::Complete;
  for (const CameraGap& g : gaps_)
    if (!g.back()) return RecordingOutcome::CameraLost;
  return RecordingOutcome::Gaps;
}

double LossLog::awaySeconds(std::int64_t now_ns) const {
  double away = 0;
  for (const CameraGap& g : gaps_)
    if (!g.back()) away = std::max(away, (now_ns - g.lost_ns) / 1e9);
  return away;
}

long LossLog::pairsMissed(const CameraGap& g, std::int64_t now_ns) const {
  if (!(frame_rate_ > 0)) return -1;
  // Closed: the periods strictly between the pairs on either side. Open: those after the
  // last pair up to now.
  const double periods = (g.to_ns != 0 ? g.to_ns - g.from_ns : now_ns - g.from_ns) * frame_rate_ / 1e9;
  const long n = g.to_ns != 0 ? std::lround(periods) - 1 : static_cast<long>(std::floor(periods + 1e-6));
  return std::max(0L, n);
}

nlohmann::json LossLog::toJson(std::int64_t end_ns) const {
  nlohmann::json gaps = nlohmann::json::array();
  for (const CameraGap& g : gaps_) {
    const std::int64_t to = g.to_ns != 0 ? g.to_ns : end_ns;
    const long missed = pairsMissed(g, end_ns);
    gaps.push_back({{"role", g.role},
                    {"camera", g.camera},
                    {"message", g.message},
                    {"lost_at", isoTimeUtc(g.lost_ns)},
                    {"lost_after_s", since(g.lost_ns)},
                    {"pairs_before", g.pairs_before},
                    {"from", isoTimeUtc(g.from_ns)},
                    {"from_s", since(g.from_ns)},
                    {"back_at", g.back() ? nlohmann::json(isoTimeUtc(g.back_ns)) : nlohmann::json()},
                    {"back_after_s", g.back() ? nlohmann::json(since(g.back_ns)) : nlohmann::json()},
                    {"to", g.to_ns != 0 ? nlohmann::json(isoTimeUtc(g.to_ns)) : nlohmann::json()},
                    {"to_s", g.to_ns != 0 ? nlohmann::json(since(g.to_ns)) : nlohmann::json()},
                    {"duration_s", (to - g.from_ns) / 1e9},
                    {"pairs_missed", missed >= 0 ? nlohmann::json(missed) : nlohmann::json()}});
  }
  return {{"outcome", toString(outcome())},
          {"frame_rate", frame_rate_ > 0 ? nlohmann::json(frame_rate_) : nlohmann::json()},
          {"gaps", gaps}};
}

std::vector<std::string> LossLog::describe(std::int64_t now_ns, bool ended) const {
  std::vector<std::string> out;
  for (const CameraGap& g : gaps_) {
    std::string s = g.camera + " lost at " + seconds(since(g.lost_ns)) + " (" + isoTimeUtc(g.lost_ns) + ")";
    const long missed = pairsMissed(g, now_ns);
    const std::string missed_text = missed >= 0 ? ", " + std::to_string(missed) + " pairs missed" : "";
    if (!g.back()) {
      s += ended ? " and did not come back" : ", not back yet";
      s += ": " + std::to_string(g.pairs_before) + " pairs before it";
      s += g.pairs_before > 0 ? " (the last at " + seconds(since(g.from_ns)) + ")" : "";
      s += ", none after" + missed_text;
    } else {
      const std::int64_t to = g.to_ns != 0 ? g.to_ns : now_ns;
      s += ", back at " + seconds(since(g.back_ns)) + ": a gap of " + seconds((to - g.from_ns) / 1e9) + " from " +
           seconds(since(g.from_ns)) + " to " +
           (g.to_ns != 0 ? seconds(since(g.to_ns)) : std::string(ended ? "the end" : "now")) + missed_text +
           ", " + std::to_string(g.pairs_before) + " pairs before it";
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace fslab
