#include "ui/pose/landmark_panel.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <QAction>
#include <QCheckBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>
#include <opencv2/imgproc.hpp>

#include "core/pose/marker_detector.h"
#include "core/pose/pose_checks.h"
#include "ui/views/image_view.h"
#include "ui/pose/pose_controller.h"
#include "ui/views/stereo_view.h"

namespace fslab::ui {
namespace {

enum Column { kId, kX, kY, kZ, kLeft, kRight, kResidual, kOutlier, kColumns };
enum FitColumn { kFitCamera, kFitInliers, kFitRmsInliers, kFitRmsAll, kFitRelation, kFitColumns };

const QColor kRejectedColor(255, 150, 150);
const QColor kWarningColor(255, 205, 120);

// One pick: the observation before and after; undo restores the one before.
class PickCommand : public QUndoCommand {
 public:
  PickCommand(LandmarkPanel* panel, QString camera, QString id,
              std::optional<Eigen::Vector2d> before, std::optional<Eigen::Vector2d> after)
      : panel_(panel), camera_(std::move(camera)), id_(std::move(id)), before_(before),
        after_(after) {
    setText(QObject::tr("pick %1 in %2").arg(id_, camera_));
  }
  void undo() override { panel_->setObservation(camera_, id_, before_); }
  void redo() override { panel_->setObservation(camera_, id_, after_); }

 private:
  LandmarkPanel* panel_;
  QString camera_, id_;
  std::optional<Eigen::Vector2d> before_, after_;
};

QTableWidgetItem* readOnlyItem(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

}  // namespace

LandmarkPanel::LandmarkPanel(StereoView* views, QWidget* parent)
    : QWidget(parent),
      views_(views),
      table_(new QTableWidget(0, kColumns)),
      fits_(new QTableWidget(0, kFitColumns)),
      joint_(new QCheckBox(tr("Keep the rig's left-right relation (joint)"))),
      status_(new QLabel),
      warnings_(new QLabel),
      undo_(new QUndoStack(this)),
      pose_(new PoseController(this)) {
  table_->setHorizontalHeaderLabels(
      {tr("id"), tr("X"), tr("Y"), tr("Z"), tr("left"), tr("right"), tr("residual px"), tr("outlier")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->verticalHeader()->setVisible(false);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  fits_->setHorizontalHeaderLabels(
      {tr("camera"), tr("inliers"), tr("rms inliers px"), tr("rms all px"), tr("relation change")});
  fits_->horizontalHeaderItem(kFitRmsAll)->setToolTip(tr("Over all the camera's observations, the outliers too: "
                                                         "above %1 px the solve is rejected")
                                                          .arg(PoseOptions().max_rms_px));
  fits_->horizontalHeaderItem(kFitRelation)->setToolTip(
      tr("How far the landmarks move this camera relative to the reference camera, against the rig's "
         "relation (joint: what solving it on its own would do)"));
  fits_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  fits_->verticalHeader()->setVisible(false);
  fits_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  fits_->setMaximumHeight(fits_->horizontalHeader()->sizeHint().height() + 3 * fits_->verticalHeader()->defaultSectionSize());
  joint_->setChecked(PoseOptions().joint);
  joint_->setToolTip(tr("Refine one pose for the rig and keep the left-right relation of its calibration "
                        "(heights hang on it). Untick to solve each camera on its own (independent mode)."));

  solve_action_ = new QAction(tr("&Solve pose"), this);
  solve_action_->setShortcut(QKeySequence(QStringLiteral("Ctrl+P")));
  connect(solve_action_, &QAction::triggered, this, &LandmarkPanel::solvePose);
  undo_action_ = undo_->createUndoAction(this, tr("&Undo pick"));
  undo_action_->setShortcut(QKeySequence(QStringLiteral("Ctrl+Z")));
  redo_action_ = undo_->createRedoAction(this, tr("&Redo pick"));
  redo_action_->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+Z")));

  connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    const int r = item->row(), c = item->column();
    if (c < kX || c > kZ || r < 0 || r >= int(landmarks_.landmarks.size())) return;
    bool ok = false;
    const double v = item->text().toDouble(&ok);
    if (!ok || !std::isfinite(v) || std::abs(v) > 1e4) {
      status_->setText(tr("%1: \"%2\" is not a coordinate in m").arg(QString::fromStdString(landmarks_.landmarks[r].id),
                                                                  item->text()));
      fillTable();
      return;
    }
    landmarks_.landmarks[r].position[c - kX] = v;
    status_->setText(tr("%1 moved to (%2, %3, %4) m")
                         .arg(QString::fromStdString(landmarks_.landmarks[r].id))
                         .arg(landmarks_.landmarks[r].position.x(), 0, 'f', 3)
                         .arg(landmarks_.landmarks[r].position.y(), 0, 'f', 3)
                         .arg(landmarks_.landmarks[r].position.z(), 0, 'f', 3));
    emit landmarksEdited();
  });
  auto* add_button = new QPushButton(tr("Add"));
  add_button->setToolTip(tr("A new landmark picked by hand (no marker); type its world position"));
  connect(add_button, &QPushButton::clicked, this, &LandmarkPanel::addLandmark);
  auto* remove_button = new QPushButton(tr("Remove"));
  remove_button->setToolTip(tr("Remove the selected landmark and its picks"));
  connect(remove_button, &QPushButton::clicked, this, [this]() { removeLandmark(selectedLandmark()); });
  auto* edit_row = new QHBoxLayout;
  edit_row->addWidget(add_button);
  edit_row->addWidget(remove_button);

  auto* solve_button = new QPushButton(tr("Solve pose"));
  connect(solve_button, &QPushButton::clicked, solve_action_, &QAction::trigger);
  status_->setWordWrap(true);
  warnings_->setWordWrap(true);
  warnings_->setStyleSheet(QStringLiteral("QLabel { background: %1; padding: 3px; }").arg(kWarningColor.name()));
  warnings_->hide();
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(table_);
  layout->addLayout(edit_row);
  layout->addWidget(joint_);
  layout->addWidget(solve_button);
  layout->addWidget(fits_);
  layout->addWidget(status_);
  layout->addWidget(warnings_);

  connect(pose_, &PoseController::solved, this, &LandmarkPanel::onSolved);
  connect(pose_, &PoseController::rejected, this, &LandmarkPanel::onRejected);
  connect(pose_, &PoseController::failed, this, [this](const QString& message) {
    status_->setText(tr("Pose: %1").arg(message));
    emit poseFailed(message);
  });
  connect(views_, &StereoView::pixelClicked, this, &LandmarkPanel::pick);
}

LandmarkPanel::~LandmarkPanel() = default;

QString LandmarkPanel::statusText() const { return status_->text(); }

QString LandmarkPanel::warningText() const { return warnings_->isHidden() ? QString() : warnings_->text(); }

void LandmarkPanel::setWorkspace(const Workspace& workspace) {
  landmarks_ = workspace.landmarks;
  rig_ = workspace.rig;
  observations_ = workspace.observations.cameras;
  left_ = fullFrameView(workspace, true);
  right_ = fullFrameView(workspace, false);
  result_.reset();
  undo_->clear();
  status_->clear();
  status_->setStyleSheet(QString());
  warnings_->hide();
  fillTable();
  fillFits(false);
  showResiduals();
}

void LandmarkPanel::setRig(const Rig& rig) { rig_ = rig; }

QString LandmarkPanel::selectedLandmark() const {
  const auto rows = table_->selectionModel()->selectedRows();
  if (rows.isEmpty()) return {};
  return table_->item(rows.front().row(), kId)->text();
}

void LandmarkPanel::selectLandmark(const QString& id) {
  for (int r = 0; r < table_->rowCount(); ++r) {
    if (table_->item(r, kId)->text() == id) {
      table_->selectRow(r);
      return;
    }
  }
  table_->clearSelection();
}

cv::Mat LandmarkPanel::grayImage(const QString& camera) const {
  const cv::Mat& image = camera == "left" ? left_ : right_;
  if (image.empty() || image.type() == CV_8UC1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

void LandmarkPanel::pick(const QString& camera, const QPointF& pixel) {
  const RigCamera* cam = rig_.find(camera.toStdString());
  if (!cam) return;
  const Eigen::Vector2d click(pixel.x(), pixel.y());
  QString id = selectedLandmark();

  // Predictions from the current pose: the selected landmark keeps the click when its
  // prediction is near (or nothing is); otherwise the nearest prediction wins.
  std::optional<Eigen::Vector3d> predicted_ray;
  if (cam->pose) {
    const Landmark* nearest = nullptr;
    double nearest_d = kSnapRadiusPx;
    Eigen::Vector3d nearest_ray = Eigen::Vector3d::Zero();
    bool selected_near = false;
    Eigen::Vector3d selected_ray = Eigen::Vector3d::Zero();
    for (const Landmark& l : landmarks_.landmarks) {
      const Eigen::Vector3d ray = cam->pose->camFromWorld(l.position);
      Eigen::Vector2d p;
      if (!cam->model.project(ray, &p)) continue;
      const double d = (p - click).norm();
      if (d > kSnapRadiusPx) continue;
      if (QString::fromStdString(l.id) == id) {
        selected_near = true;
        selected_ray = ray;
      }
      if (d <= nearest_d) {
        nearest_d = d;
        nearest = &l;
        nearest_ray = ray;
      }
    }
    if (selected_near) {
      predicted_ray = selected_ray;
    } else if (nearest) {
      id = QString::fromStdString(nearest->id);
      predicted_ray = nearest_ray;
    }
  }
  const Landmark* landmark = landmarks_.find(id.toStdString());
  if (!landmark) {
    status_->setText(tr("Select a landmark in the table, or click near a prediction."));
    return;
  }

  Eigen::Vector2d stored = click;
  QString how = tr("clicked");
  if (landmark->marker) {
    Eigen::Vector3d ray = Eigen::Vector3d::Zero();
    if (predicted_ray) {
      ray = *predicted_ray;
    } else if (!cam->model.unproject(click, &ray)) {
      ray = Eigen::Vector3d::Zero();
    }
    if (ray.squaredNorm() > 0) {
      MarkerDetectOptions opts;
      opts.search_radius_px = 2 * kSnapRadiusPx;
      try {
        const cv::Mat gray = grayImage(camera);
        if (!gray.empty()) {
          const auto found = detectMarkerNear(gray, cam->model, *landmark->marker, ray, opts);
          // The marker the user meant lies near the click.
          if (found && (*found - click).norm() <= kSnapRadiusPx) {
            stored = *found;
            how = tr("marker");
          }
        }
      } catch (const std::exception&) {
        // Unsupported marker: the click stands.
      }
    }
  }

  std::optional<Eigen::Vector2d> before;
  const auto cam_it = observations_.find(camera.toStdString());
  if (cam_it != observations_.end()) {
    const auto it = cam_it->second.find(landmark->id);
    if (it != cam_it->second.end()) before = it->second;
  }
  undo_->push(new PickCommand(this, camera, id, before, stored));
  status_->setText(tr("%1 in %2: (%3, %4) px, %5")
                       .arg(id, camera)
                       .arg(stored.x(), 0, 'f', 2)
                       .arg(stored.y(), 0, 'f', 2)
                       .arg(how));
}

void LandmarkPanel::setObservation(const QString& camera, const QString& id,
                                   const std::optional<Eigen::Vector2d>& pixel) {
  auto& obs = observations_[camera.toStdString()];
  if (pixel) {
    obs[id.toStdString()] = *pixel;
  } else {
    obs.erase(id.toStdString());
  }
  fillTable();
  emit observationsChanged();
}

QString LandmarkPanel::addLandmark() {
  int n = int(landmarks_.landmarks.size()) + 1;
  auto taken = [this](const std::string& id) { return landmarks_.find(id) != nullptr; };
  while (taken("P" + std::to_string(n))) ++n;
  Landmark l;
  l.id = "P" + std::to_string(n);
  landmarks_.landmarks.push_back(l);
  fillTable();
  selectLandmark(QString::fromStdString(l.id));
  emit landmarksEdited();
  return QString::fromStdString(l.id);
}

bool LandmarkPanel::removeLandmark(const QString& id) {
  auto& list = landmarks_.landmarks;
  const auto it = std::find_if(list.begin(), list.end(), [&](const Landmark& l) { return l.id == id.toStdString(); });
  if (it == list.end()) return false;
  list.erase(it);
  bool picks = false;
  for (auto& [camera, obs] : observations_) picks = obs.erase(id.toStdString()) > 0 || picks;
  undo_->clear();  // picks of a removed landmark cannot be undone into it
  fillTable();
  emit landmarksEdited();
  if (picks) emit observationsChanged();
  return true;
}

void LandmarkPanel::solvePose() {
  if (pose_->busy()) return;
  PoseOptions options;
  options.joint = joint_->isChecked();
  ObservationSet picked;
  for (const auto& [camera, obs] : observations_) {
    if (!obs.empty()) picked[camera] = obs;
  }
  status_->setText(tr("Solving pose…"));
  status_->setStyleSheet(QString());
  warnings_->hide();
  solved_options_ = options;
  pose_->solve(rig_, landmarks_, picked, options);
}

void LandmarkPanel::onSolved() {
  result_ = pose_->latest();
  rig_ = result_->rig;
  int outliers = 0;
  for (const LandmarkResidual& r : result_->residuals) outliers += r.outlier ? 1 : 0;
  status_->setText(tr("Pose solved (%1): rms %2 px over inliers, %3 px over all, %4 outliers%5")
                       .arg(result_->joint ? tr("joint") : tr("independent"))
                       .arg(result_->rms_px, 0, 'f', 3)
                       .arg(result_->rms_all_px, 0, 'f', 3)
                       .arg(outliers)
                       .arg(result_->converged ? QString() : tr(", not converged")));
  status_->setStyleSheet(QString());
  QStringList warnings;
  for (const PoseWarning& w : result_->warnings) warnings << QString::fromStdString(w.message);
  warnings_->setText(warnings.join('\n'));
  warnings_->setVisible(!warnings.isEmpty());
  fillTable();
  fillFits(false);
  showResiduals();
  emit rigSolved();
}

void LandmarkPanel::onRejected(const QString& message) {
  // Shown, never used: the rig keeps its poses.
  result_ = pose_->rejectedResult();
  status_->setText(tr("Pose rejected: %1").arg(message));
  status_->setStyleSheet(QStringLiteral("QLabel { background: %1; padding: 3px; }").arg(kRejectedColor.name()));
  warnings_->hide();
  fillTable();
  fillFits(true);
  showResiduals();
  emit poseFailed(message);
}

void LandmarkPanel::fillFits(bool rejected) {
  fits_->setRowCount(result_ ? static_cast<int>(result_->cameras.size()) : 0);
  for (int r = 0; r < fits_->rowCount(); ++r) {
    const CameraFit& f = result_->cameras[r];
    fits_->setItem(r, kFitCamera, readOnlyItem(QString::fromStdString(f.camera)));
    fits_->setItem(r, kFitInliers, readOnlyItem(tr("%1 / %2").arg(f.inliers).arg(f.observations)));
    fits_->setItem(r, kFitRmsInliers, readOnlyItem(QString::number(f.rms_px, 'f', 2)));
    fits_->setItem(r, kFitRmsAll, readOnlyItem(QString::number(f.rms_all_px, 'f', 2)));
    QString relation;
    bool warns = false;
    for (const RelationChange& c : result_->relation_changes) {
      if (c.camera != f.camera) continue;
      relation = tr("%1 mm, %2°%3")
                     .arg(c.translation_m * 1000.0, 0, 'f', 1)
                     .arg(c.rotation_deg, 0, 'f', 3)
                     .arg(c.applied ? QString() : tr(" if alone"));
      warns = relationWarns(c, solved_options_);
    }
    fits_->setItem(r, kFitRelation, readOnlyItem(relation));
    const bool bad = rejected && fitRejected(f, solved_options_);
    for (int c = 0; c < kFitColumns; ++c) {
      fits_->item(r, c)->setBackground(bad ? kRejectedColor : (c == kFitRelation && warns ? kWarningColor : QBrush()));
    }
  }
}

void LandmarkPanel::fillTable() {
  const QSignalBlocker block(table_);  // filling is not editing
  const QString selected = selectedLandmark();
  table_->setRowCount(static_cast<int>(landmarks_.landmarks.size()));
  auto observed = [this](const char* camera, const std::string& id) {
    const auto it = observations_.find(camera);
    return it != observations_.end() && it->second.count(id) > 0;
  };
  for (int r = 0; r < table_->rowCount(); ++r) {
    const Landmark& l = landmarks_.landmarks[r];
    table_->setItem(r, kId, readOnlyItem(QString::fromStdString(l.id)));
    for (int k = 0; k < 3; ++k) {
      // World positions are typed in (m): a hand-measured landmark, a corrected one.
      auto* item = new QTableWidgetItem(QString::number(l.position[k], 'f', 3));
      item->setToolTip(tr("World %1 in m (+Y up, floor Y = 0): double-click to edit").arg(QChar('X' + k)));
      table_->setItem(r, kX + k, item);
    }
    table_->setItem(r, kLeft, readOnlyItem(observed("left", l.id) ? tr("yes") : QString()));
    table_->setItem(r, kRight, readOnlyItem(observed("right", l.id) ? tr("yes") : QString()));
    // The worst residual of this landmark over the cameras of the last solve.
    double worst = -1;
    bool outlier = false;
    if (result_) {
      for (const LandmarkResidual& res : result_->residuals) {
        if (res.landmark_id != l.id || !res.projects) continue;
        worst = std::max(worst, res.norm_px);
        outlier = outlier || res.outlier;
      }
    }
    table_->setItem(r, kResidual, readOnlyItem(worst >= 0 ? QString::number(worst, 'f', 2) : QString()));
    table_->setItem(r, kOutlier, readOnlyItem(outlier ? tr("outlier") : QString()));
    for (int c = 0; c < kColumns; ++c) {
      table_->item(r, c)->setBackground(outlier ? kRejectedColor : QBrush());
    }
  }
  if (!selected.isEmpty()) selectLandmark(selected);
}

void LandmarkPanel::showResiduals() {
  for (const char* camera : {"left", "right"}) {
    std::vector<ImageOutline> lines;
    if (result_) {
      for (const LandmarkResidual& r : result_->residuals) {
        if (r.camera != camera || !r.projects) continue;
        ImageOutline line;
        const Eigen::Vector2d tip = r.observed + kResidualScale * r.residual;
        line.points << QPointF(r.observed.x(), r.observed.y()) << QPointF(tip.x(), tip.y());
        line.color = r.outlier ? Qt::red : Qt::green;
        lines.push_back(std::move(line));
      }
    }
    views_->view(camera)->setOutlines("residuals", std::move(lines));
  }
}

}  // namespace fslab::ui
