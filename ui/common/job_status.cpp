#include "ui/common/job_status.h"

#include <QProgressBar>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>

#include "ui/common/job_controller.h"
#include "ui/common/message_log.h"

namespace fslab::ui {
namespace {

// F3D's habit: a progress bar only for work that takes longer than a moment.
constexpr int kProgressDelayMs = 300;

}  // namespace

JobStatus::JobStatus(JobController* jobs, QStatusBar* bar, MessageLog* log, const bool* interactive, QWidget* parent)
    : QObject(parent),
      jobs_(jobs),
      log_(log),
      progress_bar_(new QProgressBar),
      cancel_button_(new QToolButton),
      delay_(new QTimer(this)) {
  progress_bar_->setRange(0, 1000);
  progress_bar_->setMaximumWidth(240);
  progress_bar_->setTextVisible(false);
  cancel_button_->setText(tr("Cancel"));
  bar->addPermanentWidget(progress_bar_);
  bar->addPermanentWidget(cancel_button_);
  progress_bar_->hide();
  cancel_button_->hide();
  delay_->setSingleShot(true);
  delay_->setInterval(kProgressDelayMs);

  connect(cancel_button_, &QToolButton::clicked, jobs_, &JobController::cancel);
  connect(delay_, &QTimer::timeout, this, [this]() {
    if (!jobs_->busy()) return;
    progress_bar_->show();
    cancel_button_->show();
  });
  connect(jobs_, &JobController::started, this, [this](const QString& title) {
    log_->showStatus(title + "…", 0);
    progress_bar_->setValue(0);
    delay_->start();
  });
  connect(jobs_, &JobController::progress, this, [this](double f) { progress_bar_->setValue(int(f * 1000)); });
  connect(jobs_, &JobController::finished, this, [this]() {
    delay_->stop();
    progress_bar_->hide();
    cancel_button_->hide();
  });
  connect(jobs_, &JobController::succeeded, this,
          [this](const QString& title) { log_->showStatus(title + tr(": done"), 4000); });
  connect(jobs_, &JobController::cancelled, this,
          [this](const QString& title) { log_->showStatus(title + tr(": cancelled"), 4000); });
  connect(jobs_, &JobController::failed, this, [this, interactive, parent](const QString& title, const QString& msg) {
    log_->warning(title + tr(" failed"), msg, *interactive ? parent : nullptr);
  });
}

}  // namespace fslab::ui
