// JobController: work runs on a worker thread, results and progress come back on the GUI
// thread through queued calls, errors and cancellation end a job without its result.
#include "ui/common/job_controller.h"

#include <atomic>
#include <chrono>
#include <thread>

#include <QSignalSpy>
#include <QTest>
#include <QThread>
#include <gtest/gtest.h>

#include "core/util/error.h"

namespace fslab::ui {
namespace {

constexpr int kWaitMs = 20000;

TEST(JobController, RunsOffTheGuiThreadAndDeliversOnIt) {
  JobController jobs;
  QSignalSpy started(&jobs, &JobController::started);
  QSignalSpy succeeded(&jobs, &JobController::succeeded);
  QSignalSpy finished(&jobs, &JobController::finished);
  QSignalSpy progress(&jobs, &JobController::progress);
  QThread* gui = QThread::currentThread();
  QThread* worker = nullptr;
  QThread* delivered_on = nullptr;
  int result = 0;
  ASSERT_TRUE(jobs.start<int>(
      "sum",
      [&worker](const JobContext& ctx) {
        worker = QThread::currentThread();
        int sum = 0;
        for (int i = 1; i <= 4; ++i) {
          sum += i;
          ctx.setProgress(i / 4.0);
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return sum;
      },
      [&](int& r) {
        delivered_on = QThread::currentThread();
        result = r;
      }));
  EXPECT_TRUE(jobs.busy());
  EXPECT_EQ(started.count(), 1);
  EXPECT_EQ(result, 0);  // start() returned before the work was done
  ASSERT_TRUE(finished.wait(kWaitMs));
  EXPECT_EQ(result, 10);
  EXPECT_NE(worker, nullptr);
  EXPECT_NE(worker, gui);
  EXPECT_EQ(delivered_on, gui);
  EXPECT_EQ(succeeded.count(), 1);
  EXPECT_EQ(succeeded.at(0).at(0).toString(), "sum");
  EXPECT_FALSE(jobs.busy());
  // Progress is coalesced, but the last report is never lost.
  QTest::qWait(50);
  ASSERT_GE(progress.count(), 1);
  EXPECT_DOUBLE_EQ(progress.last().at(0).toDouble(), 1.0);
}

TEST(JobController, AFailureReportsTheMessageAndSkipsTheResult) {
  JobController jobs;
  QSignalSpy failed(&jobs, &JobController::failed);
  QSignalSpy finished(&jobs, &JobController::finished);
  bool done = false;
  jobs.start<int>(
      "bad", [](const JobContext&) -> int { throw InputError("rig.json: cameras[0].fx: must be > 0"); },
      [&](int&) { done = true; });
  ASSERT_TRUE(finished.wait(kWaitMs));
  ASSERT_EQ(failed.count(), 1);
  EXPECT_EQ(failed.at(0).at(1).toString(), "rig.json: cameras[0].fx: must be > 0");
  EXPECT_FALSE(done);
}

TEST(JobController, CancelStopsTheWorkAtItsNextProgressReport) {
  JobController jobs;
  QSignalSpy cancelled(&jobs, &JobController::cancelled);
  QSignalSpy succeeded(&jobs, &JobController::succeeded);
  QSignalSpy finished(&jobs, &JobController::finished);
  std::atomic<bool> running{false};
  bool done = false;
  jobs.start<int>(
      "endless",
      [&running](const JobContext& ctx) {
        auto progress = ctx.progressCallback();
        running = true;
        // Bounded, so that a broken cancel fails the test instead of hanging it.
        for (int i = 0; i < 2000; ++i) {
          progress(i / 2000.0);
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        return 1;
      },
      [&](int&) { done = true; });
  // A second job is refused while one runs.
  EXPECT_FALSE(jobs.start<int>("second", [](const JobContext&) { return 2; }, [](int&) {}));
  ASSERT_TRUE(QTest::qWaitFor([&] { return running.load(); }, kWaitMs));
  jobs.cancel();
  ASSERT_TRUE(finished.wait(kWaitMs));
  EXPECT_EQ(cancelled.count(), 1);
  EXPECT_EQ(succeeded.count(), 0);
  EXPECT_FALSE(done);
  // The controller takes the next job.
  EXPECT_TRUE(jobs.start<int>("next", [](const JobContext&) { return 3; }, [](int&) {}));
  EXPECT_TRUE(finished.wait(kWaitMs));
}

TEST(JobController, DestroyingItCancelsAndWaitsForTheWorker) {
  std::atomic<bool> running{false}, returned{false};
  bool done = false;
  {
    JobController jobs;
    jobs.start<int>(
        "endless",
        [&](const JobContext& ctx) {
          running = true;
          while (!ctx.cancelRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
          returned = true;
          return 0;
        },
        [&](int&) { done = true; });
    ASSERT_TRUE(QTest::qWaitFor([&] { return running.load(); }, kWaitMs));
  }
  EXPECT_TRUE(returned.load());
  QTest::qWait(20);  // a stray queued delivery would run here
  EXPECT_FALSE(done);
}

}  // namespace
}  // namespace fslab::ui
