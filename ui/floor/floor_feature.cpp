#include "ui/floor/floor_feature.h"

#include <QDockWidget>
#include <QLabel>
#include <QMainWindow>

#include "core/synth/scene.h"
#include "ui/common/warnings_label.h"
#include "ui/floor/floor_controller.h"
#include "ui/floor/floor_params_panel.h"
#include "ui/floor/floor_results_view.h"
#include "ui/floor/heights_panel.h"
#include "core/tasks/workspace.h"
#include "ui/views/image_view.h"
#include "ui/views/overlays.h"
#include "ui/views/scene_view_3d.h"
#include "ui/views/stereo_view.h"
#include "ui/views/target_area_view.h"

namespace fslab::ui {
namespace {

const QColor kTargetAreaColor(255, 60, 220);

}  // namespace

FloorFeature::FloorFeature(const AppContext& ctx)
    : QObject(ctx.window),
      ctx_(ctx),
      controller_(new FloorController(this)),
      params_panel_(new FloorParamsPanel),
      top_view_(new TargetAreaView),
      results_(new FloorResultsView),
      heights_(new HeightsPanel),
      label_(new QLabel) {
  QMainWindow* w = ctx.window;
  QDockWidget* params = ctx.addDock(params_panel_, tr("Floor parameters"), "floorParamsDock", Qt::LeftDockWidgetArea);
  // Under the 3D view: both show the floor, and the top view needs height to drag in.
  QDockWidget* top = ctx.addDock(top_view_, tr("Target area (top view)"), "targetAreaDock", Qt::RightDockWidgetArea);
  w->splitDockWidget(ctx.scene_dock, top, Qt::Vertical);
  QDockWidget* results =
      ctx.addDock(results_, tr("Rectified images and disparity"), "floorResultsDock", Qt::BottomDockWidgetArea);
  QDockWidget* heights = ctx.addDock(heights_, tr("Heights: map and profile"), "heightsDock", Qt::BottomDockWidgetArea);
  w->tabifyDockWidget(results, heights);
  heights->raise();
  w->resizeDocks({params}, {290}, Qt::Horizontal);
  w->resizeDocks({ctx.scene_dock, top}, {340, 260}, Qt::Vertical);
  w->resizeDocks({results}, {280}, Qt::Vertical);

  connect(params_panel_, &FloorParamsPanel::paramsChanged, controller_, &FloorController::request);
  connect(params_panel_, &FloorParamsPanel::paramsChanged, this,
          [this](const FloorParams& p) { top_view_->setTargetArea(p.target_area); });
  connect(params_panel_, &FloorParamsPanel::invalidParams, this, [this](const QString& message) {
    ctx_.clearStatus();
    label_->setText(tr("Invalid parameters: %1").arg(message));
  });
  // A drag step goes through the panel, so fields, check() and the request stay one path.
  connect(top_view_, &TargetAreaView::targetAreaChanged, params_panel_, &FloorParamsPanel::setTargetArea);
  connect(controller_, &FloorController::resultReady, this, &FloorFeature::showComputation);
  connect(controller_, &FloorController::failed, this, [this](const QString& message) {
    ctx_.clearStatus();
    label_->setText(tr("Floor heights failed: %1").arg(message));
  });
}

void FloorFeature::showError(const QString& message) { label_->setText(tr("Floor heights: %1").arg(message)); }

void FloorFeature::showComputation() {
  const auto& c = controller_->latest();
  if (!c) return;
  Workspace& ws = *ctx_.workspace;
  results_->showComputation(c);
  heights_->showComputation(c);
  ctx_.scene->setFloorHeights(c->result.grid ? *c->result.grid : HeightGrid{}, c->result.samples);
  ctx_.clearStatus();  // a temporary message would hide the floor line
  QString line = FloorController::statusLine(*c);
  if (c->tracked_rig) {
    // The poses this frame was measured with: shown everywhere, and saved with a session.
    ws.rig = *c->tracked_rig;
    ctx_.scene->setRig(ws.rig);
    top_view_->setRig(ws.rig);
    emit rigTracked();
    line += c->pose_error.empty() ? tr(" · pose tracked, rms %1 px").arg(c->pose_rms_px, 0, 'f', 2)
                                  : tr(" · pose kept: %1").arg(QString::fromStdString(c->pose_error));
  }
  label_->setText(line);
  // A frame with warnings: the line in amber, the warnings as its tooltip (and listed in
  // the heights panel).
  label_->setStyleSheet(c->warnings.empty() ? QString() : QString(kWarningStyle));
  label_->setToolTip(warningsText(c->warnings));
  const TargetArea& area = c->params.target_area;
  ctx_.scene->setTargetArea(area);
  for (const char* name : {"left", "right"}) {
    std::vector<ImageOutline> outlines;
    if (const RigCamera* cam = ws.rig.find(name)) {
      for (QPolygonF& piece : targetAreaOutline(*cam, area)) outlines.push_back({std::move(piece), kTargetAreaColor, false});
    }
    ctx_.stereo->view(name)->setOutlines("target_area", std::move(outlines));
  }
}

void FloorFeature::showWorkspace(const Landmarks& tracking) {
  const Workspace& ws = *ctx_.workspace;
  top_view_->setRig(ws.rig);
  top_view_->setTargetArea(ws.target_area);
  results_->clear();
  heights_->clear();
  if (const auto scene = ws.scene) {
    heights_->setTruth([scene](double x, double z) { return scene->heightAt(x, z); });
  } else {
    heights_->setTruth({});
  }
  ctx_.scene->clearFloorHeights();
  label_->clear();
  try {
    controller_->setTracking(tracking);
    controller_->setInput(ws.left, ws.right, ws.rig, ws.fields, ws.swap_fields);
    if (ws.floor_params) {
      params_panel_->setParams(*ws.floor_params);
      top_view_->setTargetArea(ws.floor_params->target_area);
      controller_->request(params_panel_->params());
    } else if (ws.target_area) {
      FloorParams params = params_panel_->params();
      params.target_area = *ws.target_area;
      params_panel_->setParams(params);
      controller_->request(params_panel_->params());
    }
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
  }
}

void FloorFeature::showRig() {
  const Workspace& ws = *ctx_.workspace;
  top_view_->setRig(ws.rig);
  try {
    controller_->setInput(ws.left, ws.right, ws.rig, ws.fields, ws.swap_fields);
    if (ws.target_area) controller_->request(params_panel_->params());
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
  }
}

void FloorFeature::showFrame(bool layout_changed) {
  const Workspace& ws = *ctx_.workspace;
  try {
    if (controller_->hasInput() && !layout_changed) {
      controller_->setImages(ws.left, ws.right);
    } else {
      controller_->setInput(ws.left, ws.right, ws.rig, ws.fields, ws.swap_fields);
    }
    requestAgain();
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
  }
}

void FloorFeature::applyParams(const FloorParams& params) {
  params_panel_->setParams(params);
  ctx_.workspace->target_area = params.target_area;
  top_view_->setTargetArea(params.target_area);
  controller_->request(params_panel_->params());
}

std::optional<FloorParams> FloorFeature::currentParams() const {
  if (!ctx_.workspace->target_area && !controller_->latest()) return std::nullopt;
  return params_panel_->params();
}

void FloorFeature::requestAgain() {
  if (currentParams()) controller_->request(params_panel_->params());
}

void FloorFeature::setTracking(const Landmarks& landmarks) { controller_->setTracking(landmarks); }

}  // namespace fslab::ui
