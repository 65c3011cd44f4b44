// In-memory camera streams whose faults a test scripts (a camera that goes silent, cannot
// be opened, delivers incomplete frames, tears down slowly as a dead Aravis camera does),
// for the camera sources' tests and the app's recording tests without a network.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "core/capture/camera_stream.h"
#include "core/util/error.h"

namespace fslab::testing {

inline std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// What the test changes while a stream runs.
struct Script {
  std::atomic<bool> present{true};   // the factory finds the camera
  std::atomic<bool> sending{true};   // the open stream delivers frames
  std::atomic<int> incomplete_every{0};
  std::atomic<int> opened{0}, stopped{0};
};

constexpr std::int64_t kPeriodNs = 20'000'000;  // 50 fps

// Frames at wall-clock multiples of the period (as Aravis's fake cameras send them), so
// two streams fire together. Pixel value: the frame id; incomplete frames hold 255.
class FakeStream : public CameraStream {
 public:
  FakeStream(std::string id, std::shared_ptr<Script> s) : id_(std::move(id)), s_(std::move(s)) {}
  std::string id() const override { return id_; }
  void start() override { next_ = (nowNs() / kPeriodNs + 1) * kPeriodNs; }
  StreamPop pop(std::chrono::milliseconds timeout) override {
    StreamPop p;
    const std::int64_t deadline = nowNs() + timeout.count() * 1'000'000;
    if (!s_->sending || next_ > deadline) {
      std::this_thread::sleep_for(timeout);
      if (!s_->sending) return p;
      return p;
    }
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<std::int64_t>(0, next_ - nowNs())));
    p.status = StreamPop::Status::Frame;
    p.frame.frame_id = ++id_counter_;
    p.frame.device_t_ns = p.frame.host_t_ns = next_;
    const int every = s_->incomplete_every;
    p.frame.complete = !(every > 0 && id_counter_ % every == 0);
    p.frame.image = cv::Mat(4, 4, CV_8UC1, cv::Scalar(p.frame.complete ? id_counter_ % 200 : 255));
    next_ += kPeriodNs;
    return p;
  }
  void stop() override {
    if (!s_->sending) std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // teardown against a dead camera
    ++s_->stopped;
  }
  nlohmann::json settings() const override { return {{"id", id_}}; }
  double frameRate() const override { return 1e9 / kPeriodNs; }

 private:
  std::string id_;
  std::shared_ptr<Script> s_;
  std::int64_t next_ = 0;
  std::uint64_t id_counter_ = 0;
};

inline StreamFactory fakeCamera(const std::string& id, std::shared_ptr<Script> s) {
  return [id, s]() -> std::unique_ptr<CameraStream> {
    if (!s->present) throw InputError("fake camera '" + id + "': not found");
    ++s->opened;
    return std::make_unique<FakeStream>(id, s);
  };
}

}  // namespace fslab::testing
