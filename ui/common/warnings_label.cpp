#include "ui/common/warnings_label.h"

#include <QStringList>

namespace fslab::ui {

QString warningsText(const std::vector<Warning>& warnings) {
  QStringList lines;
  for (const Warning& w : warnings)
    lines << QStringLiteral("⚠ %1: %2").arg(QString::fromStdString(w.code), QString::fromStdString(w.message));
  return lines.join('\n');
}

void showWarnings(QLabel* label, const std::vector<Warning>& warnings) {
  label->setText(warningsText(warnings));
  label->setStyleSheet(warnings.empty() ? QString() : QString(kWarningStyle));
  label->setVisible(!warnings.empty());
}

}  // namespace fslab::ui
