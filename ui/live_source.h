// Live frames for the window (PlotJuggler's pattern, style.md): a capture thread pops
// stereo pairs from any FrameSource (Aravis, V4L2, a recording replayed in real time, a
// synthetic scene; core/capture/source_spec.h) and keeps only the newest under a lock;
// a GUI timer takes it at most every `interval` and emits frameReady(). The window never
// waits for a camera, and a slow consumer skips frames instead of queueing them (the
// skipped count is shown). Camera events (lost, back) arrive as messages; a source that
// ends or cannot be opened emits ended() or failed().
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <QMetaType>
#include <QObject>
#include <QString>
#include <QStringList>

#include <opencv2/core.hpp>

class QTimer;

namespace fslab::ui {

struct LiveStats {
  long pairs = 0;          // pairs the source delivered
  long shown = 0;          // pairs handed to the window
  long skipped = 0;        // pairs replaced by a newer one before the window took them
  long dropped = 0;        // the source's own drops: incomplete, missed, unpaired frames
};

class LiveSource : public QObject {
  Q_OBJECT

 public:
  explicit LiveSource(QObject* parent = nullptr);
  ~LiveSource() override;  // stops the source (the devices are released in the background)

  // Parses and opens `spec` (spec, "Command line": SOURCE) on the capture thread; a bad
  // spec or a camera that cannot be opened gives failed(message).
  void open(const QString& spec, int interval_ms = 33);
  void stop();
  bool running() const { return thread_.joinable(); }
  QString spec() const { return spec_; }
  LiveStats stats() const;

 signals:
  // fields: left and right are the two fields of a mixed frame (swap_fields: left in the
  // odd rows).
  void frameReady(const cv::Mat& left, const cv::Mat& right, long index, bool fields, bool swap_fields);
  void message(const QString& text);
  void failed(const QString& message);
  void ended();

 private:
  void poll();
  void run(std::string spec);

  struct Shared {
    std::mutex mutex;
    std::optional<cv::Mat> left, right;
    long index = 0;
    bool fields = false, swap_fields = false;
    long pairs = 0, skipped = 0, dropped = 0;
    QStringList messages;
    QString error;
    bool ended = false;
  };
  std::shared_ptr<Shared> shared_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  QTimer* timer_;
  QString spec_;
  long shown_ = 0;
};

}  // namespace fslab::ui

Q_DECLARE_METATYPE(cv::Mat)
