// What the window's features share (ui/main_window.h builds them): the window itself (the
// parent of dialogs), its message log (the status bar), the workspace on show, the central stereo view and
// the 3D scene, and the window's job controller (scene and session loading). The shell
// owns all of it and outlives the features; a feature keeps its own state, docks, menu
// entries and actions, and reaches another feature only through the shell's connections.
#pragma once

#include <QString>

class QDockWidget;
class QMainWindow;
class QWidget;

namespace fslab {
struct Workspace;  // core/tasks/workspace.h
}  // namespace fslab

namespace fslab::ui {

class JobController;
class MessageLog;
class SceneView3D;
class StereoView;

struct AppContext {
  QMainWindow* window = nullptr;
  StereoView* stereo = nullptr;
  SceneView3D* scene = nullptr;
  QDockWidget* scene_dock = nullptr;
  JobController* jobs = nullptr;
  Workspace* workspace = nullptr;  // what is shown; MainWindow::setWorkspace replaces it
  const bool* interactive = nullptr;  // errors also open a message box
  MessageLog* messages = nullptr;     // the status bar's messages, kept (ui/common/message_log.h)

  // A temporary message in the status bar, kept in the message log.
  void showStatus(const QString& text, int timeout_ms) const;
  void clearStatus() const;
  // "title: text" in the status bar and the log as a warning, and a message box titled
  // `title` when the window is interactive.
  void warn(const QString& title, const QString& text) const;
  // A dock named `name` (its objectName) holding `widget`, added to the window at `area`
  // (a Qt::DockWidgetArea).
  QDockWidget* addDock(QWidget* widget, const QString& title, const QString& name, int area) const;
};

}  // namespace fslab::ui
