#include "core/capture/synthetic_source.h"

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <numbers>
#include <thread>

#include "core/capture/detached_jobs.h"
#include "core/io/json_reader.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/util/error.h"

namespace fslab {
namespace {

using SteadyClock = std::chrono::steady_clock;

Scene loadScene(const std::string& name) {
  for (const auto& b : builtinSceneNames())
    if (b == name) return builtinScene(name);
  return sceneFromJson(parseJsonFile(name));
}

// Scales the rig's images: focal lengths in pixels scale with the image; centres too,
// measured from the top-left pixel's outer corner (pixel centres are integers).
void scaleRig(Scene& scene, double s) {
  if (s == 1.0) return;
  if (!(s > 0) || s > 1) throw InputError("synthetic source: image_scale must be in (0, 1]");
  for (auto& cam : scene.rig.cameras) {
    if (cam.model.type == ModelType::kOcam)
      throw InputError("synthetic source: image_scale is not available for ocam cameras");
    const int w = std::max(16, static_cast<int>(std::lround(cam.width * s)));
    const int h = std::max(16, static_cast<int>(std::lround(cam.height * s)));
    const double sx = static_cast<double>(w) / cam.width, sy = static_cast<double>(h) / cam.height;
    cam.model.fx *= sx;
    cam.model.fy *= sy;
    cam.model.cx = (cam.model.cx + 0.5) * sx - 0.5;
    cam.model.cy = (cam.model.cy + 0.5) * sy - 0.5;
    cam.width = w;
    cam.height = h;
    cam.mask = cv::Mat();
    cam.mask_path.clear();
  }
}

struct Frames {
  std::mutex mutex;
  std::condition_variable ready;
  std::vector<std::pair<cv::Mat, cv::Mat>> steps;
  std::string error;
  std::atomic<bool> stop{false};
};

class SyntheticSource : public FrameSource {
 public:
  SyntheticSource(const std::string& scene, SyntheticOptions o) : name_(scene), options_(o) {
    if (!(options_.fps > 0)) throw InputError("synthetic source: fps must be > 0");
    if (options_.motion_steps < 1) throw InputError("synthetic source: motion_steps must be >= 1");
    scene_ = loadScene(scene);
    scaleRig(scene_, options_.image_scale);
    if (scene_.boxes.empty()) {
      Box b;
      b.x = scene_.truth_area.x;
      b.z = scene_.truth_area.z;
      b.width = b.length = 0.2;
      b.height = 0.1;
      b.label = "moving box";
      scene_.boxes.push_back(b);
    }
  }
  ~SyntheticSource() override { stop(); }

  void start() override {
    frames_ = std::make_shared<Frames>();
    auto frames = frames_;
    auto scene = scene_;
    const int steps = options_.motion_steps;
    const double radius = options_.motion_radius_m;
    runInBackground([frames, scene, steps, radius] {
      const double x0 = scene.boxes[0].x, z0 = scene.boxes[0].z;
      for (int k = 0; k < steps && !frames->stop; ++k) {
        Scene s = scene;
        const double a = 2 * std::numbers::pi * k / steps;
        s.boxes[0].x = x0 + radius * std::cos(a);
        s.boxes[0].z = z0 + radius * std::sin(a);
        try {
          auto r = renderScene(s);
          std::lock_guard lock(frames->mutex);
          frames->steps.emplace_back(r.left, r.right);
        } catch (const std::exception& e) {
          std::lock_guard lock(frames->mutex);
          frames->error = e.what();
        }
        frames->ready.notify_all();
      }
    });
  }

  void stop() override {
    stopped_ = true;
    if (frames_) {
      frames_->stop = true;
      frames_->ready.notify_all();
    }
  }

  PopResult pop(std::chrono::milliseconds timeout) override {
    PopResult r;
    if (stopped_ || !frames_ || (options_.frames > 0 && next_ >= options_.frames)) {
      r.status = PopStatus::End;
      return r;
    }
    const auto deadline = SteadyClock::now() + timeout;
    const std::size_t step = static_cast<std::size_t>(next_ % options_.motion_steps);
    std::pair<cv::Mat, cv::Mat> images;
    {
      std::unique_lock lock(frames_->mutex);
      if (!frames_->ready.wait_until(lock, deadline, [&] {
            return frames_->steps.size() > step || !frames_->error.empty() || frames_->stop;
          }))
        return r;
      if (!frames_->error.empty()) throw InputError("synthetic source '" + name_ + "': " + frames_->error);
      if (frames_->steps.size() <= step) return r;
      images = frames_->steps[step];
    }
    const auto period = std::chrono::nanoseconds(static_cast<long long>(1e9 / options_.fps));
    if (next_ == 0) {
      t0_ns_ = epochNowNs();
      t0_ = SteadyClock::now();
    }
    if (options_.realtime) {
      const auto due = t0_ + period * next_;
      if (due > deadline) {
        std::this_thread::sleep_until(deadline);
        return r;
      }
      std::this_thread::sleep_until(due);
    }
    r.status = PopStatus::Frame;
    r.frame.index = next_;
    r.frame.left = images.first.clone();
    r.frame.right = images.second.clone();
    r.frame.t_left_ns = r.frame.t_right_ns = t0_ns_ + period.count() * next_;
    ++next_;
    return r;
  }

  CaptureStats stats() const override {
    CaptureStats s;
    s.frames_left = s.frames_right = s.pairs = next_;
    return s;
  }
  std::vector<SourceEvent> takeEvents() override { return {}; }
  CaptureSettings settings() const override {
    CaptureSettings s;
    s.source = "synthetic:" + name_;
    s.timestamps = "synthetic";
    s.frame_rate = options_.realtime ? options_.fps : 0;
    s.settings = {{"scene", name_},
                  {"fps", options_.fps},
                  {"motion_steps", options_.motion_steps},
                  {"motion_radius_m", options_.motion_radius_m},
                  {"realtime", options_.realtime},
                  {"image_scale", options_.image_scale}};
    return s;
  }

 private:
  std::string name_;
  SyntheticOptions options_;
  Scene scene_;
  std::shared_ptr<Frames> frames_;
  bool stopped_ = false;
  long next_ = 0;
  std::int64_t t0_ns_ = 0;
  SteadyClock::time_point t0_;
};

}  // namespace

std::unique_ptr<FrameSource> makeSyntheticSource(const std::string& scene, SyntheticOptions options) {
  return std::make_unique<SyntheticSource>(scene, options);
}

}  // namespace fslab
