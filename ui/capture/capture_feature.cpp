#include "ui/capture/capture_feature.h"

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QFileDialog>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QSettings>
#include <QTimer>

#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/synth/scene.h"
#include "ui/capture/live_source.h"
#include "ui/capture/live_source_dialog.h"
#include "core/tasks/workspace.h"

namespace fslab::ui {

CaptureFeature::CaptureFeature(const AppContext& ctx, std::function<void(Workspace)> show_workspace)
    : QObject(ctx.window),
      ctx_(ctx),
      show_workspace_(std::move(show_workspace)),
      live_(new LiveSource(ctx.window)),
      record_label_(new QLabel),
      record_timer_(new QTimer(this)) {
  record_label_->setObjectName("recordingState");
  record_label_->setStyleSheet("color: #c62828; font-weight: bold");
  record_label_->hide();
  record_timer_->setInterval(500);
  connect(record_timer_, &QTimer::timeout, this, &CaptureFeature::showRecordingState);

  connect(live_, &LiveSource::message, this, [this](const QString& m) { ctx_.showStatus(m, 10000); });
  connect(live_, &LiveSource::failed, this, [this](const QString& m) {
    ctx_.warn(tr("Live source"), m);
  });
  connect(live_, &LiveSource::ended, this, [this]() { ctx_.showStatus(tr("Live source ended"), 10000); });
  connect(live_, &LiveSource::recordingStarted, this, [this](const QString& dir) {
    ctx_.showStatus(tr("Recording into %1").arg(dir), 6000);
    showRecordingState();
  });
  connect(live_, &LiveSource::recordingFailed, this, [this](const QString& m) {
    record_timer_->stop();
    showRecordingState();
    ctx_.warn(tr("Record live frames"), m);
  });
  connect(live_, &LiveSource::recordingFinished, this,
          [this](const QString& dir, long pairs, long dropped, const QString& error, const QStringList& faults,
                 bool camera_lost) {
            record_timer_->stop();
            showRecordingState();
            if (pairs > 0) {
              last_recording_ = dir;
              open_last_recording_action_->setEnabled(true);
            }
            QString text = tr("Recorded %1 pairs into %2").arg(pairs).arg(dir);
            if (dropped) text += tr(" (%1 dropped: the disk fell behind)").arg(dropped);
            if (!error.isEmpty()) text += tr("; stopped early: %1").arg(error);
            if (camera_lost) text += tr("; incomplete");
            if (!faults.isEmpty()) text += "; " + faults.join("; ");
            if (!error.isEmpty() || camera_lost) {
              ctx_.warn(tr("Recording"), text);
            } else {
              ctx_.showStatus(text, 15000);
            }
          });
}

void CaptureFeature::addFileEntries(QMenu* file) {
  QAction* live = file->addAction(tr("Open &live cameras…"), this, &CaptureFeature::openDialog);
  live->setShortcut(QKeySequence(QStringLiteral("Ctrl+L")));
  file->addAction(tr("S&top live cameras"), this, &CaptureFeature::stopLiveSource);
  record_action_ = file->addAction(tr("&Record live frames…"));
  record_action_->setCheckable(true);
  record_action_->setShortcut(QKeySequence(QStringLiteral("Ctrl+R")));
  record_action_->setStatusTip(tr("Write every live pair into a recording folder, as fslab-cli record does; "
                                  "again to stop"));
  connect(record_action_, &QAction::triggered, this, [this](bool on) {
    if (on) {
      recordDialog();
    } else {
      stopRecording();
    }
    showRecordingState();
  });
  open_last_recording_action_ =
      file->addAction(tr("Open the last recordin&g"), this, &CaptureFeature::openLastRecording);
  open_last_recording_action_->setEnabled(false);
  open_last_recording_action_->setStatusTip(tr("Stop the live source and open the recording just made"));
}

void CaptureFeature::openDialog() {
  QSettings settings;
  CaptureRequest initial;
  initial.source = "synthetic:floor";
  initial.realtime = true;  // a recording opened as a live source plays as it was taken
  try {
    const QString saved = settings.value("live/request").toString();
    if (!saved.isEmpty()) initial = CaptureRequest::fromJson(nlohmann::json::parse(saved.toStdString()));
  } catch (const std::exception&) {
    // A damaged setting: start from the defaults.
  }
  LiveSourceDialog dialog(initial, ctx_.window);
  dialog.refresh();
  if (dialog.exec() != QDialog::Accepted) return;
  const CaptureRequest request = dialog.request();
  settings.setValue("live/request", QString::fromStdString(request.toJson().dump()));
  openLiveSource(request);
}

void CaptureFeature::openLiveSource(const CaptureRequest& request) {
  const std::string text = request.source;
  const QString spec = QString::fromStdString(text);
  if (ctx_.workspace->rig.cameras.empty() && spec.startsWith("synthetic:")) {
    // A built-in scene's own rig and landmarks: the demo needs nothing else.
    try {
      const Scene scene = builtinScene(text.substr(10));
      Workspace w;
      w.rig = scene.rig;
      w.landmarks = scene.landmarks();
      w.target_area = sceneTargetArea(scene);
      w.title = "live: " + text;
      show_workspace_(std::move(w));
    } catch (const std::exception&) {
      // A scene file: its rig comes with the frames' size check below.
    }
  }
  Workspace& ws = *ctx_.workspace;
  ws.source.kind = SessionSource::Kind::kLive;
  ws.source.spec = text;
  // The settings go into saved sessions (the source is in `spec`).
  ws.source.capture = request.toJson();
  ws.source.capture.erase("source");
  ctx_.window->setWindowTitle(tr("live: %1 — fslab").arg(spec));
  live_->open(request);
  ctx_.showStatus(tr("Opening %1…").arg(spec), 4000);
}

void CaptureFeature::stopLiveSource() {
  if (!live_->running()) return;
  const bool was_recording = live_->stats().recording;
  live_->stop();
  const LiveStats st = live_->stats();
  QString text = tr("Live source stopped: %1 pairs, %2 shown, %3 skipped for display, %4 dropped by the source")
                     .arg(st.pairs).arg(st.shown).arg(st.skipped).arg(st.dropped);
  if (was_recording) text += tr("; the recording ends with the frames it has queued (%1 written so far)").arg(st.recorded);
  ctx_.showStatus(text, 10000);
  showRecordingState();
}

void CaptureFeature::recordDialog() {
  if (!live_->running()) {
    ctx_.showStatus(tr("Record live frames: open live cameras first (File → Open live cameras)"), 10000);
    return;
  }
  QSettings settings;
  const QString parent = QFileDialog::getExistingDirectory(
      ctx_.window, tr("Record into a new folder inside"), settings.value("record/parent", QDir::homePath()).toString());
  if (parent.isEmpty()) return;
  settings.setValue("record/parent", parent);
  const QString stamp = QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
  startRecording(QDir(parent).filePath("fslab-recording-" + stamp));
}

bool CaptureFeature::startRecording(const QString& dir) {
  if (!live_->running()) {
    ctx_.showStatus(tr("Record live frames: no live source is open"), 10000);
    showRecordingState();
    return false;
  }
  // As `fslab-cli record --rig`: the rig the frames are measured with goes along.
  nlohmann::json session = {{"software_version", softwareVersion()}};
  if (!ctx_.workspace->rig.cameras.empty()) session["rig"] = rigToJson(ctx_.workspace->rig);
  const bool ok = live_->startRecording(dir.toStdString(), session);
  record_timer_->start();
  return ok;
}

void CaptureFeature::stopRecording() { live_->stopRecording(); }

bool CaptureFeature::isRecording() const { return live_->stats().recording; }

void CaptureFeature::openLastRecording() {
  if (last_recording_.isEmpty()) return;
  stopLiveSource();
  emit openRecording(last_recording_);
}

void CaptureFeature::showRecordingState() {
  const LiveStats st = live_->stats();
  if (record_action_) record_action_->setChecked(st.recording || (record_timer_->isActive() && live_->running()));
  record_label_->setVisible(st.recording);
  if (st.recording) {
    // A lost camera as LossLog says it (and as fslab-cli record prints it); gaps counted.
    QString faults;
    if (st.camera_lost) faults = tr(" — ") + st.faults.back();
    else if (!st.faults.isEmpty()) faults = st.faults.size() == 1 ? tr(" — 1 gap") : tr(" — %1 gaps").arg(st.faults.size());
    record_label_->setText(tr("● REC %1 pairs").arg(st.recorded) +
                           (st.record_dropped ? tr(" (%1 dropped: disk behind)").arg(st.record_dropped) : QString()) +
                           faults);
    record_label_->setToolTip(st.faults.join("\n"));
  }
  if (!st.recording && !live_->running()) record_timer_->stop();
}

}  // namespace fslab::ui
