// Live cameras in the window: the File menu's live entries (open, stop, record, open the
// last recording), the live source that feeds the window its frames, and the recording
// state in the status bar (● REC, pairs written, drops and a lost camera).
#pragma once

#include <functional>

#include <QObject>
#include <QString>

#include "core/capture/source_spec.h"
#include "ui/app_context.h"

class QAction;
class QLabel;
class QMenu;
class QTimer;

namespace fslab {
struct Workspace;  // core/tasks/workspace.h
}  // namespace fslab

namespace fslab::ui {

class LiveSource;

class CaptureFeature : public QObject {
  Q_OBJECT

 public:
  // `show_workspace` shows a built-in scene's workspace for a synthetic source.
  CaptureFeature(const AppContext& ctx, std::function<void(Workspace)> show_workspace);

  LiveSource* live() const { return live_; }
  // The File menu's live entries.
  void addFileEntries(QMenu* file);
  // The recording state for the status bar (hidden while not recording).
  QLabel* recordLabel() const { return record_label_; }

  // Opens live cameras (or any SOURCE of the spec) with the window's rig; for
  // "synthetic:floor|road" without a rig, the scene's rig and landmarks. The request's
  // settings are the camera settings `fslab-cli record` takes.
  void openLiveSource(const CaptureRequest& request);
  void stopLiveSource();
  // Every pair of the live source from now on into `dir` (a new or empty folder), as
  // `fslab-cli record` writes it, with the window's rig in its session.json; false (and a
  // message) without a live source.
  bool startRecording(const QString& dir);
  void stopRecording();
  bool isRecording() const;
  // The folder of the last recording that ended here ("" before).
  QString lastRecording() const { return last_recording_; }
  // Stops the live source and asks for the last recording (openRecording()).
  void openLastRecording();

 signals:
  // A recording folder to open (File → Open the last recording).
  void openRecording(const QString& dir);

 private:
  void openDialog();
  void recordDialog();
  void showRecordingState();

  AppContext ctx_;
  std::function<void(Workspace)> show_workspace_;
  LiveSource* live_;
  QAction* record_action_ = nullptr;
  QAction* open_last_recording_action_ = nullptr;
  QString last_recording_;  // the folder the last recording of this window went to
  QLabel* record_label_;
  QTimer* record_timer_;
};

}  // namespace fslab::ui
