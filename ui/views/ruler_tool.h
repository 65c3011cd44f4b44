// The 3D ruler: the first Ctrl+click in the 3D view sets one end, the second the other,
// and the distance, its horizontal part and the height difference are read out in the
// status bar; the Tools menu's ruler entries (a hint, and Clear with Esc).
#pragma once

#include <optional>

#include <Eigen/Core>
#include <QObject>
#include <QString>

#include "ui/app_context.h"

class QMenu;

namespace fslab::ui {

class RulerTool : public QObject {
  Q_OBJECT

 public:
  explicit RulerTool(const AppContext& ctx);

  void addToolsEntries(QMenu* tools);
  // The last reading ("0.512 m, horizontal 0.500 m, height difference 35.0 mm"), "" when none.
  QString text() const { return text_; }
  // Removes the ruler from the scene and forgets its reading.
  void clear();

 private:
  void pick(const Eigen::Vector3d& p);

  AppContext ctx_;
  std::optional<Eigen::Vector3d> start_;
  QString text_;
};

}  // namespace fslab::ui
