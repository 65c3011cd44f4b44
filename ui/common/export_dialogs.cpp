#include "ui/common/export_dialogs.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QMainWindow>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>

namespace fslab::ui {

QString askExportPath(QWidget* parent, const QString& title, const QString& name, const QString& filter) {
  QSettings settings;
  const QString dir = settings.value("export/folder").toString();
  const QString path = QFileDialog::getSaveFileName(parent, title, dir.isEmpty() ? name : dir + "/" + name, filter);
  if (!path.isEmpty()) settings.setValue("export/folder", QFileInfo(path).absolutePath());
  return path;
}

void runExport(QMainWindow* window, bool interactive, const QString& title, const QString& path,
               const std::function<void()>& write) {
  try {
    write();
    window->statusBar()->showMessage(QObject::tr("Saved %1").arg(path), 4000);
  } catch (const std::exception& e) {
    window->statusBar()->showMessage(title + ": " + QString::fromStdString(e.what()), 15000);
    if (interactive) QMessageBox::warning(window, title, QString::fromStdString(e.what()));
  }
}

}  // namespace fslab::ui
