// Landmark picking and the pose solve driven through the real widgets: the demo scene's
// rig is moved rigidly off its true pose, its observations cleared, landmarks picked by
// mouse clicks at their true pixels (snapping to the ArUco centre), and "Solve pose"
// must bring the left camera back to the renderer's true pose; undo removes a pick.
#include <QAction>
#include <QTest>
#include <QTableWidget>
#include <QUndoStack>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "ui/image_view.h"
#include "ui/landmark_panel.h"
#include "ui/main_window.h"
#include "ui/pose_controller.h"
#include "ui/stereo_view.h"
#include "ui/workspace.h"

namespace fslab::ui {
namespace {

constexpr int kTimeoutMs = 60000;
constexpr double kPi = 3.14159265358979323846;

// Moves every camera by the same rigid motion: rotation `angle_deg` about `axis` through
// the left camera's centre, then `shift`.
Rig movedRig(const Rig& rig, double angle_deg, const Eigen::Vector3d& axis,
             const Eigen::Vector3d& shift) {
  Rig moved = rig;
  const Eigen::Vector3d centre = rig.left().pose->position;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(angle_deg * kPi / 180, axis.normalized()));
  for (RigCamera& cam : moved.cameras) {
    if (!cam.pose) continue;
    cam.pose->position = centre + q * (cam.pose->position - centre) + shift;
    cam.pose->orientation = q * cam.pose->orientation;
  }
  return moved;
}

TEST(LandmarkPick, ClickedLandmarksSolveTheTruePoseAndUndoRemovesThePick) {
  Workspace truth = builtinSceneWorkspace("floor", nullptr);
  ASSERT_FALSE(truth.observations.cameras.empty());
  Workspace start = truth;
  start.rig = movedRig(truth.rig, 2.0, {1, 2, 0.5}, {0.03, -0.03, 0.025});  // 2 deg, ~5 cm
  start.observations.cameras.clear();

  MainWindow window;
  window.setSaveSettingsOnClose(false);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  window.setWorkspace(start);
  LandmarkPanel* panel = window.landmarkPanel();
  ASSERT_NE(panel, nullptr);
  ASSERT_TRUE(panel->observations().empty() ||
              (panel->observations().begin()->second.empty()));

  int picks = 0;
  for (const char* camera : {"left", "right"}) {
    ImageView* view = window.stereoView()->view(camera);
    const auto& observed = truth.observations.cameras.at(camera);
    ASSERT_GE(observed.size(), 8u) << camera;
    for (const auto& [id, pixel] : observed) {
      panel->selectLandmark(QString::fromStdString(id));
      ASSERT_EQ(panel->selectedLandmark().toStdString(), id);
      const QPoint at = view->widgetFromImage(QPointF(pixel.x(), pixel.y())).toPoint();
      QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, at);
      ++picks;
      const auto& now = panel->observations().at(camera);
      ASSERT_EQ(now.count(id), 1u) << camera << " " << id << ": " << panel->statusText().toStdString();
      // The marker's centre found near the click, within a pixel of the true one
      // (the click itself lands on a whole widget pixel).
      EXPECT_LT((now.at(id) - pixel).norm(), 1.0) << camera << " " << id;
      EXPECT_TRUE(panel->statusText().endsWith("marker")) << panel->statusText().toStdString();
    }
    EXPECT_EQ(window.workspace().observations.cameras.at(camera).size(), observed.size());
    EXPECT_EQ(view->markers("observations").size(), observed.size());
  }
  EXPECT_EQ(panel->undoStack()->count(), picks);

  panel->solveAction()->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(panel->poseController()->latest() != nullptr &&
                               !panel->poseController()->busy(),
                           kTimeoutMs);
  const Pose& solved = *window.workspace().rig.left().pose;
  const Pose& real = *truth.rig.left().pose;
  EXPECT_LT((solved.position - real.position).norm(), 0.005) << panel->statusText().toStdString();
  EXPECT_LT(solved.orientation.angularDistance(real.orientation) * 180 / kPi, 0.1);
  // The residual column is filled and residual lines are drawn, one per observation.
  EXPECT_FALSE(panel->table()->item(0, 6)->text().isEmpty());
  EXPECT_EQ(window.stereoView()->left()->outlines("residuals").size(),
            truth.observations.cameras.at("left").size());

  // Undo removes the last pick (the last right-camera landmark), redo restores it.
  const std::string last = truth.observations.cameras.at("right").rbegin()->first;
  panel->undoAction()->trigger();
  EXPECT_EQ(panel->observations().at("right").count(last), 0u);
  EXPECT_EQ(window.workspace().observations.cameras.at("right").count(last), 0u);
  EXPECT_EQ(window.stereoView()->right()->markers("observations").size(),
            truth.observations.cameras.at("right").size() - 1);
  panel->redoAction()->trigger();
  EXPECT_EQ(panel->observations().at("right").count(last), 1u);

  // With no row selected a click snaps to the landmark predicted nearest (the solved
  // pose predicts well now).
  panel->undoAction()->trigger();
  panel->selectLandmark(QString());
  ASSERT_TRUE(panel->selectedLandmark().isEmpty());
  const Eigen::Vector2d true_px = truth.observations.cameras.at("right").at(last);
  ImageView* right = window.stereoView()->right();
  QTest::mouseClick(right, Qt::LeftButton, Qt::NoModifier,
                    right->widgetFromImage(QPointF(true_px.x() + 3, true_px.y() - 3)).toPoint());
  ASSERT_EQ(panel->observations().at("right").count(last), 1u) << panel->statusText().toStdString();
  EXPECT_LT((panel->observations().at("right").at(last) - true_px).norm(), 1.0);
}

TEST(LandmarkPick, TooFewPicksShowTheSolverMessage) {
  Workspace start = builtinSceneWorkspace("floor", nullptr);
  start.observations.cameras.clear();
  MainWindow window;
  window.setSaveSettingsOnClose(false);
  window.setWorkspace(start);
  LandmarkPanel* panel = window.landmarkPanel();
  const Rig before = window.workspace().rig;
  panel->setObservation("left", QString::fromStdString(start.landmarks.landmarks.at(0).id),
                        Eigen::Vector2d(100, 100));
  panel->solveAction()->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(!panel->poseController()->busy() &&
                               panel->statusText().startsWith("Pose:"),
                           kTimeoutMs);
  EXPECT_EQ(panel->poseController()->latest(), nullptr);
  EXPECT_EQ(window.workspace().rig.left().pose->position, before.left().pose->position);
}

// Typing a landmark's position moves its prediction to where the rig sees that point;
// text that is no number is refused; added and removed landmarks reach the window.
TEST(LandmarkPick, EditedPositionsMovePredictionsAndRowsComeAndGo) {
  Workspace start = builtinSceneWorkspace("floor", nullptr);
  MainWindow window;
  window.setSaveSettingsOnClose(false);
  window.setInteractive(false);
  window.setWorkspace(start);
  LandmarkPanel* panel = window.landmarkPanel();
  QTableWidget* table = panel->table();
  const std::string id = start.landmarks.landmarks.at(2).id;
  const Eigen::Vector3d moved = start.landmarks.landmarks.at(2).position + Eigen::Vector3d(0.2, -0.1, 0.05);
  for (int k = 0; k < 3; ++k) table->item(2, 1 + k)->setText(QString::number(moved[k], 'f', 3));
  EXPECT_TRUE(window.workspace().landmarks.find(id)->position.isApprox(moved, 1e-9));
  // The prediction drawn in the left image is the new point's projection.
  const RigCamera& left = window.workspace().rig.left();
  Eigen::Vector2d pixel;
  ASSERT_TRUE(left.model.project(left.pose->camFromWorld(moved), &pixel));
  bool found = false;
  for (const ImageMarker& m : window.stereoView()->left()->markers("predictions")) {
    if ((Eigen::Vector2d(m.pixel.x(), m.pixel.y()) - pixel).norm() < 1e-6) found = true;
  }
  EXPECT_TRUE(found);

  table->item(2, 1)->setText("twelve");
  EXPECT_TRUE(window.workspace().landmarks.find(id)->position.isApprox(moved, 1e-9));
  EXPECT_TRUE(panel->statusText().contains("not a coordinate"));
  EXPECT_EQ(table->item(2, 1)->text(), QString::number(moved.x(), 'f', 3));

  const size_t n = start.landmarks.landmarks.size();
  const QString added = panel->addLandmark();
  EXPECT_EQ(window.workspace().landmarks.landmarks.size(), n + 1);
  EXPECT_EQ(panel->selectedLandmark(), added);
  ASSERT_EQ(window.workspace().observations.cameras.at("left").count(id), 1u);
  EXPECT_TRUE(panel->removeLandmark(QString::fromStdString(id)));
  EXPECT_EQ(window.workspace().landmarks.find(id), nullptr);
  EXPECT_EQ(window.workspace().observations.cameras.at("left").count(id), 0u);
  EXPECT_FALSE(panel->removeLandmark("no-such-landmark"));
}

}  // namespace
}  // namespace fslab::ui
