// Landmark picking and the pose solve driven through the real widgets: the demo scene's
// rig is moved rigidly off its true pose, its observations cleared, landmarks picked by
// mouse clicks at their true pixels (snapping to the ArUco centre), and "Solve pose"
// must bring the left camera back to the renderer's true pose, each camera's fit in the
// fits table; undo removes a pick. A rig whose left-right relation is off is rejected
// visibly, and solves (with a warning) when the cameras are solved independently.
#include <QAction>
#include <QCheckBox>
#include <QHeaderView>
#include <QTest>
#include <QTableWidget>
#include <QUndoStack>
#include <gtest/gtest.h>

#include <filesystem>

#include <Eigen/Geometry>

#include "ui/views/image_view.h"
#include "ui/pose/landmark_panel.h"
#include "ui/main_window.h"
#include "core/tasks/workspace.h"
#include "ui/pose/pose_controller.h"
#include "ui/views/stereo_view.h"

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
  // Each camera's fit: all its picks inliers, rms over all as over the inliers (the
  // marker centres are within 0.5 px of the truth), the relation checked.
  QTableWidget* fits = panel->fitsTable();
  ASSERT_EQ(fits->columnCount(), 5);
  const QStringList headers = {"camera", "inliers", "rms inliers px", "rms all px", "relation change"};
  for (int c = 0; c < 5; ++c) EXPECT_EQ(fits->horizontalHeaderItem(c)->text(), headers[c]);
  ASSERT_EQ(fits->rowCount(), 2);
  for (int r = 0; r < 2; ++r) {
    const std::string camera = fits->item(r, 0)->text().toStdString();
    const int n = static_cast<int>(truth.observations.cameras.at(camera).size());
    EXPECT_EQ(fits->item(r, 1)->text(), QString("%1 / %1").arg(n)) << camera;
    EXPECT_LT(fits->item(r, 3)->text().toDouble(), 0.6) << camera;
    EXPECT_EQ(fits->item(r, 2)->text(), fits->item(r, 3)->text()) << camera;
  }
  EXPECT_TRUE(fits->item(0, 4)->text().isEmpty());        // left: the reference
  EXPECT_TRUE(fits->item(1, 4)->text().endsWith("if alone"));  // joint: what alone would do
  EXPECT_TRUE(panel->statusText().startsWith("Pose solved (joint)")) << panel->statusText().toStdString();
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

// Each camera moved 5 cm and 3 degrees on its own (issue 12): the joint solve is
// rejected in red, naming the camera, the fits table shows why and the rig is kept;
// solved independently it is accepted, with the relation change as a warning in amber.
TEST(LandmarkPick, DriftedRigIsRejectedVisiblyAndSolvesIndependently) {
  const Workspace truth = builtinSceneWorkspace("floor", nullptr);
  Workspace start = truth;
  const Eigen::Vector3d axes[2] = {{1, 2, 0.5}, {-1, 0.3, 1}};
  const Eigen::Vector3d shifts[2] = {{0.03, -0.03, 0.03}, {-0.03, 0.02, 0.03}};
  for (int c = 0; c < 2; ++c) {
    Pose& pose = *start.rig.cameras[c].pose;
    pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(3 * kPi / 180, axes[c].normalized())) * pose.orientation;
    pose.position += shifts[c];
  }
  MainWindow window;
  window.setSaveSettingsOnClose(false);
  window.resize(1400, 900);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  window.setWorkspace(start);
  LandmarkPanel* panel = window.landmarkPanel();
  ASSERT_TRUE(panel->jointCheckBox()->isChecked());  // the default

  panel->solveAction()->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(!panel->poseController()->busy() && panel->statusText().startsWith("Pose rejected:"),
                           kTimeoutMs);
  EXPECT_TRUE(panel->statusText().contains("camera '")) << panel->statusText().toStdString();
  EXPECT_TRUE(panel->statusText().contains("recalibrate the rig")) << panel->statusText().toStdString();
  EXPECT_EQ(panel->poseController()->latest(), nullptr);
  ASSERT_NE(panel->poseController()->rejectedResult(), nullptr);
  EXPECT_EQ(window.workspace().rig.left().pose->position, start.rig.left().pose->position);
  // The rejected camera's row is red and says why: few inliers or a high rms over all.
  QTableWidget* fits = panel->fitsTable();
  ASSERT_EQ(fits->rowCount(), 2);
  int red = 0;
  for (int r = 0; r < 2; ++r) {
    if (fits->item(r, 0)->background().color() != QColor(255, 150, 150)) continue;
    ++red;
    const QStringList inliers = fits->item(r, 1)->text().split(" / ");
    EXPECT_TRUE(inliers[0].toInt() < 4 || fits->item(r, 3)->text().toDouble() > 3.0)
        << fits->item(r, 1)->text().toStdString() << " " << fits->item(r, 3)->text().toStdString();
  }
  EXPECT_GE(red, 1);
  EXPECT_TRUE(fits->item(1, 4)->text().endsWith("if alone"));
  const std::filesystem::path dir = std::filesystem::path(FSLAB_BINARY_DIR) / "test-output" / "landmark_pick";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(panel->grab().save(QString::fromStdString((dir / "rejected.png").string())));

  panel->jointCheckBox()->setChecked(false);
  panel->solveAction()->trigger();
  QTRY_VERIFY_WITH_TIMEOUT(!panel->poseController()->busy() && panel->poseController()->latest() != nullptr,
                           kTimeoutMs);
  EXPECT_TRUE(panel->statusText().startsWith("Pose solved (independent)")) << panel->statusText().toStdString();
  EXPECT_TRUE(panel->warningText().contains("moved 'right' relative to 'left'")) << panel->warningText().toStdString();
  EXPECT_LT((window.workspace().rig.right().pose->position - truth.rig.right().pose->position).norm(), 0.005);
  EXPECT_FALSE(fits->item(1, 4)->text().endsWith("if alone"));
  EXPECT_EQ(fits->item(1, 4)->background().color(), QColor(255, 205, 120));
  ASSERT_TRUE(panel->grab().save(QString::fromStdString((dir / "independent.png").string())));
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
