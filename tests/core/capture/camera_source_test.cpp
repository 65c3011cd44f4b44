// The camera sources' fault handling, against in-memory camera streams whose behaviour
// the test controls: incomplete frames are counted and never handed on; a camera that
// goes silent is reported by name, its teardown (slow, as against a dead Aravis camera)
// never blocks the caller, and the source reconnects when the camera is back.
#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "core/capture/detached_jobs.h"
#include "core/capture/camera_source.h"
#include "core/capture/loss_log.h"
#include "core/util/error.h"
#include "tests/core/capture/fake_camera.h"

namespace fslab {
namespace {

using namespace std::chrono_literals;

using testing::fakeCamera;
using testing::kPeriodNs;
using testing::nowNs;
using testing::Script;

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

// What a recording makes of the same fault (the loop of `fslab-cli record` and the app:
// events and recorded pairs into a LossLog): the lost camera named by its role, the pairs
// before it, and once it is back the gap between two pairs, in whole frame periods (the
// fake cameras fire on exact multiples of the period).
TEST(CameraSource, ALossAndItsGapAreLoggedAsTheRecordingSawThem) {
  auto l = std::make_shared<Script>(), r = std::make_shared<Script>();
  CameraSourceOptions opt;
  opt.lost_after = 300ms;
  opt.reconnect_every = 100ms;
  auto src = makeStereoCameraSource(fakeCamera("fake-L", l), fakeCamera("fake-R", r), opt);
  src->start();
  EXPECT_DOUBLE_EQ(src->settings().frame_rate, 1e9 / kPeriodNs);
  LossLog log(nowNs(), src->settings().frame_rate);
  std::vector<std::int64_t> times;
  auto take = [&](auto until, int max_polls) {
    for (int i = 0; i < max_polls && !until(); ++i) {
      PopResult p = src->pop(50ms);
      for (const SourceEvent& e : src->takeEvents()) log.event(e);
      if (p.status == PopStatus::Frame) {
        log.pair(p.frame);
        times.push_back(p.frame.t_left_ns);
      }
    }
  };
  take([&] { return times.size() >= 10; }, 100);
  r->present = false;
  r->sending = false;
  take([&] { return !log.gaps().empty(); }, 40);
  ASSERT_EQ(log.gaps().size(), 1u);
  EXPECT_EQ(log.outcome(), RecordingOutcome::CameraLost);
  const long before = static_cast<long>(times.size());
  EXPECT_EQ(log.gaps()[0].role, "right");
  EXPECT_EQ(log.gaps()[0].camera, "right camera (fake-R)");
  EXPECT_EQ(log.gaps()[0].pairs_before, before);
  EXPECT_EQ(log.gaps()[0].from_ns, times.back());
  EXPECT_EQ(log.toJson(nowNs())["outcome"], "camera_lost");

  r->present = true;
  r->sending = true;
  take([&] { return static_cast<long>(times.size()) >= before + 5; }, 100);
  ASSERT_GE(static_cast<long>(times.size()), before + 5);
  EXPECT_EQ(log.outcome(), RecordingOutcome::Gaps);
  const CameraGap& g = log.gaps()[0];
  EXPECT_EQ(g.pairs_before, before);
  EXPECT_EQ(g.to_ns, times[before]);
  EXPECT_GT(g.to_ns - g.from_ns, opt.lost_after.count() * 1'000'000);
  EXPECT_EQ((g.to_ns - g.from_ns) % kPeriodNs, 0);
  EXPECT_EQ(log.pairsMissed(g, nowNs()), (g.to_ns - g.from_ns) / kPeriodNs - 1);
  src->stop();
  EXPECT_TRUE(waitForBackgroundJobs(10s));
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
}  // namespace fslab
