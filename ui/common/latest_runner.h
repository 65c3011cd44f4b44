// Latest-wins requests for the controllers (floor, objects): a request that arrives while
// a computation runs is remembered, and only the newest one: it starts when the running
// one finishes (successfully, failed or cancelled), and the ones in between are dropped,
// never queued. The computation runs on the runner's own JobController (style.md 7), so it
// never waits behind the window's scene loader or another controller.
//
//   LatestRunner<FloorParams, FloorComputation> runner_{tr("Floor heights"),
//       [this](const FloorParams& p) {           // on the GUI thread, when p starts
//         auto input = input_;                    // what the worker reads, captured now
//         return Job{[input, p](const JobContext&) { return compute(*input, p); },
//                    [this](FloorComputation& c) { show(c); }};
//       }};
//   runner_.request(params);
//
// reset() is for a new input: the pending request is dropped and the running one's
// result, when it arrives, is not delivered (a frame of another rig, another background).
// Nothing is delivered after the runner is gone: its JobController is destroyed with it,
// which cancels and waits for the worker and drops the queued delivery.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <utility>

#include <QObject>
#include <QString>

#include "ui/common/job_controller.h"

namespace fslab::ui {

template <typename Request, typename Result>
class LatestRunner {
 public:
  // What runs for one request: `work` on the worker thread, `done` with its result on the
  // GUI thread (not called for a result of an input since reset()).
  struct Job {
    std::function<Result(const JobContext&)> work;
    std::function<void(Result&)> done;
  };
  using Prepare = std::function<Job(const Request&)>;

  // `prepare` is called on the GUI thread when a request starts; `idle` (optional) when a
  // computation ends with none pending, or a request finds nothing to do.
  LatestRunner(QString title, Prepare prepare, std::function<void()> idle = {})
      : jobs_(std::make_unique<JobController>()),
        title_(std::move(title)),
        prepare_(std::move(prepare)),
        idle_(std::move(idle)) {
    QObject::connect(jobs_.get(), &JobController::failed, jobs_.get(), [this]() { ++failed_; });
    // finished() follows success, failure and cancellation alike: the next request runs then.
    QObject::connect(jobs_.get(), &JobController::finished, jobs_.get(), [this]() { startNext(); });
  }
  LatestRunner(const LatestRunner&) = delete;
  LatestRunner& operator=(const LatestRunner&) = delete;

  // The runner's jobs, for their progress, failed and cancelled signals.
  JobController* jobs() const { return jobs_.get(); }

  // Remembers `request` as the latest (the one it replaces is dropped) and starts it now
  // when nothing runs.
  void request(Request request) {
    if (pending_) ++dropped_;
    pending_ = std::move(request);
    if (!jobs_->busy()) startNext();
  }
  // Drops the pending request.
  void dropPending() {
    if (pending_) ++dropped_;
    pending_.reset();
  }
  // Drops the pending request and stops the running one at its next check.
  void cancel() {
    dropPending();
    jobs_->cancel();
  }
  // A new input: drops the pending request; the running one's result is not delivered.
  void reset() {
    dropPending();
    ++generation_;
  }

  bool busy() const { return jobs_->busy(); }
  bool hasPending() const { return pending_.has_value(); }
  // Runs whose work returned (delivered or, after reset(), not), runs that failed, and
  // requests dropped because a newer one replaced them (or dropPending, cancel, reset).
  int succeededRuns() const { return succeeded_; }
  int failedRuns() const { return failed_; }
  int droppedRequests() const { return dropped_; }

 private:
  void startNext() {
    if (!pending_) {
      if (!jobs_->busy() && idle_) idle_();
      return;
    }
    const Request request = std::move(*pending_);
    pending_.reset();
    Job job = prepare_(request);
    const int generation = generation_;
    jobs_->start<Result>(title_, std::move(job.work),
                         [this, generation, done = std::move(job.done)](Result& result) {
                           ++succeeded_;
                           if (generation == generation_) done(result);
                         });
  }

  std::unique_ptr<JobController> jobs_;
  QString title_;
  Prepare prepare_;
  std::function<void()> idle_;
  std::optional<Request> pending_;
  int generation_ = 0;
  int succeeded_ = 0;
  int failed_ = 0;
  int dropped_ = 0;
};

}  // namespace fslab::ui
