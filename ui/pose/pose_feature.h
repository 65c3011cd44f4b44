// The rig's pose in the window: the landmarks dock (picks, the pose solve), the Pose menu
// (undo, redo, solve, tracking on every frame) and the overlays of the stereo view (each
// camera's image circle, the landmarks' predictions and observations).
#pragma once

#include <QObject>

#include "core/io/rig.h"
#include "ui/app_context.h"

class QAction;
class QMenu;

namespace fslab::ui {

class LandmarkPanel;

class PoseFeature : public QObject {
  Q_OBJECT

 public:
  // Adds the dock to ctx.window (tabbed with the floor parameters when they are there).
  explicit PoseFeature(const AppContext& ctx);

  LandmarkPanel* panel() const { return panel_; }
  // The Pose menu's entries.
  void addMenuEntries(QMenu* menu);
  // Pose → Track the pose on every frame.
  void setTracking(bool on);
  bool tracking() const;
  // The overlays of ctx.workspace's rig, landmarks and observations in the stereo view.
  void showOverlays();

 signals:
  // The user edited the landmarks (ctx.workspace->landmarks holds them).
  void landmarksEdited();
  void rigSolved(const fslab::Rig& rig);
  void trackingToggled(bool on);

 private:
  AppContext ctx_;
  LandmarkPanel* panel_;
  QAction* track_action_ = nullptr;
};

}  // namespace fslab::ui
