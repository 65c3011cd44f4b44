// The window's job in its status bar: the title while it runs, a progress bar and a
// Cancel button once it has taken longer than a moment (F3D's habit), and how it ended
// (done, cancelled, failed: the message, and a message box when interactive), each message
// through the window's message log.
#pragma once

#include <QObject>

class QProgressBar;
class QStatusBar;
class QTimer;
class QToolButton;
class QWidget;

namespace fslab::ui {

class JobController;
class MessageLog;

class JobStatus : public QObject {
  Q_OBJECT

 public:
  // Adds the progress bar and the Cancel button to `bar` as permanent widgets; messages
  // go through `log` (which shows them in `bar`); `*interactive` is read when a job fails
  // (message boxes parented to `parent`).
  JobStatus(JobController* jobs, QStatusBar* bar, MessageLog* log, const bool* interactive, QWidget* parent);

 private:
  JobController* jobs_;
  MessageLog* log_;
  QProgressBar* progress_bar_;
  QToolButton* cancel_button_;
  QTimer* delay_;
};

}  // namespace fslab::ui
