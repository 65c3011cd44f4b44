#include "ui/calibration/calibration_feature.h"

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QMainWindow>
#include <QMenu>

#include "core/io/image_io.h"
#include "core/tasks/workspace.h"
#include "ui/calibration/calibration_page.h"

namespace fslab::ui {

CalibrationFeature::CalibrationFeature(const AppContext& ctx) : QObject(ctx.window), ctx_(ctx) {}

void CalibrationFeature::addToolsEntries(QMenu* tools) {
  QAction* calib = tools->addAction(tr("&Calibration…"), this, [this]() {
    page();
    window_->show();
    window_->raise();
    window_->activateWindow();
  });
  calib->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+C")));
  calib->setStatusTip(tr("Calibrate the cameras from views of a checkerboard or ChArUco board"));
  use_calibrated_action_ = tools->addAction(tr("&Use the calibrated rig"), this, [this]() {
    if (calibrated_rig_) emit useRig(*calibrated_rig_);
  });
  use_calibrated_action_->setEnabled(false);
  use_calibrated_action_->setStatusTip(tr("Replace the rig by the last calibration (world = left camera: solve the pose next)"));
  QAction* capture = tools->addAction(tr("Capture a calibration &view"), this, [this]() { captureView(); });
  capture->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+V")));
  capture->setStatusTip(tr("Save the pair shown (live cameras) as a calibration view and add it to the calibration page"));
}

CalibrationPage* CalibrationFeature::page() {
  if (!page_) {
    page_ = new CalibrationPage;
    auto* window = new QMainWindow(ctx_.window);
    window->setWindowTitle(tr("Calibration — fslab"));
    window->setCentralWidget(page_);
    window->resize(1300, 800);
    window_ = window;
    connect(page_, &CalibrationPage::calibrated, this, [this](const Rig& rig) {
      calibrated_rig_ = rig;
      use_calibrated_action_->setEnabled(true);
      ctx_.showStatus(tr("Calibration done: Tools → Use the calibrated rig to measure with it"), 10000);
    });
    connect(page_, &CalibrationPage::rigSaved, this,
            [this](const QString& path) { ctx_.showStatus(tr("Saved the calibrated rig %1").arg(path), 10000); });
  }
  return page_;
}

bool CalibrationFeature::captureView() {
  const Workspace& ws = *ctx_.workspace;
  if (ws.left.empty() || ws.right.empty()) {
    ctx_.showStatus(tr("Capture a calibration view: no stereo pair is shown (open live cameras first)"), 10000);
    return false;
  }
  if (capture_folder_.isEmpty()) {
    const QString stamp = QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
    capture_folder_ = QDir(QDir::tempPath()).filePath("fslab-calibration-" + stamp);
  }
  if (!QDir().mkpath(capture_folder_)) {
    ctx_.showStatus(tr("Capture a calibration view: cannot create %1").arg(capture_folder_), 10000);
    return false;
  }
  const QString n = QString("%1").arg(captured_views_, 3, 10, QChar('0'));
  const QString left = QDir(capture_folder_).filePath("left-" + n + ".png");
  const QString right = QDir(capture_folder_).filePath("right-" + n + ".png");
  try {
    // A mixed source's fields are saved at the full frame's size, as they are shown: the
    // rig describes its cameras at that size (calibrate_ros_test: fields calibrate as
    // full images do).
    writePngAtomic(left.toStdString(), fullFrameView(ws, true));
    writePngAtomic(right.toStdString(), fullFrameView(ws, false));
  } catch (const std::exception& e) {
    ctx_.showStatus(tr("Capture a calibration view: %1").arg(QString::fromStdString(e.what())), 10000);
    return false;
  }
  ++captured_views_;
  CalibrationPage* p = page();
  p->setImages(p->leftImages() << left, p->rightImages() << right);
  ctx_.showStatus(tr("Calibration view %1 saved in %2").arg(captured_views_).arg(capture_folder_), 6000);
  return true;
}

}  // namespace fslab::ui
