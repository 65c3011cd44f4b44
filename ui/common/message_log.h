// The window's messages, kept: every status-bar message and every warning with its time,
// so that a message that vanished after seconds can be read back (View → Messages).
// MessageLog::showStatus and MessageLog::warning are the only ways a message reaches the
// status bar (AppContext, SessionHost, the job status and the export dialogs call them),
// so nothing shown bypasses the log. Qt's own status tips (a menu entry's hint while the
// mouse is on it) are hints, not messages, and are not kept.
#pragma once

#include <vector>

#include <QDateTime>
#include <QObject>
#include <QString>
#include <QWidget>

class QPlainTextEdit;
class QStatusBar;

namespace fslab::ui {

struct LogEntry {
  enum class Level { kInfo, kWarning };
  QDateTime time;
  Level level = Level::kInfo;
  QString text;
  // "18:42:07  Saved /tmp/a.csv" or "18:42:09  warning  Open rig: …"
  QString line() const;
};

class MessageLog : public QObject {
  Q_OBJECT

 public:
  // Messages go to `bar` (owned by the window, which outlives the log).
  MessageLog(QStatusBar* bar, QObject* parent);

  // Shows `text` in the status bar for `timeout_ms` (0: until the next message) and keeps
  // it. An empty text only clears the status bar.
  void showStatus(const QString& text, int timeout_ms);
  // Clears the status bar's message (the log keeps it).
  void clearStatus();
  // "title: text" in the status bar for 15 s, kept as a warning, and in a message box
  // parented to `box_parent` unless that is null (tests, --screenshot).
  void warning(const QString& title, const QString& text, QWidget* box_parent);

  const std::vector<LogEntry>& entries() const { return entries_; }
  // Every entry's line(), oldest first, one per line.
  QString text() const;
  void clear();

 signals:
  void added(const fslab::ui::LogEntry& entry);
  void cleared();

 private:
  void add(LogEntry::Level level, const QString& text);

  QStatusBar* bar_;
  std::vector<LogEntry> entries_;
};

// The log as a dock's content: the entries, selectable and copyable (read-only text),
// newest at the bottom, warnings in dark amber; "Copy all" and "Clear" below.
class MessageLogView : public QWidget {
  Q_OBJECT

 public:
  explicit MessageLogView(MessageLog* log, QWidget* parent = nullptr);
  QPlainTextEdit* textView() const { return text_; }

 private:
  void append(const LogEntry& entry);

  MessageLog* log_;
  QPlainTextEdit* text_;
};

}  // namespace fslab::ui
