#include "ui/session/frame_bar.h"

#include <algorithm>

#include <QLabel>
#include <QSignalBlocker>
#include <QSpinBox>

namespace fslab::ui {

FrameBar::FrameBar(QWidget* parent) : QToolBar(tr("Recording"), parent), spin_(new QSpinBox) {
  setObjectName("recordingToolBar");
  addWidget(new QLabel(tr(" Frame ")));
  spin_->setToolTip(tr("The recording's frame shown (frames.csv index); PgUp/PgDown step"));
  addWidget(spin_);
  hide();
  connect(spin_, qOverload<int>(&QSpinBox::valueChanged), this, &FrameBar::frameChosen);
}

void FrameBar::showRecording(bool recording, long frames, long frame) {
  setVisible(recording);
  if (!recording) return;
  const QSignalBlocker block(spin_);
  spin_->setRange(0, int(std::max<long>(0, frames - 1)));
  spin_->setValue(int(frame));
}

}  // namespace fslab::ui
