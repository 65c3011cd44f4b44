#include "ui/calibration/calibration_page.h"

#include <QCheckBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSplitter>
#include <QTimer>
#include <QVBoxLayout>

#include "core/io/image_io.h"
#include "core/util/error.h"
#include "ui/calibration/calibration_settings.h"
#include "ui/calibration/calibration_views.h"
#include "ui/views/colormap.h"
#include "ui/views/image_view.h"
#include "ui/common/job_controller.h"
#include "ui/common/warnings_label.h"
#include "ui/views/overlays.h"

namespace fslab::ui {
namespace fs = std::filesystem;
namespace {

const QString kImageFilter = QObject::tr("Images (*.png *.jpg *.jpeg *.tif *.tiff *.bmp *.pgm);;All files (*)");

std::vector<fs::path> toPaths(const QStringList& files) {
  std::vector<fs::path> paths;
  for (const QString& f : files) paths.emplace_back(f.toStdString());
  return paths;
}

// Each camera's model, its rms beside the single-camera fit's, the projection uncertainty
// and the cross-validation; the stereo rms and baseline; dropped views and stereo outliers.
QStringList summaryLines(const CalibResult& result, const Rig& rig) {
  QStringList lines;
  const bool stereo = result.T.has_value();
  for (size_t c = 0; c < result.cameras.size(); ++c) {
    const CameraCalibration& cam = result.cameras[c];
    const CameraModel& m = cam.model;
    lines << QObject::tr("%1 %2\n  fx %3 fy %4\n  cx %5 cy %6\n  rms %7 px, %8 views")
                 .arg(QString::fromStdString(rig.cameras[c].name))
                 .arg(QString::fromUtf8(modelTypeName(m.type).data(), int(modelTypeName(m.type).size())))
                 .arg(m.fx, 0, 'f', 2).arg(m.fy, 0, 'f', 2).arg(m.cx, 0, 'f', 2).arg(m.cy, 0, 'f', 2)
                 .arg(cam.rms_px, 0, 'f', 3).arg(cam.views_used);
    if (stereo) lines << QObject::tr("  single-camera fit: rms %1 px").arg(cam.single_rms_px, 0, 'f', 3);
    if (cam.uncertainty) {
      QStringList at;
      for (const auto& a : cam.uncertainty->at_angles) {
        at << QObject::tr("%1° %2").arg(a.theta_deg, 0, 'f', 0).arg(a.sigma_px, 0, 'f', 3);
      }
      lines << QObject::tr("  σ px: %1").arg(at.join(QStringLiteral(", ")));
    }
    if (cam.cross_validation) {
      lines << QObject::tr("  held-out rms %1 / %2 px")
                   .arg(cam.cross_validation->even_on_odd_rms_px, 0, 'f', 3)
                   .arg(cam.cross_validation->odd_on_even_rms_px, 0, 'f', 3);
    }
  }
  if (stereo) {
    lines << QObject::tr("stereo rms %1 px\n  baseline %2 m").arg(result.stereo_rms_px, 0, 'f', 3).arg(result.T->norm(), 0, 'f', 4);
  }
  auto names = [](const std::vector<std::string>& list) {
    QStringList out;
    for (const auto& n : list) out << QString::fromStdString(n);
    return out.join(QStringLiteral(", "));
  };
  if (!result.dropped_views.empty()) lines << QObject::tr("dropped outliers: %1").arg(names(result.dropped_views));
  if (!result.stereo_outliers.empty()) {
    lines << QObject::tr("stereo outliers (not used for R, T): %1").arg(names(result.stereo_outliers));
  }
  return lines;
}

QString foundText(const DetectionReport& report, int camera) {
  int found = 0;
  for (const auto& im : report.cameras[camera]) found += im.found;
  return QObject::tr("%1 %2/%3").arg(camera ? "right" : "left").arg(found).arg(report.cameras[camera].size());
}

}  // namespace

CalibrationPage::CalibrationPage(QWidget* parent)
    : QWidget(parent),
      solve_status_(std::make_shared<CalibrationStatus>()),
      settings_(new CalibrationSettings),
      table_(new CalibrationViewTable),
      left_view_(new ImageView),
      right_view_(new ImageView),
      jobs_(new JobController(this)),
      status_timer_(new QTimer(this)),
      images_label_(new QLabel),
      status_(new QLabel),
      message_(new QLabel),
      summary_(new QLabel),
      warnings_(new QLabel),
      legend_(new QLabel),
      progress_(new QProgressBar),
      detect_button_(new QPushButton(tr("Detect board"))),
      calibrate_button_(new QPushButton(tr("Calibrate"))),
      cancel_button_(new QPushButton(tr("Cancel"))),
      save_button_(new QPushButton(tr("Save rig…"))),
      coverage_(new QCheckBox(tr("Coverage: every view's board"))),
      residuals_(new QCheckBox(tr("Residuals ×%1").arg(kResidualScale))),
      uncertainty_(new QCheckBox(tr("Projection uncertainty σ"))) {
  qRegisterMetaType<fslab::Rig>();
  detect_button_->setObjectName(QStringLiteral("detect"));
  calibrate_button_->setObjectName(QStringLiteral("calibrate"));
  cancel_button_->setObjectName(QStringLiteral("cancel"));
  save_button_->setObjectName(QStringLiteral("save"));
  auto* left_button = new QPushButton(tr("Left images…"));
  auto* right_button = new QPushButton(tr("Right images…"));
  connect(left_button, &QPushButton::clicked, this, &CalibrationPage::chooseLeftImages);
  connect(right_button, &QPushButton::clicked, this, &CalibrationPage::chooseRightImages);
  auto* images_box = new QGroupBox(tr("Images"));
  auto* images_layout = new QVBoxLayout(images_box);
  auto* image_buttons = new QHBoxLayout;
  image_buttons->addWidget(left_button);
  image_buttons->addWidget(right_button);
  images_layout->addLayout(image_buttons);
  images_layout->addWidget(images_label_);
  images_label_->setWordWrap(true);

  auto* run_buttons = new QHBoxLayout;
  for (QPushButton* b : {detect_button_, calibrate_button_, cancel_button_}) run_buttons->addWidget(b);
  for (QLabel* l : {status_, message_, summary_}) {
    l->setWordWrap(true);
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  }
  message_->setStyleSheet(QStringLiteral("color: #b00000;"));
  summary_->setStyleSheet(QStringLiteral("font-family: monospace;"));

  auto* controls = new QWidget;
  auto* controls_layout = new QVBoxLayout(controls);
  controls_layout->addWidget(images_box);
  controls_layout->addWidget(settings_);
  controls_layout->addLayout(run_buttons);
  controls_layout->addWidget(progress_);
  controls_layout->addWidget(status_);
  controls_layout->addWidget(message_);
  controls_layout->addWidget(summary_);
  warnings_->setObjectName("calibrationWarnings");
  warnings_->setWordWrap(true);
  warnings_->hide();
  controls_layout->addWidget(warnings_);
  controls_layout->addStretch(1);
  controls_layout->addWidget(save_button_);
  controls->setFixedWidth(360);

  auto* views = new QWidget;
  auto* views_layout = new QVBoxLayout(views);
  views_layout->setContentsMargins(0, 0, 0, 0);
  auto* pair = new QHBoxLayout;
  pair->addWidget(left_view_);
  pair->addWidget(right_view_);
  auto* toggles = new QHBoxLayout;
  toggles->addWidget(coverage_);
  toggles->addWidget(uncertainty_);
  toggles->addWidget(legend_);
  toggles->addWidget(residuals_);
  toggles->addStretch(1);
  views_layout->addLayout(pair, 1);
  views_layout->addLayout(toggles);
  auto* splitter = new QSplitter(Qt::Vertical);
  splitter->addWidget(views);
  splitter->addWidget(table_);
  // Fisheye pairs side by side are wide and low: leave the table room for a dozen rows.
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 1);
  splitter->setSizes({550, 450});

  auto* layout = new QHBoxLayout(this);
  layout->addWidget(controls);
  layout->addWidget(splitter, 1);

  coverage_->setChecked(true);
  residuals_->setChecked(true);
  uncertainty_->setChecked(true);
  uncertainty_->setToolTip(tr("The image tinted by the 1σ (px) of projecting each pixel's direction with the "
                              "calibrated model, from the corners' noise: dark where the views pinned the model "
                              "down, saturated where no board was seen"));
  connect(uncertainty_, &QCheckBox::toggled, this, [this] { showView(current_view_); });
  connect(coverage_, &QCheckBox::toggled, this, &CalibrationPage::updateOverlays);
  connect(residuals_, &QCheckBox::toggled, this, &CalibrationPage::updateOverlays);
  connect(detect_button_, &QPushButton::clicked, this, &CalibrationPage::detect);
  connect(calibrate_button_, &QPushButton::clicked, this, &CalibrationPage::calibrate);
  connect(cancel_button_, &QPushButton::clicked, this, &CalibrationPage::cancel);
  connect(save_button_, &QPushButton::clicked, this, &CalibrationPage::saveAs);
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    if (table_->selectedView() >= 0) showView(table_->selectedView());
  });
  connect(settings_, &CalibrationSettings::boardChanged, this, [this] {
    if (detection_ && !busy()) clearResults();
  });

  // The solve's stage is read on a timer rather than signalled per iteration.
  status_timer_->setInterval(100);
  connect(status_timer_, &QTimer::timeout, this, [this] {
    const QString s = solve_status_->get();
    if (!s.isEmpty()) status_->setText(s);
  });
  connect(jobs_, &JobController::started, this, [this](const QString& title) {
    status_->setText(title + QStringLiteral("…"));
    message_->clear();
    progress_->setValue(0);
    updateControls();
  });
  connect(jobs_, &JobController::progress, this,
          [this](double f) { progress_->setValue(int(std::lround(1000 * f))); });
  connect(jobs_, &JobController::failed, this, [this](const QString& title, const QString& msg) {
    status_->setText(tr("%1 failed").arg(title));
    showError(msg);
  });
  connect(jobs_, &JobController::cancelled, this,
          [this](const QString& title) { status_->setText(tr("%1 cancelled").arg(title)); });
  connect(jobs_, &JobController::finished, this, [this] {
    status_timer_->stop();
    progress_->setRange(0, 1000);
    updateControls();
  });
  progress_->setRange(0, 1000);
  progress_->setTextVisible(false);
  setImages({}, {});
}

CalibrationPage::~CalibrationPage() = default;

void CalibrationPage::setImages(const QStringList& left, const QStringList& right) {
  left_ = left;
  right_ = right;
  images_label_->setText(left_.isEmpty() ? tr("No images chosen")
                                         : tr("%1 left, %2 right images (%3)")
                                               .arg(left_.size())
                                               .arg(right_.size())
                                               .arg(QFileInfo(left_.front()).absolutePath()));
  clearResults();
}

void CalibrationPage::chooseLeftImages() {
  const QStringList files = QFileDialog::getOpenFileNames(this, tr("Left camera images"), {}, kImageFilter);
  if (!files.isEmpty()) setImages(files, right_.size() == files.size() ? right_ : QStringList{});
}

void CalibrationPage::chooseRightImages() {
  const QStringList files = QFileDialog::getOpenFileNames(this, tr("Right camera images"), {}, kImageFilter);
  if (!files.isEmpty()) setImages(left_, files);
}

bool CalibrationPage::busy() const { return jobs_->busy(); }

bool CalibrationPage::detect() {
  if (busy()) return false;
  if (left_.isEmpty()) {
    showError(tr("Choose the left (or only) camera's images first."));
    return false;
  }
  QStringList left = left_, right = right_;
  std::sort(left.begin(), left.end());  // as the CLI sorts its globs: left[i] pairs right[i]
  std::sort(right.begin(), right.end());
  BoardSpec board;
  try {
    board = settings_->board();
  } catch (const InputError& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  clearResults();
  return jobs_->start<CalibrationDetection>(
      tr("Detecting the board"),
      [l = toPaths(left), r = toPaths(right), board](const JobContext& ctx) {
        return detectCalibration(l, r, board, ctx);
      },
      [this](CalibrationDetection& d) {
        detection_ = std::make_shared<const CalibrationDetection>(std::move(d));
        table_->setDetection(*detection_);
        QString found = foundText(detection_->report, 0);
        if (detection_->data.num_cameras == 2) found += QStringLiteral(", ") + foundText(detection_->report, 1);
        status_->setText(tr("Board found in %1 images").arg(found));
        for (int i = 0; i < int(detection_->data.views.size()); ++i) {
          if (!detection_->data.views[i].cameras[0].empty()) {
            table_->selectRow(i);
            break;
          }
        }
        showView(std::max(0, table_->selectedView()));
      });
}

bool CalibrationPage::calibrate() {
  if (busy()) return false;
  if (!detection_) {
    showError(tr("Detect the board first."));
    return false;
  }
  CalibOptions options = settings_->options();
  try {
    options.check();
  } catch (const InputError& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  solve_.reset();
  summary_->clear();
  showWarnings(warnings_, {});
  table_->setDetection(*detection_);
  updateOverlays();
  solve_status_->set({});
  const bool started = jobs_->start<CalibrationSolve>(
      tr("Calibrating"),
      [detection = detection_, options, status = solve_status_](const JobContext& ctx) {
        return solveCalibration(*detection, options, ctx, status.get());
      },
      [this](CalibrationSolve& s) {
        solve_ = std::move(s);
        table_->setResult(solve_->result);
        summary_->setText(summaryLines(solve_->result, solve_->rig).join(QLatin1Char('\n')));
        // As `fslab-cli calibrate` prints them ("calibrate: warning: ...").
        std::vector<Warning> warnings;
        for (const std::string& w : solve_->result.warnings) warnings.push_back({"calibration", w, std::nullopt});
        showWarnings(warnings_, warnings);
        showView(current_view_);
        status_->setText(tr("Calibrated"));
        updateOverlays();
        emit calibrated(solve_->rig);
      });
  if (started) {
    progress_->setRange(0, 0);  // the number of solver iterations is not known ahead
    status_timer_->start();
  }
  return started;
}

void CalibrationPage::cancel() { jobs_->cancel(); }

bool CalibrationPage::save(const QString& rig_path, const QString& report_path) {
  if (!solve_ || !detection_) {
    showError(tr("Nothing to save: calibrate first."));
    return false;
  }
  try {
    saveCalibration(*detection_, *solve_, rig_path.toStdString(), report_path.toStdString());
  } catch (const std::exception& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  message_->clear();
  status_->setText(report_path.isEmpty() ? tr("Saved %1").arg(rig_path)
                                         : tr("Saved %1 and %2").arg(rig_path, report_path));
  emit rigSaved(rig_path);
  return true;
}

void CalibrationPage::saveAs() {
  const QString rig = QFileDialog::getSaveFileName(this, tr("Save rig"), QStringLiteral("rig.json"),
                                                   tr("Rig (*.json)"));
  if (rig.isEmpty()) return;
  const QFileInfo info(rig);
  save(rig, info.dir().filePath(info.completeBaseName() + QStringLiteral("-report.json")));
}

void CalibrationPage::showView(int index) {
  current_view_ = index;
  right_view_->setVisible(!detection_ || detection_->data.num_cameras == 2);
  if (!detection_ || index < 0 || index >= int(detection_->data.views.size())) {
    left_view_->clearImage();
    right_view_->clearImage();
    updateOverlays();
    return;
  }
  for (int c = 0; c < detection_->data.num_cameras; ++c) {
    const auto& files = c ? detection_->right : detection_->left;
    try {
      const QImage grey = qimageFromMat(readGreyImage(files[index]));
      const ProjectionUncertainty* u = shownUncertainty(c);
      imageView(c)->setImage(u ? uncertaintyImage(grey, *u, uncertaintyScalePx(*u)) : grey);
    } catch (const std::exception& e) {
      imageView(c)->clearImage();
      showError(QString::fromStdString(e.what()));
    }
  }
  updateOverlays();
}

const ProjectionUncertainty* CalibrationPage::shownUncertainty(int camera) const {
  if (!uncertainty_->isChecked() || !solve_ || camera >= int(solve_->result.cameras.size())) return nullptr;
  const auto& u = solve_->result.cameras[camera].uncertainty;
  return u ? &*u : nullptr;
}

void CalibrationPage::setUncertaintyShown(bool shown) { uncertainty_->setChecked(shown); }

QString CalibrationPage::uncertaintyLegend() const { return legend_->isHidden() ? QString() : legend_->toolTip(); }

void CalibrationPage::updateLegend() {
  QStringList scales;
  for (int c = 0; c < 2; ++c) {
    if (const ProjectionUncertainty* u = shownUncertainty(c)) {
      scales << tr("%1 %2 px").arg(QString::fromStdString(solve_->rig.cameras[c].name)).arg(uncertaintyScalePx(*u), 0, 'f', 2);
    }
  }
  legend_->setVisible(!scales.isEmpty());
  if (scales.isEmpty()) return;
  // A colour bar from 0 to the scale's top (each camera's own).
  QImage bar(120, 12, QImage::Format_RGB32);
  for (int x = 0; x < bar.width(); ++x) {
    const QRgb c = colorFor(double(x) / (bar.width() - 1)).rgb();
    for (int y = 0; y < bar.height(); ++y) bar.setPixel(x, y, c);
  }
  legend_->setPixmap(QPixmap::fromImage(bar));
  legend_->setToolTip(tr("σ from 0 (dark) to %1 (bright) and more").arg(scales.join(QStringLiteral(", "))));
}

void CalibrationPage::updateOverlays() {
  updateLegend();
  for (int c = 0; c < 2; ++c) {
    ImageView* view = imageView(c);
    const bool have = detection_ && c < detection_->data.num_cameras;
    if (!have) {
      view->clearMarkers(QStringLiteral("view"));
      view->setOutlines(QStringLiteral("coverage"), {});
      view->setOutlines(QStringLiteral("residuals"), {});
      view->setImageCircle({});
      continue;
    }
    const CalibData& data = detection_->data;
    view->setMarkers(QStringLiteral("view"), cornerMarkers(data, current_view_, c));
    view->setOutlines(QStringLiteral("coverage"),
                      coverage_->isChecked() ? coverageOutlines(data, c) : std::vector<ImageOutline>{});
    view->setOutlines(QStringLiteral("residuals"), solve_ && residuals_->isChecked()
                                                       ? residualOutlines(data, solve_->result, current_view_, c)
                                                       : std::vector<ImageOutline>{});
    // After the solve the model's own field of view; before it the detected circle.
    if (solve_ && c < int(solve_->result.cameras.size())) {
      view->setImageCircle(imageCircle(solve_->result.cameras[c].model));
    } else if (detection_->report.circles[c]) {
      view->setImageCircle(circlePolygon(*detection_->report.circles[c]));
    } else {
      view->setImageCircle({});
    }
  }
}

void CalibrationPage::clearResults() {
  detection_.reset();
  solve_.reset();
  table_->setRowCount(0);
  summary_->clear();
  showWarnings(warnings_, {});
  showView(-1);
  updateControls();
}

void CalibrationPage::showError(const QString& text) {
  message_->setText(text);
  updateControls();
}

void CalibrationPage::updateControls() {
  const bool running = busy();
  detect_button_->setEnabled(!running && !left_.isEmpty());
  calibrate_button_->setEnabled(!running && detection_ != nullptr);
  cancel_button_->setEnabled(running);
  save_button_->setEnabled(!running && solve_.has_value());
  settings_->setEnabled(!running);
  progress_->setVisible(running);
}

QString CalibrationPage::statusText() const { return status_->text(); }
QString CalibrationPage::messageText() const { return message_->text(); }
QString CalibrationPage::summaryText() const { return summary_->text(); }
QString CalibrationPage::warningsText() const { return warnings_->isHidden() ? QString() : warnings_->text(); }

}  // namespace fslab::ui
