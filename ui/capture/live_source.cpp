#include "ui/capture/live_source.h"

#include <algorithm>

#include <QTimer>

#include "core/capture/detached_jobs.h"
#include "core/capture/source_spec.h"

namespace fslab::ui {

LiveSource::LiveSource(QObject* parent) : QObject(parent), timer_(new QTimer(this)) {
  qRegisterMetaType<cv::Mat>();
  connect(timer_, &QTimer::timeout, this, &LiveSource::poll);
}

LiveSource::~LiveSource() { stop(); }

namespace {

QStringList toQStringList(const std::vector<std::string>& lines) {
  QStringList out;
  for (const std::string& l : lines) out << QString::fromStdString(l);
  return out;
}

}  // namespace

void LiveSource::open(const CaptureRequest& request, int interval_ms) {
  openWith([request] { return openSource(request.check(), request.options()); }, request, interval_ms);
}

void LiveSource::openWith(SourceMaker make, const CaptureRequest& request, int interval_ms) {
  stop();
  request_ = request;
  shown_ = 0;
  shared_ = std::make_shared<Shared>();
  stop_ = false;
  thread_ = std::thread(&LiveSource::run, this, std::move(make));
  timer_->start(interval_ms);
}

bool LiveSource::startRecording(const std::filesystem::path& dir, nlohmann::json session,
                                RecordingOptions options) {
  if (!running() || !shared_) return false;
  std::lock_guard lock(shared_->mutex);
  shared_->record_start = Shared::RecordStart{dir, std::move(session), options};
  return true;
}

void LiveSource::stopRecording() {
  if (!shared_) return;
  std::lock_guard lock(shared_->mutex);
  shared_->record_start.reset();
  shared_->record_stop = true;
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
  s.recording = shared_->recording;
  s.recorded = shared_->recorded;
  s.record_dropped = shared_->record_dropped;
  s.faults = shared_->record_faults;
  s.camera_lost = shared_->record_camera_lost;
  s.shown = shown_;
  return s;
}

void LiveSource::run(SourceMaker make) {
  const std::shared_ptr<Shared> shared = shared_;
  auto finish = [&](const QString& error) {
    std::lock_guard lock(shared->mutex);
    shared->error = error;
    shared->ended = true;
  };
  std::unique_ptr<FrameSource> source;
  try {
    source = make();
    source->start();
  } catch (const std::exception& e) {
    finish(QString::fromStdString(e.what()));
    return;
  }
  // The recording, on this thread: the writer takes every popped pair.
  std::shared_ptr<RecordingWriter> writer;
  QString writer_dir;
  nlohmann::json events = nlohmann::json::array();
  std::optional<LossLog> losses;  // the recording's
  std::vector<SourceEvent> away;  // cameras lost now: a recording started later begins without them
  auto recordingStats = [&](const std::string& ended_because) {
    nlohmann::json stats = source->stats().toJson();
    stats["events"] = events;
    stats["ended_because"] = ended_because;
    if (losses) stats.update(losses->toJson(epochNowNs()));
    return stats;
  };
  // Finishes the recording here (its queue written, session.json completed) and reports it.
  auto endRecording = [&](const QString& error, const std::string& because) {
    if (!writer) return;
    writer->finish(recordingStats(because));
    const QString e = !writer->error().empty() ? QString::fromStdString(writer->error()) : error;
    const QStringList faults = toQStringList(losses->describe(epochNowNs(), true));
    const bool camera_lost = losses->outcome() == RecordingOutcome::CameraLost;
    std::lock_guard lock(shared->mutex);
    shared->recording = false;
    shared->recorded = writer->written();
    shared->record_dropped = writer->dropped();
    shared->record_faults = faults;
    shared->record_camera_lost = camera_lost;
    shared->record_finished =
        Shared::RecordEnd{writer_dir, e, writer->written(), writer->dropped(), faults, camera_lost};
    writer.reset();
    losses.reset();
  };
  QString error;
  try {
    while (!stop_) {
      std::optional<Shared::RecordStart> start;
      bool stop_recording = false;
      {
        std::lock_guard lock(shared->mutex);
        start.swap(shared->record_start);
        stop_recording = shared->record_stop;
        shared->record_stop = false;
      }
      if (stop_recording || start) endRecording({}, "stopped by the user");
      if (start) {
        try {
          writer = std::make_shared<RecordingWriter>(start->dir, source->settings(), start->session,
                                                              start->options);
          writer_dir = QString::fromStdString(start->dir.string());
          events = nlohmann::json::array();
          losses.emplace(writer->startNs(), source->settings().frame_rate);
          for (const SourceEvent& e : away) losses->event(e);
          std::lock_guard lock(shared->mutex);
          shared->recording = true;
          shared->recorded = shared->record_dropped = 0;
          shared->record_faults.clear();
          shared->record_camera_lost = false;
          shared->record_started = writer_dir;
        } catch (const std::exception& e) {
          std::lock_guard lock(shared->mutex);
          shared->record_failed = QString::fromStdString(e.what());
        }
      }
      PopResult r = source->pop(std::chrono::milliseconds(100));
      std::vector<SourceEvent> events_now = source->takeEvents();
      for (const SourceEvent& e : events_now) {
        if (e.kind != SourceEvent::Kind::CameraLost && e.kind != SourceEvent::Kind::CameraBack)
          continue;
        away.erase(std::remove_if(away.begin(), away.end(), [&](const auto& a) { return a.role == e.role; }),
                   away.end());
        if (e.kind == SourceEvent::Kind::CameraLost) away.push_back(e);
      }
      if (writer) {
        for (const SourceEvent& e : events_now) {
          events.push_back(toJson(e));
          losses->event(e);
        }
        if (r.status == PopStatus::Frame && writer->push(r.frame)) losses->pair(r.frame);
      }
      const QStringList faults =
          losses && !losses->gaps().empty() ? toQStringList(losses->describe(epochNowNs(), false))
                                            : QStringList();
      const CaptureStats st = source->stats();
      {
        std::lock_guard lock(shared->mutex);
        for (const SourceEvent& e : events_now) {
          shared->messages << QString::fromStdString(e.camera + ": " + e.message);
        }
        shared->dropped = st.incomplete_left + st.incomplete_right + st.missed_left + st.missed_right +
                          st.unpaired_left + st.unpaired_right + st.unread_dropped;
        if (writer) {
          shared->recorded = writer->written();
          shared->record_dropped = writer->dropped();
          shared->record_faults = faults;
          shared->record_camera_lost = losses->outcome() == RecordingOutcome::CameraLost;
        }
        if (r.status == PopStatus::End) break;
        if (r.status == PopStatus::Frame) {
          if (shared->left) ++shared->skipped;
          shared->left = r.frame.left;
          shared->right = r.frame.right;
          shared->index = r.frame.index;
          shared->fields = !r.frame.mixed.empty();
          shared->swap_fields = r.frame.swap_fields;
          ++shared->pairs;
        }
      }
      if (writer && !writer->error().empty()) endRecording({}, "write error");
    }
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
  }
  if (writer && stop_) {
    // The window is closing the source and waits for this thread: the rest of the queue
    // is written in the background (the frames written so far are complete already).
    std::lock_guard lock(shared->mutex);
    shared->recording = false;
    runInBackground([writer, stats = recordingStats("source closed")]() { writer->finish(stats); });
    writer.reset();
  }
  endRecording(error, error.isEmpty() ? "the source ended" : "the source failed: " + error.toStdString());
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
  std::optional<QString> record_started, record_failed;
  std::optional<Shared::RecordEnd> record_finished;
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
    record_started.swap(shared_->record_started);
    record_failed.swap(shared_->record_failed);
    record_finished.swap(shared_->record_finished);
    if (finished && shared_->record_start) {  // asked for as the source was ending
      record_failed = tr("the live source ended before the recording could start");
      shared_->record_start.reset();
    }
  }
  // Signals go out after the lock is released: the window may take its time.
  for (const QString& m : messages) emit message(m);
  if (record_failed) emit recordingFailed(*record_failed);
  if (record_started) emit recordingStarted(*record_started);
  if (left && right) {
    ++shown_;
    emit frameReady(*left, *right, index, fields, swap_fields);
  }
  if (record_finished) {
    emit recordingFinished(record_finished->dir, record_finished->pairs, record_finished->dropped,
                           record_finished->error, record_finished->faults, record_finished->camera_lost);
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
