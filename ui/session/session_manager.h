// Opening and saving what the main window shows: session files (fslab.session.v1), a
// stereo pair of image files with a rig, a recording's frames, rig / landmark /
// parameter files, recent sessions and files dropped on the window. Loading runs in the
// window's job controller (progress, cancel); errors are messages naming the file.
// The window stays the owner of what is shown: this class only builds workspaces and
// hands them over through SessionHost::setWorkspace() (ui/session/session_host.h).
//
// Unsaved changes: what a save would write (the session of the workspace and the floor
// parameters in use) is compared with what was there when the workspace was opened or
// last saved; modified() is true while they differ, so an edit undone is no longer a
// change. The window calls markUnmodified() when it shows a new workspace and
// checkModified() after each edit (parameters, target area, landmarks, picks, rig, a
// recording's frame). The objects' background frames are not part of a session
// (docs/sessions.md), so adding or clearing them changes nothing a save would keep.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>

#include <QObject>
#include <QString>
#include <QStringList>

#include "core/session/session.h"

class QMenu;
class QWidget;

namespace fslab {
struct Workspace;  // core/tasks/workspace.h
}

namespace fslab::ui {

class JobContext;
class SessionHost;

class SessionManager : public QObject {
  Q_OBJECT

 public:
  // `host` (the window) outlives the manager; `parent` owns it.
  SessionManager(SessionHost* host, QObject* parent);

  // The session file the window shows ("" when none was opened or saved).
  QString currentPath() const { return current_path_; }

  // Recent session files, newest first (QSettings "session/recent", at most 10).
  QStringList recentSessions() const;
  // Fills `menu` with the recent sessions (rebuilt whenever they change).
  void attachRecentMenu(QMenu* menu);

  // The workspace differs from what was opened or last saved (see the top of the file).
  bool modified() const { return modified_; }
  // What is shown now is what was opened or saved.
  void markUnmodified();
  // Compares what a save would write with what was opened or saved; modifiedChanged on a change.
  void checkModified();

  // What a dropped or opened file is: a session, rig, landmarks, observations or floor
  // parameters file (by its "format"), another tool's calibration file (a rig, by its
  // content: core/calib/interop.h), an image, or a recording folder.
  enum class FileKind { kSession, kRig, kLandmarks, kObservations, kFloorParams, kImage, kRecording, kUnknown };
  static FileKind classify(const QString& path);

 public slots:
  // Loads the session in a job; the window shows it when done. Errors: a message box
  // (or, with `quiet`, only the jobs' failed signal — for --session and tests).
  void openSession(const QString& path);
  // Saves the window's state; false (after a message) when it cannot be written.
  bool saveSession(const QString& path);
  // Dialogs.
  void openSessionDialog();
  bool saveSessionDialog();  // Save as
  bool saveCurrent();        // Save (asks for a name the first time)
  void openImagesDialog();
  void openRecordingDialog();
  void openRigDialog();
  void openLandmarksDialog();
  // Opens a pair of images with the current rig (or the rig read from `rig_paths`: a rig
  // or another tool's calibration file, or a ROS camera_info pair), a recording folder with
  // its own rig.
  void openImages(const QString& left, const QString& right, const QStringList& rig_paths = {});
  void openRecording(const QString& dir);
  // Shows another frame of the open recording (the rig, landmarks and picks stay).
  void showRecordingFrame(long frame);
  // Files dropped on the window: each is opened by its kind; two images make a pair
  // (the one whose name holds "right", or else the second, is the right image).
  void openFiles(const QStringList& paths);

 signals:
  void sessionSaved(const QString& path);
  // Something could not be opened or saved (the message names the file and problem).
  void error(const QString& message);
  void recentChanged();
  void modifiedChanged(bool modified);

 private:
  bool startLoad(const QString& title, std::function<Workspace(const JobContext&)> work,
                 std::function<void(Workspace&)> done);
  void addRecent(const QString& path);
  void rebuildRecentMenu();
  void showError(const QString& title, const QString& message);
  QString lastFolder(const char* key) const;
  void rememberFolder(const char* key, const QString& path);
  // A rig file, another tool's calibration file or a ROS pair (core/calib/interop.h);
  // what was read by an assumption is shown in the status bar.
  Rig loadRig(const QStringList& paths);
  void applyRig(const QStringList& paths);
  void applyLandmarks(const QString& path);
  void applyObservations(const QString& path);
  void applyFloorParams(const QString& path);
  // The session a save would write, as its JSON text ("" when it cannot be made).
  std::string snapshot() const;
  void setModified(bool on);

  SessionHost* host_;
  std::string saved_;  // snapshot() when opened or last saved
  bool modified_ = false;
  QString current_path_;
  QMenu* recent_menu_ = nullptr;
};

}  // namespace fslab::ui
