#include "ui/views/ruler_tool.h"

#include <cmath>

#include <QAction>
#include <QMenu>

#include "ui/views/scene_view_3d.h"

namespace fslab::ui {

RulerTool::RulerTool(const AppContext& ctx) : QObject(ctx.scene), ctx_(ctx) {
  connect(ctx.scene, &SceneView3D::pointPicked, this, &RulerTool::pick);
}

void RulerTool::pick(const Eigen::Vector3d& p) {
  if (!start_) {
    start_ = p;
    ctx_.scene->setRuler(std::make_pair(p, p));
    ctx_.showStatus(tr("Ruler from (%1, %2, %3) m: Ctrl+click the other end")
                        .arg(p.x(), 0, 'f', 3).arg(p.y(), 0, 'f', 3).arg(p.z(), 0, 'f', 3), 10000);
    return;
  }
  const Eigen::Vector3d a = *start_;
  start_.reset();
  ctx_.scene->setRuler(std::make_pair(a, p));
  const Eigen::Vector3d d = p - a;
  text_ = tr("%1 m, horizontal %2 m, height difference %3 mm")
              .arg(d.norm(), 0, 'f', 3)
              .arg(std::hypot(d.x(), d.z()), 0, 'f', 3)
              .arg(1000.0 * d.y(), 0, 'f', 1);
  ctx_.showStatus(tr("Ruler: %1").arg(text_), 30000);
}

void RulerTool::addToolsEntries(QMenu* tools) {
  QAction* ruler = tools->addAction(tr("3D &ruler: Ctrl+click two points in the 3D view"));
  ruler->setEnabled(false);
  tools->addAction(tr("Clear the ruler"), this, &RulerTool::clear)->setShortcut(QKeySequence(Qt::Key_Escape));
}

void RulerTool::clear() {
  start_.reset();
  text_.clear();
  ctx_.scene->setRuler(std::nullopt);
}

}  // namespace fslab::ui
