#include "ui/common/message_log.h"

#include <QApplication>
#include <QClipboard>
#include <QHBoxLayout>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QStatusBar>
#include <QTextCharFormat>
#include <QVBoxLayout>

namespace fslab::ui {
namespace {

constexpr int kWarningTimeoutMs = 15000;
const QColor kWarningColor(150, 90, 0);  // the amber of warnings_label.h, dark enough to read on white

}  // namespace

QString LogEntry::line() const {
  return time.toString("HH:mm:ss") + (level == Level::kWarning ? "  warning  " : "  ") + text;
}

MessageLog::MessageLog(QStatusBar* bar, QObject* parent) : QObject(parent), bar_(bar) {}

void MessageLog::add(LogEntry::Level level, const QString& text) {
  entries_.push_back(LogEntry{QDateTime::currentDateTime(), level, text});
  emit added(entries_.back());
}

void MessageLog::showStatus(const QString& text, int timeout_ms) {
  if (text.isEmpty()) {
    bar_->clearMessage();
    return;
  }
  bar_->showMessage(text, timeout_ms);
  add(LogEntry::Level::kInfo, text);
}

void MessageLog::clearStatus() { bar_->clearMessage(); }

void MessageLog::warning(const QString& title, const QString& text, QWidget* box_parent) {
  const QString line = title.isEmpty() ? text : title + ": " + text;
  bar_->showMessage(line, kWarningTimeoutMs);
  add(LogEntry::Level::kWarning, line);
  if (box_parent) QMessageBox::warning(box_parent, title, text);
}

QString MessageLog::text() const {
  QStringList lines;
  for (const LogEntry& e : entries_) lines << e.line();
  return lines.join('\n');
}

void MessageLog::clear() {
  entries_.clear();
  emit cleared();
}

MessageLogView::MessageLogView(MessageLog* log, QWidget* parent)
    : QWidget(parent), log_(log), text_(new QPlainTextEdit) {
  text_->setReadOnly(true);
  text_->setTextInteractionFlags(Qt::TextSelectableByMouse | Qt::TextSelectableByKeyboard);
  text_->setLineWrapMode(QPlainTextEdit::NoWrap);
  text_->setPlaceholderText(tr("Status messages and warnings appear here with their time."));
  auto* copy = new QPushButton(tr("Copy all"));
  copy->setToolTip(tr("Copy every message to the clipboard (select lines and Ctrl+C for some)"));
  auto* clear = new QPushButton(tr("Clear"));
  clear->setToolTip(tr("Forget the messages so far"));
  auto* row = new QHBoxLayout;
  row->setContentsMargins(4, 0, 4, 2);
  row->addStretch(1);
  row->addWidget(copy);
  row->addWidget(clear);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  layout->addWidget(text_, 1);
  layout->addLayout(row);
  for (const LogEntry& e : log_->entries()) append(e);
  connect(log_, &MessageLog::added, this, &MessageLogView::append);
  connect(log_, &MessageLog::cleared, text_, &QPlainTextEdit::clear);
  connect(copy, &QPushButton::clicked, this, [this]() { QApplication::clipboard()->setText(log_->text()); });
  connect(clear, &QPushButton::clicked, log_, &MessageLog::clear);
}

void MessageLogView::append(const LogEntry& entry) {
  QTextCharFormat format;
  if (entry.level == LogEntry::Level::kWarning) format.setForeground(kWarningColor);
  QTextCursor cursor(text_->document());
  cursor.movePosition(QTextCursor::End);
  if (!text_->document()->isEmpty()) cursor.insertBlock();
  cursor.insertText(entry.line(), format);
  text_->verticalScrollBar()->setValue(text_->verticalScrollBar()->maximum());  // the newest in view
}

}  // namespace fslab::ui
