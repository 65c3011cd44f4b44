// Objects above the background in the window (Yamaguchi, "Three Dimensional Measurement
// Using Fisheye Stereo Vision"): the objects dock (parameters, table, status), the Objects
// menu, the background frames of the empty scene and the road demo; the objects found are
// drawn in the 3D scene.
//
// On the user's own frames, as `fslab-cli objects`: frames of the empty scene are added to
// the background, then the shown frame is measured, and with a live source or a recording
// every new frame after it (the background stays). A mixed source's fields are measured
// as the mixed frame they came from.
#pragma once

#include <vector>

#include <QObject>

#include "core/objects/objects_pipeline.h"
#include "ui/app_context.h"

class QDockWidget;
class QMenu;

namespace fslab {
struct Workspace;  // core/tasks/workspace.h
}  // namespace fslab

namespace fslab::ui {

class ObjectsController;
class ObjectsPanel;

class ObjectsFeature : public QObject {
  Q_OBJECT

 public:
  // Adds the dock to ctx.window (tabbed with the heights dock when there is one).
  // `show_workspace` shows the demo's workspace (MainWindow::setWorkspace).
  ObjectsFeature(const AppContext& ctx, std::function<void(Workspace)> show_workspace);

  ObjectsController* controller() const { return controller_; }
  ObjectsPanel* panel() const { return panel_; }
  // The Objects menu's entries.
  void addMenuEntries(QMenu* menu);

  int addBackground();  // the number of background frames now; 0 if none is shown
  bool measure();       // false (with a message) without a frame or a background
  void clearBackground();
  int backgroundFrames() const { return static_cast<int>(background_.size()); }
  // The road scene with its empty background: objects measured, cylindroids in 3D, the
  // table with the truth. `keep_workspace`: only (re)load the objects input for the road
  // workspace already shown (a reopened session).
  void openRoadDemo(bool keep_workspace);

  // A new workspace: the objects leave the scene, the parameters are the workspace's; the
  // background is kept (the scene may come next) but new frames are no longer measured.
  void showWorkspace();
  // A new frame of the workspace: measured when measure() asked for the frames to follow.
  void showFrame();

 private:
  AppContext ctx_;
  std::function<void(Workspace)> show_workspace_;
  ObjectsController* controller_;
  ObjectsPanel* panel_;
  QDockWidget* dock_;
  std::vector<FrameImages> background_;
  bool follow_frames_ = false;  // measure() on a live source or recording
};

}  // namespace fslab::ui
