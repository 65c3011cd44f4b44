#include "ui/live_source.h"

#include <QTimer>

#include "core/capture/source_spec.h"

namespace fslab::ui {

LiveSource::LiveSource(QObject* parent) : QObject(parent), timer_(new QTimer(this)) {
  qRegisterMetaType<cv::Mat>();
  connect(timer_, &QTimer::timeout, this, &LiveSource::poll);
}

LiveSource::~LiveSource() { stop(); }

void LiveSource::open(const QString& spec, int interval_ms) {
  stop();
  spec_ = spec;
  shown_ = 0;
  shared_ = std::make_shared<Shared>();
  stop_ = false;
  thread_ = std::thread(&LiveSource::run, this, spec.toStdString());
  timer_->start(interval_ms);
}

void LiveSource::stop() {
  timer_->stop();
  stop_ = true;
  // pop() returns within its timeout; FrameSource::stop() does not wait for devices.
  if (thread_.joinable()) thread_.join();
}

LiveStats LiveSource::stats() const {
  LiveStats s;
  if (!shared_) return s;
  std::lock_guard lock(shared_->mutex);
  s.pairs = shared_->pairs;
  s.skipped = shared_->skipped;
  s.dropped = shared_->dropped;
  s.shown = shown_;
  return s;
}

void LiveSource::run(std::string spec) {
  const std::shared_ptr<Shared> shared = shared_;
  auto finish = [&](const QString& error) {
    std::lock_guard lock(shared->mutex);
    shared->error = error;
    shared->ended = true;
  };
  std::unique_ptr<capture::FrameSource> source;
  try {
    source = capture::openSource(capture::parseSourceSpec(spec));
    source->start();
  } catch (const std::exception& e) {
    finish(QString::fromStdString(e.what()));
    return;
  }
  QString error;
  try {
    while (!stop_) {
      capture::PopResult r = source->pop(std::chrono::milliseconds(100));
      std::vector<capture::SourceEvent> events = source->takeEvents();
      const capture::CaptureStats st = source->stats();
      std::lock_guard lock(shared->mutex);
      for (const capture::SourceEvent& e : events) {
        shared->messages << QString::fromStdString(e.camera + ": " + e.message);
      }
      shared->dropped = st.incomplete_left + st.incomplete_right + st.missed_left + st.missed_right +
                        st.unpaired_left + st.unpaired_right + st.unread_dropped;
      if (r.status == capture::PopStatus::End) break;
      if (r.status != capture::PopStatus::Frame) continue;
      if (shared->left) ++shared->skipped;
      shared->left = r.frame.left;
      shared->right = r.frame.right;
      shared->index = r.frame.index;
      shared->fields = !r.frame.mixed.empty();
      shared->swap_fields = r.frame.swap_fields;
      ++shared->pairs;
    }
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
  }
  source->stop();
  finish(error);
}

void LiveSource::poll() {
  if (!shared_) return;
  std::optional<cv::Mat> left, right;
  long index = 0;
  bool fields = false, swap_fields = false;
  QStringList messages;
  QString error;
  bool finished = false;
  {
    std::lock_guard lock(shared_->mutex);
    left.swap(shared_->left);
    right.swap(shared_->right);
    shared_->left.reset();
    shared_->right.reset();
    index = shared_->index;
    fields = shared_->fields;
    swap_fields = shared_->swap_fields;
    messages.swap(shared_->messages);
    error = shared_->error;
    finished = shared_->ended;
  }
  // Signals go out after the lock is released: the window may take its time.
  for (const QString& m : messages) emit message(m);
  if (left && right) {
    ++shown_;
    emit frameReady(*left, *right, index, fields, swap_fields);
  }
  if (finished) {
    timer_->stop();
    if (thread_.joinable()) thread_.join();
    if (!error.isEmpty()) {
      emit failed(error);
    } else {
      emit ended();
    }
  }
}

}  // namespace fslab::ui
