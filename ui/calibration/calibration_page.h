// The calibration page (issue 7, "In the app"): choose the left and right image sets, the
// board and the model; detect the board in every image and see each view's corners, the
// coverage of the image circle (every view's board outline) and, after the solve, the
// per-view rms in the table (outlier views dropped and flagged, stereo outlier pairs
// flagged), the residuals, each camera's rms beside its single-camera fit's, the projection
// uncertainty (figures in the summary, the image tinted by sigma beside the coverage) and
// the cross-validation; follow the solve's stages with Cancel; save the rig and the report
// `fslab-cli calibrate` writes.
//
// Detection and the solve run on a JobController worker (ui/calibration/calibration_jobs.h), so the
// window never blocks. Errors (an unreadable image, no board anywhere, degenerate views)
// are shown in the page's message line with the file and the problem.
#pragma once

#include <memory>
#include <optional>

#include <QMetaType>
#include <QString>
#include <QStringList>
#include <QWidget>

#include "core/io/rig.h"
#include "ui/calibration/calibration_jobs.h"

class QCheckBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTimer;

namespace fslab::ui {

class CalibrationSettings;
class CalibrationViewTable;
class ImageView;
class JobController;

class CalibrationPage : public QWidget {
  Q_OBJECT

 public:
  explicit CalibrationPage(QWidget* parent = nullptr);
  ~CalibrationPage() override;

  // The image sets (left[i] and right[i] are one view; right may be empty for one
  // camera). Clears any detection and result.
  void setImages(const QStringList& left, const QStringList& right);
  QStringList leftImages() const { return left_; }
  QStringList rightImages() const { return right_; }

  CalibrationSettings* settings() const { return settings_; }

  // Start the board detection / the solve on the worker; false (with a message) when a
  // job is running or the input is missing or invalid.
  bool detect();
  bool calibrate();
  // Writes the rig (atomic) and, unless `report_path` is empty, the report; emits
  // rigSaved. False (with a message) on failure or without a result.
  bool save(const QString& rig_path, const QString& report_path);
  bool busy() const;

  // The last detection and solve; nullptr when there is none (a cancelled or failed solve
  // leaves none).
  const CalibrationDetection* detection() const { return detection_.get(); }
  const CalibrationSolve* solve() const { return solve_ ? &*solve_ : nullptr; }

  // Shows view `index` (a table row) in the image views.
  void showView(int index);
  int currentView() const { return current_view_; }

  // For tests and the main window.
  CalibrationViewTable* viewTable() const { return table_; }
  ImageView* imageView(int camera) const { return camera ? right_view_ : left_view_; }
  JobController* jobController() const { return jobs_; }
  QString statusText() const;   // the job's stage and progress
  QString messageText() const;  // the last error, empty when the last action succeeded
  QString summaryText() const;  // the result: each camera's model and rms
  // The result's warnings (amber, one per line; empty when none or hidden).
  QString warningsText() const;
  QString uncertaintyLegend() const;  // the sigma colour scale shown, empty when none
  // Shows the view images tinted by the projection uncertainty (after a solve).
  void setUncertaintyShown(bool shown);

 public slots:
  void chooseLeftImages();   // file dialogs
  void chooseRightImages();
  void saveAs();             // rig file dialog; the report next to it (NAME-report.json)
  void cancel();

 signals:
  void calibrated(const fslab::Rig& rig);
  void rigSaved(const QString& path);

 private:
  void clearResults();
  void showError(const QString& text);
  void updateControls();
  void updateOverlays();
  void updateLegend();
  // The uncertainty to tint camera `camera`'s view with; nullptr when not shown.
  const ProjectionUncertainty* shownUncertainty(int camera) const;

  QStringList left_, right_;
  std::shared_ptr<const CalibrationDetection> detection_;
  std::optional<CalibrationSolve> solve_;
  std::shared_ptr<CalibrationStatus> solve_status_;
  int current_view_ = -1;

  CalibrationSettings* settings_;
  CalibrationViewTable* table_;
  ImageView* left_view_;
  ImageView* right_view_;
  JobController* jobs_;
  QTimer* status_timer_;
  QLabel* images_label_;
  QLabel* status_;
  QLabel* message_;
  QLabel* summary_;
  QLabel* warnings_;  // CalibResult::warnings, in amber
  QLabel* legend_;
  QProgressBar* progress_;
  QPushButton* detect_button_;
  QPushButton* calibrate_button_;
  QPushButton* cancel_button_;
  QPushButton* save_button_;
  QCheckBox* coverage_;
  QCheckBox* residuals_;
  QCheckBox* uncertainty_;
};

}  // namespace fslab::ui

Q_DECLARE_METATYPE(fslab::Rig)
