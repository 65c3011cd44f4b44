#include "ui/common/job_controller.h"

#include <atomic>
#include <exception>

#include <QMetaObject>

#include "core/util/error.h"

namespace fslab::ui {

struct JobContext::State {
  JobController* controller = nullptr;  // outlives the worker (its destructor waits)
  std::atomic<bool> cancel{false};
  std::atomic<double> fraction{0.0};
  std::atomic<bool> progress_pending{false};
};

namespace {
enum Outcome { kSucceeded, kFailed, kCancelled };
}  // namespace

void JobContext::setProgress(double fraction) const {
  state_->fraction.store(fraction);
  // Post only when the GUI has consumed the previous report: a fast worker cannot flood
  // the event queue, and the GUI always shows the newest value.
  if (!state_->progress_pending.exchange(true)) {
    auto state = state_;
    QMetaObject::invokeMethod(
        state->controller,
        [state]() { state->controller->reportProgress(state); },
        Qt::QueuedConnection);
  }
}

bool JobContext::cancelRequested() const { return state_->cancel.load(); }

void JobContext::throwIfCancelled() const {
  if (cancelRequested()) throw Cancelled();
}

std::function<void(double)> JobContext::progressCallback() const {
  JobContext self = *this;
  return [self](double fraction) {
    self.throwIfCancelled();
    self.setProgress(fraction);
  };
}

JobController::JobController(QObject* parent) : QObject(parent) {
  pool_.setMaxThreadCount(1);
}

JobController::~JobController() {
  if (state_) state_->cancel.store(true);
  pool_.waitForDone();
}

bool JobController::startImpl(const QString& title, Task task) {
  if (busy_) return false;
  busy_ = true;
  title_ = title;
  auto state = std::make_shared<JobContext::State>();
  state->controller = this;
  state_ = state;
  emit started(title);
  pool_.start([this, state, task = std::move(task)]() {
    std::function<void()> deliver;
    int outcome = kSucceeded;
    QString message;
    try {
      deliver = task(JobContext(state));
      if (state->cancel.load()) outcome = kCancelled;
    } catch (const Cancelled&) {
      outcome = kCancelled;
    } catch (const std::exception& e) {
      outcome = kFailed;
      message = QString::fromStdString(e.what());
    } catch (...) {
      outcome = kFailed;
      message = QStringLiteral("unknown error");
    }
    QMetaObject::invokeMethod(
        this, [this, state, deliver, outcome, message]() {
          complete(state, deliver, outcome, message);
        },
        Qt::QueuedConnection);
  });
  return true;
}

void JobController::reportProgress(const std::shared_ptr<JobContext::State>& state) {
  state->progress_pending.store(false);
  // A report that arrives after the job completed (or from an older job) is dropped.
  if (state == state_) emit progress(state->fraction.load());
}

void JobController::complete(const std::shared_ptr<JobContext::State>& state,
                             const std::function<void()>& deliver, int outcome,
                             const QString& message) {
  if (state != state_) return;
  const QString title = title_;
  busy_ = false;
  state_.reset();
  if (outcome == kSucceeded) {
    try {
      deliver();
      emit succeeded(title);
    } catch (const std::exception& e) {
      emit failed(title, QString::fromStdString(e.what()));
    }
  } else if (outcome == kCancelled) {
    emit cancelled(title);
  } else {
    emit failed(title, message);
  }
  emit finished(title);
}

void JobController::cancel() {
  if (state_) state_->cancel.store(true);
}

}  // namespace fslab::ui
