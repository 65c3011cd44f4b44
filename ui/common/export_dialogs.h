// The save dialogs of the File menu's exports and screenshots: the path asked for in the
// last export folder, and the write run with its outcome in the status bar.
#pragma once

#include <functional>

#include <QString>

class QMainWindow;
class QWidget;

namespace fslab::ui {

// Asks for a path (the last export folder first, QSettings "export/folder"); "" when the
// user cancels.
QString askExportPath(QWidget* parent, const QString& title, const QString& name, const QString& filter);
// Runs `write`: "Saved PATH" in the window's status bar, or the error there (and in a
// message box when `interactive`).
void runExport(QMainWindow* window, bool interactive, const QString& title, const QString& path,
               const std::function<void()>& write);

}  // namespace fslab::ui
