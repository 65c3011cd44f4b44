// Calibration in the window: the Tools menu's calibration entries, the calibration page
// in its own window (created on first use), the views captured from the shown pair and
// the last calibrated rig, offered to measure with.
#pragma once

#include <optional>

#include <QObject>
#include <QString>

#include "core/io/rig.h"
#include "ui/app_context.h"

class QAction;
class QMenu;

namespace fslab::ui {

class CalibrationPage;

class CalibrationFeature : public QObject {
  Q_OBJECT

 public:
  explicit CalibrationFeature(const AppContext& ctx);

  // The Tools menu's calibration entries.
  void addToolsEntries(QMenu* tools);
  // The calibration page (created on first use, in its own window).
  CalibrationPage* page();
  // Saves the pair shown (a live frame, typically) as the next calibration view in the
  // capture folder (left-NNN.png, right-NNN.png) and adds it to the calibration page's
  // images. False, with a message, when no pair is shown or it cannot be written.
  bool captureView();
  QString captureFolder() const { return capture_folder_; }

 signals:
  // Tools → Use the calibrated rig.
  void useRig(const fslab::Rig& rig);

 private:
  AppContext ctx_;
  QWidget* window_ = nullptr;
  CalibrationPage* page_ = nullptr;
  std::optional<Rig> calibrated_rig_;
  QString capture_folder_;
  int captured_views_ = 0;
  QAction* use_calibrated_action_ = nullptr;
};

}  // namespace fslab::ui
