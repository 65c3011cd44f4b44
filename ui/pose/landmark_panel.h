// The "Landmarks" dock: the workspace's landmarks in a table (id, X, Y, Z, observed in
// left / right, residual, outlier) where positions can be typed and landmarks added or
// removed, picking of their pixels in the fisheye images, and the rig pose solve from
// them (the floor-plane rectification paper, section II), jointly (the rig's left-right
// relation kept, the default) or each camera on its own.
//
// After a solve, a second table gives each camera's fit (docs/quality.md, "Pose"):
// inliers of its observations, rms over the inliers and over all, and how far the
// landmarks would move (independent: moved) the camera relative to the reference. A
// rejected solve (a camera with too few inliers or too high an rms) is shown in red, its
// numbers kept in the tables, and the rig is not changed; warnings are shown in amber.
//
// A click in a camera's image assigns a landmark: the selected row's landmark if its
// predicted pixel (from the current rig pose) is within snap radius of the click or no
// prediction is, else the landmark whose prediction is nearest. When that landmark has a
// marker, the marker is looked for near the prediction (near the click when there is no
// prediction) and its centre is stored instead of the clicked pixel. Picks go through a
// QUndoStack.
//
// Residuals are predicted - observed (pose_estimator.h); they are drawn as lines from
// the observation, scaled by kResidualScale so that pixel-sized errors are visible.
#pragma once

#include <memory>
#include <optional>

#include <Eigen/Core>
#include <QString>
#include <QWidget>

#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/pose/pose_estimator.h"
#include "core/tasks/workspace.h"

class QAction;
class QCheckBox;
class QLabel;
class QTableWidget;
class QUndoStack;

namespace fslab::ui {

class PoseController;
class StereoView;

class LandmarkPanel : public QWidget {
  Q_OBJECT

 public:
  static constexpr double kSnapRadiusPx = 25.0;
  static constexpr double kResidualScale = 10.0;

  // Draws its "residuals" outlines into `views`' image views.
  explicit LandmarkPanel(StereoView* views, QWidget* parent = nullptr);
  ~LandmarkPanel() override;

  // Takes the landmarks, rig, images and observations; clears the undo history and
  // residuals.
  void setWorkspace(const Workspace& workspace);
  // A new rig pose (after a solve elsewhere, or ours); keeps the picks.
  void setRig(const Rig& rig);

  const ObservationSet& observations() const { return observations_; }
  // The landmarks as edited here (positions typed in the X/Y/Z cells, added, removed).
  const Landmarks& landmarks() const { return landmarks_; }
  // A landmark "P<n>" at the origin, selected for typing its position; its id.
  QString addLandmark();
  // Removes the landmark and its picks; false for an unknown id.
  bool removeLandmark(const QString& id);
  const Rig& rig() const { return rig_; }
  QTableWidget* table() const { return table_; }
  // One row per camera of the last solve: camera, inliers, rms over inliers, rms over
  // all, relation change.
  QTableWidget* fitsTable() const { return fits_; }
  // Checked: solve jointly (PoseOptions::joint).
  QCheckBox* jointCheckBox() const { return joint_; }
  QUndoStack* undoStack() const { return undo_; }
  PoseController* poseController() const { return pose_; }
  QAction* solveAction() const { return solve_action_; }
  QAction* undoAction() const { return undo_action_; }
  QAction* redoAction() const { return redo_action_; }
  QString statusText() const;
  // The last solve's warnings, one a line; empty when none.
  QString warningText() const;

  // The id a click assigns (the selected row); empty when none.
  QString selectedLandmark() const;
  void selectLandmark(const QString& id);

  // Sets (pixel) or removes (nullopt) one observation without undo; emits
  // observationsChanged(). Used by the undo commands.
  void setObservation(const QString& camera, const QString& id,
                      const std::optional<Eigen::Vector2d>& pixel);

 public slots:
  // A click at `pixel` (image coordinates) in `camera`'s image; see the file comment.
  void pick(const QString& camera, const QPointF& pixel);
  // Starts refineRigPose (joint unless the box is unticked) on a worker.
  void solvePose();

 signals:
  void observationsChanged();
  // landmarks() changed (edited, added, removed).
  void landmarksEdited();
  // A solve succeeded; rig() holds the solved rig.
  void rigSolved();
  // A solve failed or was rejected; rig() is unchanged.
  void poseFailed(const QString& message);

 private:
  void fillTable();
  void fillFits(bool rejected);
  void showResiduals();
  void onSolved();
  void onRejected(const QString& message);
  cv::Mat grayImage(const QString& camera) const;

  StereoView* views_;
  QTableWidget* table_;
  QTableWidget* fits_;
  QCheckBox* joint_;
  QLabel* status_;
  QLabel* warnings_;
  QUndoStack* undo_;
  PoseController* pose_;
  QAction* solve_action_;
  QAction* undo_action_;
  QAction* redo_action_;

  Landmarks landmarks_;
  Rig rig_;
  ObservationSet observations_;
  cv::Mat left_, right_;
  PoseOptions solved_options_;                // of the last solve started
  std::shared_ptr<const PoseResult> result_;  // residuals of the last solve shown (also a
                                              // rejected one)
};

}  // namespace fslab::ui
