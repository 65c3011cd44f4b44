#include "ui/app_context.h"

#include <QDockWidget>
#include <QMainWindow>
#include <QMessageBox>
#include <QStatusBar>

namespace fslab::ui {

void AppContext::showStatus(const QString& text, int timeout_ms) const {
  window->statusBar()->showMessage(text, timeout_ms);
}

void AppContext::clearStatus() const { window->statusBar()->clearMessage(); }

void AppContext::warn(const QString& title, const QString& text) const {
  if (*interactive) QMessageBox::warning(window, title, text);
}

QDockWidget* AppContext::addDock(QWidget* widget, const QString& title, const QString& name, int area) const {
  auto* dock = new QDockWidget(title);
  dock->setObjectName(name);
  dock->setWidget(widget);
  window->addDockWidget(Qt::DockWidgetArea(area), dock);
  return dock;
}

}  // namespace fslab::ui
