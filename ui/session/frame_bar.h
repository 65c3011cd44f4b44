// The recording's toolbar: the frame shown (frames.csv index), stepped with the spin box
// or PgUp/PgDown; shown only while a recording is open.
#pragma once

#include <QToolBar>

class QSpinBox;

namespace fslab::ui {

class FrameBar : public QToolBar {
  Q_OBJECT

 public:
  explicit FrameBar(QWidget* parent = nullptr);

  // Shown with `frames` frames and `frame` selected when `recording`, hidden otherwise.
  // Emits nothing.
  void showRecording(bool recording, long frames, long frame);

 signals:
  void frameChosen(int frame);

 private:
  QSpinBox* spin_;
};

}  // namespace fslab::ui
