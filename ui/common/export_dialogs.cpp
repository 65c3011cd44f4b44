#include "ui/common/export_dialogs.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QSettings>

#include "ui/common/message_log.h"

namespace fslab::ui {

QString askExportPath(QWidget* parent, const QString& title, const QString& name, const QString& filter) {
  QSettings settings;
  const QString dir = settings.value("export/folder").toString();
  const QString path = QFileDialog::getSaveFileName(parent, title, dir.isEmpty() ? name : dir + "/" + name, filter);
  if (!path.isEmpty()) settings.setValue("export/folder", QFileInfo(path).absolutePath());
  return path;
}

void runExport(MessageLog* log, QWidget* box_parent, const QString& title, const QString& path,
               const std::function<void()>& write) {
  try {
    write();
    log->showStatus(QObject::tr("Saved %1").arg(path), 4000);
  } catch (const std::exception& e) {
    log->warning(title, QString::fromStdString(e.what()), box_parent);
  }
}

}  // namespace fslab::ui
