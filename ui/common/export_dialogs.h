// The save dialogs of the File menu's exports and screenshots: the path asked for in the
// last export folder, and the write run with its outcome in the status bar.
#pragma once

#include <functional>

#include <QString>

class QWidget;

namespace fslab::ui {

class MessageLog;

// Asks for a path (the last export folder first, QSettings "export/folder"); "" when the
// user cancels.
QString askExportPath(QWidget* parent, const QString& title, const QString& name, const QString& filter);
// Runs `write`: "Saved PATH" through the window's message log, or the error there as a
// warning (and in a message box parented to `box_parent` unless that is null).
void runExport(MessageLog* log, QWidget* box_parent, const QString& title, const QString& path,
               const std::function<void()>& write);

}  // namespace fslab::ui
