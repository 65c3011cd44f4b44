// The camera sources' fault handling, against in-memory camera streams whose behaviour
// the test controls: incomplete frames are counted and never handed on; a camera that
// goes silent is reported by name, its teardown (slow, as against a dead Aravis camera)
// never blocks the caller, and the source reconnects when the camera is back.
#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "core/capture/background.h"
#include "core/capture/camera_source.h"
#include "core/util/error.h"

namespace fslab::capture {
namespace {

using namespace std::chrono_literals;

std::int64_t nowNs() {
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
    if (!s_->sending) std::this_thread::sleep_for(1500ms);  // teardown against a dead camera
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

StreamFactory fakeCamera(const std::string& id, std::shared_ptr<Script> s) {
  return [id, s]() -> std::unique_ptr<CameraStream> {
    if (!s->present) throw InputError("fake camera '" + id + "': not found");
    ++s->opened;
    return std::make_unique<FakeStream>(id, s);
  };
}

TEST(CameraSource, IncompleteFramesAreCountedAndNeverHandedOn) {
  auto l = std::make_shared<Script>(), r = std::make_shared<Script>();
  l->incomplete_every = 3;
  auto src = makeStereoCameraSource(fakeCamera("fake-L", l), fakeCamera("fake-R", r), {});
  src->start();
  int pairs = 0;
  while (pairs < 30) {
    PopResult p = src->pop(1000ms);
    ASSERT_EQ(p.status, PopStatus::Frame);
    EXPECT_NE(p.frame.left.at<uchar>(0, 0), 255);
    EXPECT_LE(std::llabs(p.frame.t_left_ns - p.frame.t_right_ns), 0);
    ++pairs;
  }
  src->stop();
  const CaptureStats st = src->stats();
  EXPECT_GE(st.incomplete_left, 10);
  EXPECT_EQ(st.incomplete_right, 0);
  // Every right frame whose left partner was incomplete found no partner.
  EXPECT_GE(st.unpaired_right, st.incomplete_left - 2);
  EXPECT_EQ(st.skew_max_ns, 0);
  EXPECT_TRUE(waitForBackgroundJobs(5s));
}

TEST(CameraSource, ALostCameraIsReportedByNameAndReconnects) {
  auto l = std::make_shared<Script>(), r = std::make_shared<Script>();
  CameraSourceOptions opt;
  opt.lost_after = 300ms;
  opt.reconnect_every = 100ms;
  auto src = makeStereoCameraSource(fakeCamera("fake-L", l), fakeCamera("fake-R", r), opt);
  src->start();
  for (int i = 0; i < 10; ++i) ASSERT_EQ(src->pop(1000ms).status, PopStatus::Frame);

  // The right camera dies: silent stream, and it cannot be opened any more.
  r->present = false;
  r->sending = false;
  std::vector<SourceEvent> events;
  for (int i = 0; i < 40 && events.empty(); ++i) {
    PopResult p = src->pop(100ms);
    if (p.status == PopStatus::Frame) continue;  // pairs made before it died
    auto ev = src->takeEvents();
    events.insert(events.end(), ev.begin(), ev.end());
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SourceEvent::Kind::CameraLost);
  EXPECT_EQ(events[0].camera, "right camera (fake-R)");
  EXPECT_NE(events[0].message.find("lost"), std::string::npos);
  // Its slow teardown runs in the background while the source stays responsive.
  EXPECT_EQ(src->pop(50ms).status, PopStatus::Timeout);
  EXPECT_EQ(src->stats().lost_events, 1);

  // It comes back.
  r->sending = true;
  r->present = true;
  bool back = false;
  int pairs_after = 0;
  for (int i = 0; i < 100 && pairs_after < 5; ++i) {
    PopResult p = src->pop(100ms);
    for (auto& e : src->takeEvents()) back |= e.kind == SourceEvent::Kind::CameraBack && e.camera == "right camera (fake-R)";
    if (p.status == PopStatus::Frame && back) ++pairs_after;
  }
  EXPECT_TRUE(back);
  EXPECT_EQ(pairs_after, 5);
  EXPECT_EQ(src->stats().reconnects, 1);
  EXPECT_EQ(r->opened, 2);
  src->stop();
  EXPECT_TRUE(waitForBackgroundJobs(10s));
  EXPECT_EQ(r->stopped, 2);
  EXPECT_EQ(l->stopped, 1);
}

TEST(CameraSource, MixedSourceSplitsFields) {
  auto s = std::make_shared<Script>();
  CameraSourceOptions opt;
  opt.swap_fields = false;
  auto src = makeMixedCameraSource(fakeCamera("fake-M", s), opt);
  src->start();
  PopResult p = src->pop(1000ms);
  ASSERT_EQ(p.status, PopStatus::Frame);
  EXPECT_EQ(p.frame.left.rows, 2);
  EXPECT_EQ(p.frame.right.rows, 2);
  EXPECT_EQ(p.frame.mixed.rows, 4);
  EXPECT_EQ(p.frame.t_left_ns, p.frame.t_right_ns);
  src->stop();
  EXPECT_TRUE(waitForBackgroundJobs(5s));
}

TEST(CameraSource, ACameraThatIsNotThereIsAnInputError) {
  auto l = std::make_shared<Script>(), r = std::make_shared<Script>();
  r->present = false;
  auto src = makeStereoCameraSource(fakeCamera("fake-L", l), fakeCamera("fake-R", r), {});
  EXPECT_THROW(src->start(), InputError);
}

}  // namespace
}  // namespace fslab::capture
