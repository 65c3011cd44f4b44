#include "ui/app_context.h"

#include <QDockWidget>
#include <QMainWindow>

#include "ui/common/message_log.h"

namespace fslab::ui {

void AppContext::showStatus(const QString& text, int timeout_ms) const { messages->showStatus(text, timeout_ms); }

void AppContext::clearStatus() const { messages->clearStatus(); }

void AppContext::warn(const QString& title, const QString& text) const {
  messages->warning(title, text, *interactive ? window : nullptr);
}

QDockWidget* AppContext::addDock(QWidget* widget, const QString& title, const QString& name, int area) const {
  auto* dock = new QDockWidget(title);
  dock->setObjectName(name);
  dock->setWidget(widget);
  window->addDockWidget(Qt::DockWidgetArea(area), dock);
  return dock;
}

}  // namespace fslab::ui
