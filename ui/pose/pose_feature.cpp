#include "ui/pose/pose_feature.h"

#include <QAction>
#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>

#include "ui/pose/landmark_panel.h"
#include "core/tasks/workspace.h"
#include "ui/views/image_view.h"
#include "ui/views/overlays.h"
#include "ui/views/scene_view_3d.h"
#include "ui/views/stereo_view.h"

namespace fslab::ui {
namespace {

const QColor kObservedColor(255, 220, 40);
const QColor kPredictedColor(80, 255, 120);

}  // namespace

PoseFeature::PoseFeature(const AppContext& ctx) : QObject(ctx.window), ctx_(ctx), panel_(new LandmarkPanel(ctx.stereo)) {
  QDockWidget* dock = ctx.addDock(panel_, tr("Landmarks"), "landmarksDock", Qt::LeftDockWidgetArea);
  // A tab beside the floor parameters: the table gets the column's whole height.
  if (QDockWidget* params = ctx.window->findChild<QDockWidget*>("floorParamsDock")) {
    ctx.window->tabifyDockWidget(params, dock);
    params->raise();
  }
  connect(panel_, &LandmarkPanel::observationsChanged, this, [this]() {
    ctx_.workspace->observations.cameras = panel_->observations();
    showOverlays();
  });
  connect(panel_, &LandmarkPanel::landmarksEdited, this, [this]() {
    ctx_.workspace->landmarks = panel_->landmarks();
    emit landmarksEdited();
    ctx_.scene->setLandmarks(ctx_.workspace->landmarks);
    showOverlays();
  });
  connect(panel_, &LandmarkPanel::rigSolved, this, [this]() { emit rigSolved(panel_->rig()); });
  connect(panel_, &LandmarkPanel::poseFailed, this, [this](const QString& message) {
    ctx_.showStatus(tr("Pose solve failed: %1").arg(message), 10000);
  });
}

void PoseFeature::addMenuEntries(QMenu* pose) {
  pose->addAction(panel_->undoAction());
  pose->addAction(panel_->redoAction());
  pose->addSeparator();
  pose->addAction(panel_->solveAction());
  track_action_ = pose->addAction(tr("&Track the pose on every frame"));
  track_action_->setCheckable(true);
  track_action_->setToolTip(tr("Refine the poses from the landmarks found in each live or recorded frame, "
                               "starting from the last frame's (needs landmarks with markers)"));
  connect(track_action_, &QAction::toggled, this, [this](bool on) {
    emit trackingToggled(on);
    if (on && ctx_.workspace->landmarks.landmarks.empty())
      ctx_.showStatus(tr("Pose tracking: open landmarks first"), 8000);
  });
}

void PoseFeature::setTracking(bool on) { track_action_->setChecked(on); }
bool PoseFeature::tracking() const { return track_action_ && track_action_->isChecked(); }

void PoseFeature::showOverlays() {
  const Workspace& ws = *ctx_.workspace;
  for (const char* name : {"left", "right"}) {
    ImageView* view = ctx_.stereo->view(name);
    const RigCamera* cam = ws.rig.find(name);
    if (!cam) {
      view->setImageCircle({});
      view->clearMarkers("predictions");
      view->clearMarkers("observations");
      continue;
    }
    view->setImageCircle(imageCircle(cam->model));
    std::vector<ImageMarker> predicted = predictionMarkers(*cam, ws.landmarks, kPredictedColor);
    auto obs = ws.observations.cameras.find(name);
    if (obs != ws.observations.cameras.end() && !obs->second.empty()) {
      // The observation carries the label; an unlabelled cross shows the prediction.
      for (ImageMarker& m : predicted) m.label.clear();
      view->setMarkers("observations", observationMarkers(obs->second, kObservedColor));
    } else {
      view->clearMarkers("observations");
    }
    view->setMarkers("predictions", std::move(predicted));
  }
  ctx_.stereo->setTitles(tr("left"), tr("right"));
}

}  // namespace fslab::ui
