// The recording's toolbar: the frame shown (frames.csv index), stepped with the spin box
// or PgUp/PgDown; shown only while a recording is open.
#pragma once

#include <vector>

#include <QToolBar>

#include "core/io/report.h"

class QAction;
class QLabel;
class QSpinBox;

namespace fslab::ui {

class FrameBar : public QToolBar {
  Q_OBJECT

 public:
  explicit FrameBar(QWidget* parent = nullptr);

  // Shown with `frames` frames and `frame` selected when `recording`, hidden otherwise;
  // the recording's own warnings (Workspace::source_warnings) in amber beside the frame,
  // each in the tooltip. Emits nothing.
  void showRecording(bool recording, long frames, long frame, const std::vector<Warning>& warnings = {});

 signals:
  void frameChosen(int frame);

 private:
  QSpinBox* spin_;
  QLabel* warnings_;
  QAction* warnings_action_ = nullptr;
};

}  // namespace fslab::ui
