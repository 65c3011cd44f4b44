// LatestRunner: requests that arrive while one runs are coalesced to the newest, which
// always runs next; cancel() and reset() drop what is pending and keep a stale result
// from being delivered; nothing is delivered after the runner is gone. The work waits on
// a gate the test opens, so "while it runs" is a fact of the test, not of timing.
#include "ui/common/latest_runner.h"

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <QSignalSpy>
#include <QTest>
#include <gtest/gtest.h>

#include "core/util/error.h"

namespace fslab::ui {
namespace {

constexpr int kWaitMs = 20000;

// Opened by the test; the work waits on it (checking for cancellation meanwhile).
struct Gate {
  std::atomic<bool> open{false};
  std::atomic<int> waiting{0};  // works that reached the gate
  void pass(const JobContext& ctx) {
    ++waiting;
    while (!open.load()) {
      ctx.throwIfCancelled();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
};

using Runner = LatestRunner<int, int>;

// A runner whose job for request r returns r * 10 after the gate; it records which
// requests started (prepare) and which results were delivered.
struct Fixture {
  std::shared_ptr<Gate> gate = std::make_shared<Gate>();
  std::vector<int> started, delivered;
  int idle = 0;
  std::unique_ptr<Runner> runner = std::make_unique<Runner>(
      "test",
      [this](const int& r) {
        started.push_back(r);
        auto gate = this->gate;
        return Runner::Job{[gate, r](const JobContext& ctx) {
                             gate->pass(ctx);
                             if (r < 0) throw InputError("negative request");
                             return r * 10;
                           },
                           [this](int& result) { delivered.push_back(result); }};
      },
      [this]() { ++idle; });

  bool settle() {
    return QTest::qWaitFor([this]() { return !runner->busy() && !runner->hasPending(); }, kWaitMs);
  }
  bool reachGate(int n) {
    return QTest::qWaitFor([this, n]() { return gate->waiting.load() >= n; }, kWaitMs);
  }
};

TEST(LatestRunner, ARequestSupersededWhileOneRunsIsDroppedAndTheLatestRuns) {
  Fixture f;
  f.runner->request(1);
  EXPECT_TRUE(f.runner->busy());
  ASSERT_TRUE(f.reachGate(1));
  f.runner->request(2);  // superseded by 3 before 1 is done
  f.runner->request(3);
  f.runner->request(4);
  EXPECT_TRUE(f.runner->hasPending());
  EXPECT_EQ(f.runner->droppedRequests(), 2);
  f.gate->open = true;
  ASSERT_TRUE(f.settle());
  EXPECT_EQ(f.started, (std::vector<int>{1, 4}));
  EXPECT_EQ(f.delivered, (std::vector<int>{10, 40}));
  EXPECT_EQ(f.runner->succeededRuns(), 2);
  EXPECT_EQ(f.runner->droppedRequests(), 2);
  EXPECT_EQ(f.idle, 1);  // once, when 4 was done with nothing pending
}

TEST(LatestRunner, TheLatestRequestAlwaysRunsLast) {
  Fixture f;
  f.gate->open = true;
  // Bursts while the event loop turns between some of them: whatever was dropped, the
  // last request of each burst is the last delivered.
  for (int burst = 0; burst < 5; ++burst) {
    for (int i = 0; i < 7; ++i) {
      f.runner->request(burst * 100 + i);
      if (i % 3 == 0) QTest::qWait(1);
    }
    ASSERT_TRUE(f.settle());
    ASSERT_FALSE(f.delivered.empty());
    EXPECT_EQ(f.delivered.back(), (burst * 100 + 6) * 10);
    EXPECT_EQ(f.started.back(), burst * 100 + 6);
  }
  EXPECT_EQ(int(f.started.size()) + f.runner->droppedRequests(), 35);
  EXPECT_EQ(f.runner->succeededRuns(), int(f.started.size()));
}

TEST(LatestRunner, CancelStopsTheRunningOneAndDropsThePending) {
  Fixture f;
  QSignalSpy cancelled(f.runner->jobs(), &JobController::cancelled);
  f.runner->request(1);
  ASSERT_TRUE(f.reachGate(1));
  f.runner->request(2);
  f.runner->cancel();
  EXPECT_FALSE(f.runner->hasPending());
  ASSERT_TRUE(f.settle());
  EXPECT_EQ(cancelled.count(), 1);
  EXPECT_TRUE(f.delivered.empty());
  EXPECT_EQ(f.started, (std::vector<int>{1}));
  EXPECT_EQ(f.runner->droppedRequests(), 1);
  EXPECT_EQ(f.runner->succeededRuns(), 0);
  // The runner takes requests again.
  f.gate->open = true;
  f.runner->request(5);
  ASSERT_TRUE(f.settle());
  EXPECT_EQ(f.delivered, (std::vector<int>{50}));
}

TEST(LatestRunner, AfterResetTheRunningResultIsNotDelivered) {
  Fixture f;
  f.runner->request(1);
  ASSERT_TRUE(f.reachGate(1));
  f.runner->request(2);
  f.runner->reset();  // a new input: 1 is stale, 2 is dropped
  EXPECT_FALSE(f.runner->hasPending());
  f.runner->request(3);
  f.gate->open = true;
  ASSERT_TRUE(f.settle());
  EXPECT_EQ(f.started, (std::vector<int>{1, 3}));
  EXPECT_EQ(f.delivered, (std::vector<int>{30}));
  EXPECT_EQ(f.runner->succeededRuns(), 2);  // 1 ran to the end, only not delivered
  EXPECT_EQ(f.runner->droppedRequests(), 1);
}

TEST(LatestRunner, AFailedRunIsCountedAndThePendingOneRunsNext) {
  Fixture f;
  QSignalSpy failed(f.runner->jobs(), &JobController::failed);
  f.runner->request(-1);
  ASSERT_TRUE(f.reachGate(1));
  f.runner->request(7);
  f.gate->open = true;
  ASSERT_TRUE(f.settle());
  ASSERT_EQ(failed.count(), 1);
  EXPECT_TRUE(failed.at(0).at(1).toString().contains("negative request"));
  EXPECT_EQ(f.runner->failedRuns(), 1);
  EXPECT_EQ(f.delivered, (std::vector<int>{70}));
}

TEST(LatestRunner, NothingIsDeliveredAfterTheRunnerIsGone) {
  // Destroyed while the work runs: the destructor cancels it and waits.
  {
    Fixture f;
    f.runner->request(1);
    ASSERT_TRUE(f.reachGate(1));
    f.runner->request(2);
    f.runner.reset();
    QTest::qWait(50);
    EXPECT_TRUE(f.delivered.empty());
    EXPECT_EQ(f.started, (std::vector<int>{1}));
  }
  // Destroyed after the work returned, with its delivery queued but not yet run.
  {
    Fixture f;
    f.gate->open = true;
    f.runner->request(4);
    // Waits for the worker without turning the event loop, so the delivery stays queued
    // (the destructor's wait covers a worker slower than this).
    const auto t0 = std::chrono::steady_clock::now();
    while (f.gate->waiting.load() < 1 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    f.runner.reset();
    QTest::qWait(50);
    EXPECT_TRUE(f.delivered.empty());
    EXPECT_EQ(f.started, (std::vector<int>{4}));
  }
}

}  // namespace
}  // namespace fslab::ui
