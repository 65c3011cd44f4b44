// Live frames for the window (PlotJuggler's pattern, style.md): a capture thread pops
// stereo pairs from any FrameSource (Aravis, V4L2, a recording replayed in real time, a
// synthetic scene; core/capture/source_spec.h) and keeps only the newest under a lock;
// a GUI timer takes it at most every `interval` and emits frameReady(). The window never
// waits for a camera, and a slow consumer skips frames instead of queueing them (the
// skipped count is shown). Camera events (lost, back) arrive as messages; a source that
// ends or cannot be opened emits ended() or failed().
//
// Recording (as `fslab-cli record`, core/capture/recording_writer.h): the capture thread
// hands every pair it pops — not only the ones the window shows — to a RecordingWriter,
// from startRecording() until stopRecording(), the source's end or its failure; the
// writer is finished on the capture thread, never the GUI's, and every frame taken
// before a fault stays readable. A camera lost while recording is logged as
// `fslab-cli record` logs it (core/capture/loss_log.h): stats().faults says it while the
// recording runs, recordingFinished() in its summary, session.json in its capture_stats.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <QMetaType>
#include <QObject>
#include <QString>
#include <QStringList>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/capture/loss_log.h"
#include "core/capture/recording_writer.h"
#include "core/capture/source_spec.h"

class QTimer;

namespace fslab::ui {

struct LiveStats {
  long pairs = 0;          // pairs the source delivered
  long shown = 0;          // pairs handed to the window
  long skipped = 0;        // pairs replaced by a newer one before the window took them
  long dropped = 0;        // the source's own drops: incomplete, missed, unpaired frames
  bool recording = false;  // a recording is being written
  long recorded = 0;       // pairs written to it
  long record_dropped = 0; // pairs its writer dropped (disk behind)
  QStringList faults;      // the recording's camera losses and gaps so far (LossLog::describe)
  bool camera_lost = false;  // a camera of the recording is lost and not back
};

class LiveSource : public QObject {
  Q_OBJECT

 public:
  explicit LiveSource(QObject* parent = nullptr);
  ~LiveSource() override;  // stops the source (the devices are released in the background)

  // Checks and opens `request` (its source: spec, "Command line": SOURCE; its settings as
  // `fslab-cli record` takes them) on the capture thread; a bad request or a camera that
  // cannot be opened gives failed(message).
  void open(const CaptureRequest& request, int interval_ms = 33);
  // As open(), with the source made by `make` on the capture thread instead of from a
  // SOURCE string (tests: in-memory cameras whose faults they script); request() gives
  // back `request`.
  using SourceMaker = std::function<std::unique_ptr<FrameSource>()>;
  void openWith(SourceMaker make, const CaptureRequest& request = {}, int interval_ms = 33);
  void stop();  // finishes a recording first

  // Records every pair from the next one on into `dir` (new or empty) with `session`
  // (rig, software version) in its session.json. recordingStarted() or recordingFailed()
  // follow; recordingFinished() when it ends. False if no source is running.
  bool startRecording(const std::filesystem::path& dir, nlohmann::json session,
                      RecordingOptions options = {});
  void stopRecording();
  bool running() const { return thread_.joinable(); }
  const CaptureRequest& request() const { return request_; }  // the last opened
  LiveStats stats() const;

 signals:
  // fields: left and right are the two fields of a mixed frame (swap_fields: left in the
  // odd rows).
  void frameReady(const cv::Mat& left, const cv::Mat& right, long index, bool fields, bool swap_fields);
  void message(const QString& text);
  void failed(const QString& message);
  void ended();
  void recordingStarted(const QString& dir);
  // error: "" or why the recording stopped early (a write error, the source failing);
  // faults: its camera losses and gaps (LossLog::describe); camera_lost: a camera was lost
  // and did not come back (capture_stats.outcome "camera_lost": the recording is incomplete).
  void recordingFinished(const QString& dir, long pairs, long dropped, const QString& error,
                         const QStringList& faults, bool camera_lost);
  void recordingFailed(const QString& message);  // could not start

 private:
  void poll();
  void run(SourceMaker make);

  struct Shared {
    std::mutex mutex;
    std::optional<cv::Mat> left, right;
    long index = 0;
    bool fields = false, swap_fields = false;
    long pairs = 0, skipped = 0, dropped = 0;
    QStringList messages;
    QString error;
    bool ended = false;
    // Recording: requests from the GUI thread, state and reports from the capture thread.
    struct RecordStart {
      std::filesystem::path dir;
      nlohmann::json session;
      RecordingOptions options;
    };
    std::optional<RecordStart> record_start;
    bool record_stop = false;
    bool recording = false;
    long recorded = 0, record_dropped = 0;
    QStringList record_faults;
    bool record_camera_lost = false;
    std::optional<QString> record_started, record_failed;
    struct RecordEnd {
      QString dir, error;
      long pairs = 0, dropped = 0;
      QStringList faults;
      bool camera_lost = false;
    };
    std::optional<RecordEnd> record_finished;
  };
  std::shared_ptr<Shared> shared_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  QTimer* timer_;
  CaptureRequest request_;
  long shown_ = 0;
};

}  // namespace fslab::ui

Q_DECLARE_METATYPE(cv::Mat)
