#include "ui/objects/objects_feature.h"

#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>
#include <QScrollArea>

#include "core/synth/scene.h"
#include "ui/objects/objects_controller.h"
#include "ui/objects/objects_panel.h"
#include "core/tasks/workspace.h"
#include "ui/common/job_controller.h"
#include "ui/views/scene_view_3d.h"

namespace fslab::ui {
namespace {

// The shown frame as the objects pipeline takes it: a pair, or a mixed source's fields.
FrameImages shownFrame(const Workspace& w) {
  if (w.fields) return FrameImages::mixedFields(w.left, w.right, w.title);
  return FrameImages::pair(w.left, w.right, w.title);
}

}  // namespace

ObjectsFeature::ObjectsFeature(const AppContext& ctx, std::function<void(Workspace)> show_workspace)
    : QObject(ctx.window),
      ctx_(ctx),
      show_workspace_(std::move(show_workspace)),
      controller_(new ObjectsController(ctx.window)),
      panel_(new ObjectsPanel) {
  connectObjects(controller_, panel_);
  dock_ = new QDockWidget(tr("Objects"));
  dock_->setObjectName("objectsDock");
  // The parameter form is taller than a bottom dock: it scrolls rather than growing the window.
  auto* scroll = new QScrollArea;
  scroll->setWidget(panel_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  dock_->setWidget(scroll);
  QMainWindow* w = ctx.window;
  w->addDockWidget(Qt::BottomDockWidgetArea, dock_);
  if (QDockWidget* heights = w->findChild<QDockWidget*>("heightsDock")) {
    w->tabifyDockWidget(heights, dock_);
    heights->raise();
  }
  connect(panel_, &ObjectsPanel::paramsChanged, this,
          [this](const ObjectsParams& p) { ctx_.workspace->objects_params = p; });
  connect(controller_, &ObjectsController::resultReady, this, [this](std::shared_ptr<const ObjectsComputation> c) {
    const bool first = ctx_.scene->shownObjects() == 0;
    ctx_.scene->setObjects(c->result.objects);
    if (first) ctx_.scene->resetCamera();  // frame the objects
    ctx_.showStatus(tr("Objects: %1 found").arg(c->result.objects.size()), 5000);
  });
  connect(panel_, &ObjectsPanel::objectSelected, this, [this](int id) {
    if (const auto& c = controller_->latest()) ctx_.scene->setObjects(c->result.objects, id);
  });
}

void ObjectsFeature::addMenuEntries(QMenu* menu) {
  menu->addAction(tr("Add the shown frame to the &background"), this, [this]() { addBackground(); });
  menu->addAction(tr("&Measure objects on the shown frame"), this, [this]() { measure(); });
  menu->addAction(tr("&Clear the background"), this, &ObjectsFeature::clearBackground);
}

int ObjectsFeature::addBackground() {
  const Workspace& ws = *ctx_.workspace;
  if (ws.left.empty() || ws.right.empty()) {
    ctx_.showStatus(tr("Objects background: no frame is shown"), 8000);
    return 0;
  }
  background_.push_back(shownFrame(ws));
  ctx_.showStatus(tr("Objects background: %1 frame(s) of the empty scene; now show the scene and "
                     "Objects → Measure").arg(background_.size()), 8000);
  return backgroundFrames();
}

bool ObjectsFeature::measure() {
  const Workspace& ws = *ctx_.workspace;
  if (ws.left.empty() || ws.right.empty() || ws.rig.cameras.empty()) {
    ctx_.showStatus(tr("Measure objects: open a frame and its rig first"), 8000);
    return false;
  }
  if (background_.empty()) {
    ctx_.showStatus(tr("Measure objects: add one or more frames of the empty scene to the background first "
                       "(Objects → Add the shown frame to the background)"), 10000);
    return false;
  }
  ObjectsInput input;
  input.rig = ws.rig;
  input.background = background_;
  input.frame = shownFrame(ws);
  input.swap_fields = ws.swap_fields;
  panel_->setTruths({});
  controller_->setInput(std::move(input));
  controller_->request(panel_->params());
  follow_frames_ = true;
  dock_->raise();
  return true;
}

void ObjectsFeature::clearBackground() {
  background_.clear();
  follow_frames_ = false;
  ctx_.showStatus(tr("Objects background cleared"), 5000);
}

void ObjectsFeature::openRoadDemo(bool keep_workspace) {
  if (ctx_.workspace->objects_params) panel_->setParams(*ctx_.workspace->objects_params);
  const bool started = loadObjectsDemo(ctx_.jobs, controller_, panel_->params(), [this, keep_workspace](const ObjectsDemo& demo) {
    panel_->setTruths(demo.truths);
    if (!keep_workspace) {
      Workspace w;
      w.title = "demo: road";
      w.left = demo.input.frame.left;
      w.right = demo.input.frame.right;
      w.rig = demo.input.rig;
      w.source.kind = SessionSource::Kind::kBuiltin;
      w.source.scene = "road";
      w.scene = std::make_shared<const Scene>(builtinScene("road"));
      w.objects_params = panel_->params();
      show_workspace_(std::move(w));
    }
    dock_->raise();
  });
  if (!started) ctx_.showStatus(tr("Busy: wait for \"%1\" or cancel it").arg(ctx_.jobs->currentTitle()), 8000);
}

void ObjectsFeature::showWorkspace() {
  follow_frames_ = false;  // the background is kept: the scene may come next
  ctx_.scene->setObjects({});
  if (ctx_.workspace->objects_params) panel_->setParams(*ctx_.workspace->objects_params);
}

void ObjectsFeature::showFrame() {
  if (follow_frames_ && controller_->hasInput()) {
    controller_->setFrame(shownFrame(*ctx_.workspace));
    controller_->request(panel_->params());
  }
}

}  // namespace fslab::ui
