#include "ui/session/frame_bar.h"

#include <algorithm>

#include <QLabel>
#include <QSignalBlocker>
#include <QSpinBox>

#include "ui/common/warnings_label.h"

namespace fslab::ui {

FrameBar::FrameBar(QWidget* parent)
    : QToolBar(tr("Recording"), parent), spin_(new QSpinBox), warnings_(new QLabel) {
  setObjectName("recordingToolBar");
  addWidget(new QLabel(tr(" Frame ")));
  spin_->setToolTip(tr("The recording's frame shown (frames.csv index); PgUp/PgDown step"));
  addWidget(spin_);
  warnings_->setObjectName("recordingWarnings");
  warnings_->setStyleSheet(kWarningStyle);
  warnings_action_ = addWidget(warnings_);  // a toolbar shows a widget through its action
  warnings_action_->setVisible(false);
  hide();
  connect(spin_, qOverload<int>(&QSpinBox::valueChanged), this, &FrameBar::frameChosen);
}

void FrameBar::showRecording(bool recording, long frames, long frame, const std::vector<Warning>& warnings) {
  setVisible(recording);
  if (!recording) return;
  // The codes on the bar (whole messages would crowd it), each message in the tooltip.
  warnings_action_->setVisible(!warnings.empty());
  std::string ids;
  for (const Warning& w : warnings) ids += (ids.empty() ? "" : ", ") + w.code;
  warnings_->setText(QStringLiteral(" ⚠ ") + tr("%n warning(s): %1 ", "", static_cast<int>(warnings.size()))
                                                 .arg(QString::fromStdString(ids)));
  warnings_->setToolTip(warningsText(warnings));
  const QSignalBlocker block(spin_);
  spin_->setRange(0, int(std::max<long>(0, frames - 1)));
  spin_->setValue(int(frame));
}

}  // namespace fslab::ui
