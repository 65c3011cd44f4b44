// The message log (ui/common/message_log.h): each message and warning kept with its time
// and level, shown in the status bar, listed in the Messages dock (selectable, copied,
// cleared on demand); in the real window every way a message reaches the status bar (a
// feature's status, a job's outcome, an export's failure, a file that cannot be opened)
// goes through the log, so every status-bar message seen is in it.
#include "ui/common/message_log.h"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QDockWidget>
#include <QFile>
#include <QMainWindow>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <gtest/gtest.h>

#include "tests/ui/gui_window.h"
#include "ui/session/session_manager.h"

namespace fslab::ui {
namespace {

namespace fs = std::filesystem;
using testing::kTimeoutMs;

QPushButton* button(QWidget* w, const QString& text) {
  for (QPushButton* b : w->findChildren<QPushButton*>())
    if (b->text() == text) return b;
  return nullptr;
}

TEST(MessageLog, KeepsEachMessageWithItsTimeAndLevel) {
  QMainWindow window;
  MessageLog log(window.statusBar(), &window);
  MessageLogView view(&log);
  const QDateTime before = QDateTime::currentDateTime();
  log.showStatus("Saved /tmp/a.csv", 4000);
  EXPECT_EQ(window.statusBar()->currentMessage(), "Saved /tmp/a.csv");
  log.warning("Open rig", "rig.json: cameras[0].model: unknown", nullptr);  // no box: not interactive
  EXPECT_EQ(window.statusBar()->currentMessage(), "Open rig: rig.json: cameras[0].model: unknown");
  log.showStatus("", 0);  // only clears the bar
  EXPECT_TRUE(window.statusBar()->currentMessage().isEmpty());
  log.clearStatus();

  ASSERT_EQ(log.entries().size(), 2u);
  EXPECT_EQ(log.entries()[0].level, LogEntry::Level::kInfo);
  EXPECT_EQ(log.entries()[1].level, LogEntry::Level::kWarning);
  EXPECT_LE(before.secsTo(log.entries()[0].time), 1);
  EXPECT_GE(before.msecsTo(log.entries()[0].time), 0);
  const QString t = log.entries()[1].time.toString("HH:mm:ss");
  EXPECT_EQ(log.entries()[1].line(), t + "  warning  Open rig: rig.json: cameras[0].model: unknown");
  EXPECT_EQ(log.text(), log.entries()[0].line() + "\n" + log.entries()[1].line());

  // The dock's view: the same lines, read-only but selectable; Copy all, Clear.
  EXPECT_EQ(view.textView()->toPlainText(), log.text());
  EXPECT_TRUE(view.textView()->isReadOnly());
  EXPECT_TRUE(view.textView()->textInteractionFlags() & Qt::TextSelectableByMouse);
  view.textView()->selectAll();
  EXPECT_EQ(view.textView()->textCursor().selectedText().replace(QChar::ParagraphSeparator, '\n'), log.text());
  QApplication::clipboard()->clear();
  button(&view, "Copy all")->click();
  EXPECT_EQ(QApplication::clipboard()->text(), log.text());
  button(&view, "Clear")->click();
  EXPECT_TRUE(log.entries().empty());
  EXPECT_TRUE(view.textView()->toPlainText().isEmpty());
  log.showStatus("after", 0);
  EXPECT_EQ(view.textView()->toPlainText(), log.entries()[0].line());
  // A view made later lists what came before it.
  MessageLogView late(&log);
  EXPECT_EQ(late.textView()->toPlainText(), log.text());
}

TEST(MessageLog, EveryStatusBarMessageOfTheWindowIsKept) {
  auto w = testing::newWindow();
  QStringList shown;
  QObject::connect(w->statusBar(), &QStatusBar::messageChanged, [&](const QString& m) {
    if (!m.isEmpty()) shown << m;
  });
  // A feature's status (nothing to measure), a job's progress and outcome, a file that is
  // not one fslab opens, an export that cannot be written.
  EXPECT_FALSE(w->measureObjects());
  QSignalSpy loaded(w.get(), &MainWindow::workspaceChanged);
  w->openDemoScene();
  ASSERT_TRUE(loaded.wait(kTimeoutMs));
  testing::settle(w.get());
  QTemporaryDir dir;
  const QString junk = dir.filePath("notes.txt");
  QFile(junk).open(QIODevice::WriteOnly);
  w->sessions()->openFiles({junk});
  w->sessions()->saveSession(dir.filePath("missing/s.fslab.json"));

  QStringList kept;
  for (const LogEntry& e : w->messages()->entries()) kept << e.text;
  ASSERT_GE(shown.size(), 5) << shown.join(" | ").toStdString();
  for (const QString& m : shown) EXPECT_TRUE(kept.contains(m)) << m.toStdString();
  EXPECT_TRUE(kept.contains("Measure objects: open a frame and its rig first"));
  EXPECT_TRUE(kept.contains("Rendering the built-in scene \"floor\": done"));
  int warnings = 0;
  for (const LogEntry& e : w->messages()->entries()) warnings += e.level == LogEntry::Level::kWarning;
  EXPECT_EQ(warnings, 2);  // the unknown file, the session that could not be saved

  // The log is a tab behind the heights; View → Messages (Ctrl+M) brings it to the front.
  auto* dock = w->findChild<QDockWidget*>("messagesDock");
  ASSERT_NE(dock, nullptr);
  auto* text = dock->findChild<QPlainTextEdit*>();
  ASSERT_NE(text, nullptr);
  EXPECT_EQ(text->toPlainText(), w->messages()->text());
  EXPECT_TRUE(text->visibleRegion().isEmpty());
  QAction* show = nullptr;
  for (QAction* a : w->findChildren<QAction*>())
    if (a->text() == "&Messages") show = a;
  ASSERT_NE(show, nullptr);
  EXPECT_EQ(show->shortcut(), QKeySequence("Ctrl+M"));
  show->trigger();
  QTest::qWait(50);
  EXPECT_FALSE(text->visibleRegion().isEmpty());
  const fs::path out = fs::path(FSLAB_BINARY_DIR) / "test-output" / "ui";
  fs::create_directories(out);
  w->grab().save(QString::fromStdString((out / "messages-dock.png").string()));
}

}  // namespace
}  // namespace fslab::ui
