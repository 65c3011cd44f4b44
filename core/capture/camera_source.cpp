#include "core/capture/camera_source.h"

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <thread>

#include "core/capture/detached_jobs.h"
#include "core/io/mixed_frame.h"

namespace fslab {
namespace {

using SteadyClock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// What the workers and the source object share; it outlives whichever goes last.
struct Output {
  explicit Output(PairingOptions pairing) : pairer(pairing) {}
  std::mutex mutex;
  std::condition_variable ready;
  StereoPairer pairer;
  std::deque<StereoFrame> pairs;
  std::size_t max_unread = 64;
  long next_index = 0;
  long unread_dropped = 0;
  std::vector<SourceEvent> events;
  std::atomic<bool> stop{false};

  // Under `mutex`.
  void add(StereoFrame frame) {
    frame.index = next_index++;
    pairs.push_back(std::move(frame));
    while (pairs.size() > max_unread) {
      pairs.pop_front();
      ++unread_dropped;
    }
    ready.notify_all();
  }
  void event(SourceEvent::Kind kind, const std::string& role, const std::string& camera,
             const std::string& message) {
    std::lock_guard lock(mutex);
    events.push_back(SourceEvent{kind, camera, message, epochNowNs(), role});
  }
};

// One camera and its worker.
struct Link {
  std::string role, label;
  StreamFactory open;
  milliseconds lost_after{1000}, reconnect_every{500};
  std::function<void(MonoFrame&&)> deliver;
  std::shared_ptr<Output> out;
  std::mutex stream_mutex;
  std::shared_ptr<CameraStream> stream;  // the live one, for software triggers
  std::atomic<long> frames{0}, incomplete{0}, missed{0}, lost{0}, back{0};
  std::atomic<int> device_clock{-1};     // -1 undecided, 0 host arrival, 1 device
  nlohmann::json settings;
  double fps = 0;

  std::shared_ptr<CameraStream> current() {
    std::lock_guard lock(stream_mutex);
    return stream;
  }
  void setCurrent(std::shared_ptr<CameraStream> s) {
    std::lock_guard lock(stream_mutex);
    stream = std::move(s);
  }
};

// Sleeps up to `d`, waking early when the source stops.
void nap(const Output& out, milliseconds d) {
  const auto until = SteadyClock::now() + d;
  while (!out.stop && SteadyClock::now() < until) std::this_thread::sleep_for(milliseconds(20));
}

void runWorker(std::shared_ptr<Link> link) {
  Output& out = *link->out;
  std::shared_ptr<CameraStream> s = link->current();
  auto last_activity = SteadyClock::now();
  bool have_id = false;
  std::uint64_t last_id = 0;
  while (!out.stop) {
    if (!s) {
      nap(out, link->reconnect_every);
      if (out.stop) break;
      try {
        std::shared_ptr<CameraStream> fresh = link->open();
        fresh->start();
        s = std::move(fresh);
      } catch (...) {
        continue;  // still away
      }
      link->setCurrent(s);
      ++link->back;
      have_id = false;
      last_activity = SteadyClock::now();
      out.event(SourceEvent::Kind::CameraBack, link->role, link->label, link->label + " is back; capture continues");
      continue;
    }
    StreamPop p = s->pop(milliseconds(100));
    const auto now = SteadyClock::now();
    if (p.status == StreamPop::Status::Frame) {
      last_activity = now;
      MonoFrame& f = p.frame;
      if (!have_id || !isLateFrame(last_id, f.frame_id, s->gigeBlockIds())) {
        if (have_id) link->missed += static_cast<long>(framesMissedBetween(last_id, f.frame_id, s->gigeBlockIds()));
        have_id = true;
        last_id = f.frame_id;
      }
      if (!f.complete) {
        ++link->incomplete;
        continue;
      }
      ++link->frames;
      // The device's clock is used where it is the host's (within a second of arrival).
      if (link->device_clock < 0)
        link->device_clock = std::llabs(f.device_t_ns - f.host_t_ns) < 1'000'000'000 ? 1 : 0;
      f.t_ns = link->device_clock == 1 ? f.device_t_ns : f.host_t_ns;
      link->deliver(std::move(f));
      continue;
    }
    const bool silent = now - last_activity > link->lost_after;
    if (p.status == StreamPop::Status::Lost || silent) {
      ++link->lost;
      const double seconds = std::chrono::duration<double>(now - last_activity).count();
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f", seconds);
      out.event(SourceEvent::Kind::CameraLost, link->role, link->label,
                link->label + " lost: " +
                    (p.status == StreamPop::Status::Lost ? std::string("the device reported an error")
                                                         : "no frames for " + std::string(buf) + " s") +
                    "; frames recorded before are kept; trying to reconnect");
      link->setCurrent(nullptr);
      // Teardown against a dead camera takes seconds: never here.
      runInBackground([dead = std::move(s)] { dead->stop(); });
      s.reset();
    }
  }
  link->setCurrent(nullptr);
  if (s) s->stop();  // this thread is a background job already
}

class CameraSource : public FrameSource {
 public:
  CameraSource(std::vector<std::pair<std::string, StreamFactory>> cameras, CameraSourceOptions options,
               bool mixed)
      : options_(std::move(options)), mixed_(mixed) {
    for (auto& [role, factory] : cameras) {
      auto link = std::make_shared<Link>();
      link->role = role;
      link->open = std::move(factory);
      links_.push_back(link);
    }
  }
  ~CameraSource() override { stop(); }

  void start() override {
    if (out_) throw std::logic_error("CameraSource::start called twice");
    // Opening happens here, synchronously, so that a camera that is not there is an
    // error the caller sees.
    std::vector<std::shared_ptr<CameraStream>> streams;
    for (auto& link : links_) streams.push_back(std::shared_ptr<CameraStream>(link->open()));
    const double fps = streams[0]->frameRate();
    PairingOptions pairing;
    pairing.max_pending = options_.max_pending;
    pairing.tolerance_ns = options_.pairing_tolerance_ns > 0
                               ? options_.pairing_tolerance_ns
                               : static_cast<std::int64_t>(0.5e9 / std::max(fps, 0.1));
    out_ = std::make_shared<Output>(pairing);
    out_->max_unread = options_.max_unread_pairs;
    tolerance_ns_ = pairing.tolerance_ns;
    for (std::size_t i = 0; i < links_.size(); ++i) {
      Link& link = *links_[i];
      link.label = link.role + " camera (" + streams[i]->id() + ")";
      link.settings = streams[i]->settings();
      link.fps = streams[i]->frameRate();
      link.out = out_;
      link.lost_after = std::max(options_.lost_after,
                                 milliseconds(static_cast<long>(3000.0 / std::max(link.fps, 0.1))));
      link.reconnect_every = options_.reconnect_every;
      std::weak_ptr<Output> weak = out_;
      if (mixed_) {
        const bool swap = options_.swap_fields;
        link.deliver = [weak, swap](MonoFrame&& f) {
          auto out = weak.lock();
          if (!out) return;
          StereoFrame frame;
          Fields fields = splitMixedFrame(f.image, swap);
          frame.swap_fields = swap;
          frame.left = std::move(fields.left);
          frame.right = std::move(fields.right);
          frame.mixed = f.image;
          frame.t_left_ns = frame.t_right_ns = f.t_ns;
          std::lock_guard lock(out->mutex);
          out->add(std::move(frame));
        };
      } else {
        const Side side = i == 0 ? Side::Left : Side::Right;
        link.deliver = [weak, side](MonoFrame&& f) {
          auto out = weak.lock();
          if (!out) return;
          std::lock_guard lock(out->mutex);
          out->pairer.push(side, std::move(f));
          while (auto p = out->pairer.next()) {
            StereoFrame frame;
            frame.left = p->first.image;
            frame.right = p->second.image;
            frame.t_left_ns = p->first.t_ns;
            frame.t_right_ns = p->second.t_ns;
            out->add(std::move(frame));
          }
        };
      }
    }
    for (std::size_t i = 0; i < links_.size(); ++i) {
      streams[i]->start();
      links_[i]->setCurrent(streams[i]);
    }
    for (auto& link : links_) runInBackground([link] { runWorker(link); });
    if (options_.software_trigger_fps > 0) {
      auto links = links_;
      auto out = out_;
      const double rate = options_.software_trigger_fps;
      runInBackground([links, out, rate] {
        const auto period = std::chrono::nanoseconds(static_cast<long long>(1e9 / rate));
        auto next = SteadyClock::now();
        while (!out->stop) {
          for (auto& link : links)
            if (auto s = link->current()) s->softwareTrigger();
          next += period;
          std::this_thread::sleep_until(next);
        }
      });
    }
  }

  void stop() override {
    if (!out_) return;
    out_->stop = true;
    std::lock_guard lock(out_->mutex);
    out_->ready.notify_all();
  }

  PopResult pop(milliseconds timeout) override {
    PopResult r;
    if (!out_) return r;
    std::unique_lock lock(out_->mutex);
    out_->ready.wait_for(lock, timeout, [&] { return !out_->pairs.empty() || out_->stop; });
    if (!out_->pairs.empty()) {
      r.status = PopStatus::Frame;
      r.frame = std::move(out_->pairs.front());
      out_->pairs.pop_front();
    } else if (out_->stop) {
      r.status = PopStatus::End;
    }
    return r;
  }

  CaptureStats stats() const override {
    CaptureStats st;
    if (!out_) return st;
    const Link& l = *links_[0];
    const Link& r = *links_[links_.size() - 1];
    st.frames_left = l.frames;
    st.incomplete_left = l.incomplete;
    st.missed_left = l.missed;
    if (!mixed_) {
      st.frames_right = r.frames;
      st.incomplete_right = r.incomplete;
      st.missed_right = r.missed;
    }
    for (auto& link : links_) {
      st.lost_events += link->lost;
      st.reconnects += link->back;
    }
    std::lock_guard lock(out_->mutex);
    st.unread_dropped = out_->unread_dropped;
    if (mixed_) {
      st.pairs = out_->next_index;
    } else {
      st.pairs = out_->pairer.pairs();
      st.unpaired_left = out_->pairer.unpaired(Side::Left);
      st.unpaired_right = out_->pairer.unpaired(Side::Right);
      st.skew_max_ns = out_->pairer.skewMaxNs();
      st.skew_mean_ns = out_->pairer.skewMeanNs();
    }
    return st;
  }

  std::vector<SourceEvent> takeEvents() override {
    std::vector<SourceEvent> ev;
    if (!out_) return ev;
    std::lock_guard lock(out_->mutex);
    ev.swap(out_->events);
    return ev;
  }

  CaptureSettings settings() const override {
    CaptureSettings s;
    s.source = options_.source;
    s.mixed = mixed_;
    s.swap_fields = options_.swap_fields;
    bool device = true;
    for (auto& link : links_) {
      s.settings[link->role] = link->settings;
      if (link->device_clock == 0) device = false;
    }
    s.timestamps = device ? "device" : "host_arrival";
    s.frame_rate = links_[0]->fps;
    if (!mixed_) s.settings["pairing_tolerance_ns"] = tolerance_ns_;
    s.settings["trigger"] = options_.software_trigger_fps > 0 ? "software" : "free_run";
    if (options_.software_trigger_fps > 0) s.settings["trigger_fps"] = options_.software_trigger_fps;
    return s;
  }

 private:
  CameraSourceOptions options_;
  bool mixed_;
  std::vector<std::shared_ptr<Link>> links_;
  std::shared_ptr<Output> out_;
  std::int64_t tolerance_ns_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> makeStereoCameraSource(StreamFactory left, StreamFactory right,
                                                    CameraSourceOptions options) {
  std::vector<std::pair<std::string, StreamFactory>> cams;
  cams.emplace_back("left", std::move(left));
  cams.emplace_back("right", std::move(right));
  return std::make_unique<CameraSource>(std::move(cams), std::move(options), false);
}

std::unique_ptr<FrameSource> makeMixedCameraSource(StreamFactory camera, CameraSourceOptions options) {
  std::vector<std::pair<std::string, StreamFactory>> cams;
  cams.emplace_back("mixed", std::move(camera));
  return std::make_unique<CameraSource>(std::move(cams), std::move(options), true);
}

}  // namespace fslab
