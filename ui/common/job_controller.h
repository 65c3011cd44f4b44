// Long work off the GUI thread (style.md, 7): a job is a function over a JobContext that
// runs on a worker thread, reports progress and honours a cancel request; its result and
// every progress report come back to the GUI thread as queued calls, so the window never
// blocks and widgets are only touched on their own thread.
//
//   controller->start<RenderedScene>("Rendering", [](const JobContext& ctx) {
//       return renderScene(scene, ctx.progressCallback()); },
//     [this](RenderedScene& r) { showScene(r); });
//
// One job runs at a time per controller; the GUI decides whether to queue, refuse or
// cancel. The same core functions run unchanged in the CLI (with a stderr progress
// callback) and in tests (with none).
#pragma once

#include <functional>
#include <memory>

#include <QObject>
#include <QString>
#include <QThreadPool>

namespace fslab::ui {

class JobController;

// What the work function sees. Cheap to copy; every member is thread-safe.
class JobContext {
 public:
  // fraction in [0, 1]. Reports are coalesced: the GUI sees the latest value at most once
  // per event-loop turn, however often the worker reports.
  void setProgress(double fraction) const;
  bool cancelRequested() const;
  // Throws fslab::Cancelled when a cancel was requested.
  void throwIfCancelled() const;
  // For core functions that take `std::function<void(double)> progress`: reports the
  // fraction, and throws fslab::Cancelled when a cancel was requested (the core lets it
  // propagate out of the call).
  std::function<void(double)> progressCallback() const;

  struct State;

 private:
  friend class JobController;
  explicit JobContext(std::shared_ptr<State> state) : state_(std::move(state)) {}
  std::shared_ptr<State> state_;
};

class JobController : public QObject {
  Q_OBJECT

 public:
  explicit JobController(QObject* parent = nullptr);
  // Requests cancellation of a running job and waits for its worker to return; the job's
  // `done` is then not called.
  ~JobController() override;

  bool busy() const { return busy_; }
  QString currentTitle() const { return title_; }

  // Starts `work` on the worker thread. When it returns, `done(result)` runs on this
  // object's thread, then succeeded() and finished() are emitted. When it throws,
  // `done` is not called: fslab::Cancelled emits cancelled(), any other exception
  // failed(message); finished() follows either. Returns false, doing nothing, while a
  // job is running.
  template <typename Result>
  bool start(const QString& title, std::function<Result(const JobContext&)> work,
             std::function<void(Result&)> done) {
    return startImpl(title, [work = std::move(work), done = std::move(done)](
                                const JobContext& ctx) -> std::function<void()> {
      auto result = std::make_shared<Result>(work(ctx));
      return [done, result]() { done(*result); };
    });
  }

 public slots:
  // Asks the running job to stop; it stops at its next progress report or check.
  void cancel();

 signals:
  void started(const QString& title);
  void progress(double fraction);
  void succeeded(const QString& title);
  void failed(const QString& title, const QString& message);
  void cancelled(const QString& title);
  void finished(const QString& title);

 private:
  // `task` runs on the worker and returns what to run on the GUI thread afterwards.
  using Task = std::function<std::function<void()>(const JobContext&)>;
  bool startImpl(const QString& title, Task task);
  friend class JobContext;
  void reportProgress(const std::shared_ptr<JobContext::State>& state);
  void complete(const std::shared_ptr<JobContext::State>& state,
                const std::function<void()>& deliver, int outcome, const QString& message);

  QThreadPool pool_;
  std::shared_ptr<JobContext::State> state_;
  QString title_;
  bool busy_ = false;
};

}  // namespace fslab::ui
