#include "core/capture/replay_source.h"

#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "core/io/mixed_frame.h"
#include "core/io/recording.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"

namespace fslab {
namespace {

using SteadyClock = std::chrono::steady_clock;

cv::Mat readExact(const std::filesystem::path& p) {
  requireRegularFile(p);
  cv::Mat m = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) throw InputError(p.string() + ": missing or not a readable image");
  return m;
}

class ReplaySource : public FrameSource {
 public:
  ReplaySource(const std::filesystem::path& dir, ReplayOptions options)
      : rec_(readRecording(dir)), options_(options) {
    swap_ = options_.swap_fields.value_or(rec_.session.is_object() && rec_.session.value("swap_fields", false));
  }

  void start() override { started_ = true; }
  void stop() override { stopped_ = true; }

  PopResult pop(std::chrono::milliseconds timeout) override {
    PopResult r;
    if (stopped_ || !started_) {
      r.status = PopStatus::End;
      return r;
    }
    if (next_ >= rec_.frames.size()) {
      if (!options_.loop || rec_.frames.empty()) {
        r.status = PopStatus::End;
        return r;
      }
      next_ = 0;
      t0_.reset();
    }
    const RecordingFrame& f = rec_.frames[next_];
    const std::int64_t t = rec_.mixed ? f.t_ns : f.t_left_ns;
    if (options_.realtime) {
      const auto now = SteadyClock::now();
      // A clock step back (Recording::clock_steps) re-anchors the pacing at this frame:
      // played at once, and the frames after it at their own spacing.
      if (!t0_ || t < last_t_) t0_ = std::make_pair(now, t);
      last_t_ = t;
      const auto due = t0_->first + std::chrono::nanoseconds(t - t0_->second);
      if (due > now + timeout) {
        std::this_thread::sleep_for(timeout);
        return r;  // Timeout
      }
      std::this_thread::sleep_until(due);
    }
    r.frame.index = f.index;
    if (rec_.mixed) {
      r.frame.mixed = readExact(f.mixed);
      Fields fields = splitMixedFrame(r.frame.mixed, swap_);
      r.frame.swap_fields = swap_;
      r.frame.left = std::move(fields.left);
      r.frame.right = std::move(fields.right);
      r.frame.t_left_ns = r.frame.t_right_ns = f.t_ns;
    } else {
      r.frame.left = readExact(f.left);
      r.frame.right = readExact(f.right);
      r.frame.t_left_ns = f.t_left_ns;
      r.frame.t_right_ns = f.t_right_ns;
      const std::int64_t skew = std::llabs(f.t_left_ns - f.t_right_ns);
      skew_max_ = std::max(skew_max_, skew);
      skew_sum_ += static_cast<double>(skew);
    }
    ++next_;
    ++pairs_;
    r.status = PopStatus::Frame;
    return r;
  }

  CaptureStats stats() const override {
    CaptureStats s;
    s.frames_left = s.frames_right = s.pairs = pairs_;
    s.skew_max_ns = skew_max_;
    s.skew_mean_ns = pairs_ ? skew_sum_ / pairs_ : 0;
    return s;
  }
  std::vector<SourceEvent> takeEvents() override { return {}; }
  CaptureSettings settings() const override {
    CaptureSettings s;
    s.source = "recording:" + rec_.dir.string();
    s.mixed = rec_.mixed;
    s.swap_fields = swap_;
    s.timestamps = "recording";
    s.settings = {{"realtime", options_.realtime}, {"loop", options_.loop}, {"frames", rec_.frames.size()}};
    if (rec_.session.is_object()) s.settings["recorded_session"] = rec_.session;
    return s;
  }

 private:
  Recording rec_;
  ReplayOptions options_;
  bool swap_ = false, started_ = false, stopped_ = false;
  std::size_t next_ = 0;
  long pairs_ = 0;
  std::int64_t skew_max_ = 0;
  double skew_sum_ = 0;
  std::optional<std::pair<SteadyClock::time_point, std::int64_t>> t0_;
  std::int64_t last_t_ = 0;  // the previous frame's time, to see a clock step back
};

}  // namespace

std::unique_ptr<FrameSource> makeReplaySource(const std::filesystem::path& dir, ReplayOptions options) {
  return std::make_unique<ReplaySource>(dir, options);
}

}  // namespace fslab
