// The GUI's floor workflow driven through the real widgets: the demo scene's floor
// heights come back from the worker while the event loop keeps running, exports are
// byte-identical to `fslab-cli floor` on the same inputs, panel edits and top-view drags
// change the measured target area (stale requests dropped), and invalid parameters show
// a message instead of computing.
#include <QApplication>
#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QMenu>
#include <QMenuBar>
#include <QMouseEvent>
#include <QProcess>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <gtest/gtest.h>

#include "core/io/floor_params.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/tasks/exports.h"
#include "ui/common/job_controller.h"
#include "ui/floor/floor_controller.h"
#include "ui/floor/floor_export.h"
#include "ui/floor/floor_params_panel.h"
#include "ui/views/image_view.h"
#include "ui/main_window.h"
#include "ui/views/overlays.h"
#include "ui/views/stereo_view.h"
#include "ui/views/target_area_view.h"

namespace fslab::ui {
namespace {

constexpr int kTimeoutMs = 300000;

QByteArray readAll(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return f.readAll();
}

// Same sample pixels and the same measured first point: the same target area.
bool sameSamples(const FloorComputation& a, const FloorComputation& b) {
  return a.result.samples.size() == b.result.samples.size() && !a.result.samples.empty() &&
         a.result.samples.front().point == b.result.samples.front().point;
}

// Waits until the controller is idle; returns its latest computation.
std::shared_ptr<const FloorComputation> settle(MainWindow* w) {
  EXPECT_TRUE(QTest::qWaitFor([w]() { return !w->floor()->busy() && !w->floor()->hasPending(); }, kTimeoutMs));
  return w->floor()->latest();
}

void sendMouse(QWidget* w, QEvent::Type type, const QPointF& pos, Qt::MouseButtons buttons) {
  QMouseEvent e(type, pos, w->mapToGlobal(pos.toPoint()), type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton,
                buttons, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

class FloorGuiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    window = new MainWindow;
    window->setSaveSettingsOnClose(false);
    window->resize(1600, 900);
    window->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window));
    QSignalSpy loaded(window, &MainWindow::workspaceChanged);
    window->openDemoScene();
    ASSERT_TRUE(loaded.wait(kTimeoutMs));
    first = settle(window);
  }
  static void TearDownTestSuite() {
    delete window;
    window = nullptr;
    first.reset();
  }
  static MainWindow* window;
  static std::shared_ptr<const FloorComputation> first;
};

MainWindow* FloorGuiTest::window = nullptr;
std::shared_ptr<const FloorComputation> FloorGuiTest::first;

TEST_F(FloorGuiTest, FirstResultShowsInTheViewsAndStatusLine) {
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->result.samples.empty());
  EXPECT_GT(first->result.valid_fraction, 0.5);
  EXPECT_TRUE(window->floorStatus().startsWith("psize ")) << window->floorStatus().toStdString();
  // The target area outline in the left fisheye image starts at corner 0's projection.
  const RigCamera& left = window->workspace().rig.left();
  const auto& outlines = window->stereoView()->left()->outlines("target_area");
  ASSERT_FALSE(outlines.empty());
  Eigen::Vector2d corner;
  ASSERT_TRUE(left.model.project(left.pose->camFromWorld(targetAreaCorners(first->params.target_area)[0]), &corner));
  EXPECT_NEAR(outlines[0].points.front().x(), corner.x(), 1e-9);
  EXPECT_NEAR(outlines[0].points.front().y(), corner.y(), 1e-9);
  EXPECT_GT(outlines[0].points.size(), 100);  // edges sampled finely: fisheye lines curve
}

TEST_F(FloorGuiTest, ExportsEqualTheCliOutputByteForByte) {
  ASSERT_TRUE(first);
  QTemporaryDir dir;
  const std::string d = dir.path().toStdString();
  const Workspace& w = window->workspace();
  writeRenderedScene(d, builtinScene("floor"),
                            RenderedScene{w.left, w.right, w.rig, w.landmarks, w.observations});
  writeFloorParams(d + "/floor.json", first->params);
  exportFloor("heights", *first, d + "/gui_heights.csv");
  exportFloor("grid", *first, d + "/gui_grid.csv");
  exportFloor("disparity", *first, d + "/gui_disparity.png");
  exportFloor("rectified-left", *first, d + "/gui_rectified-left.png");
  exportFloor("rectified-right", *first, d + "/gui_rectified-right.png");
  exportFloor("points", *first, d + "/gui_points.ply");
  exportFloor("raster", *first, d + "/gui_raster.png");
  exportFloor("points", *first, d + "/gui_points-ros.pcd", OutputFrame::kRosZUp);

  QProcess cli;
  cli.start(FSLAB_CLI, {"floor", "--rig", dir.filePath("rig.json"), "--left", dir.filePath("left.png"), "--right",
                        dir.filePath("right.png"), "--params", dir.filePath("floor.json"), "--out",
                        dir.filePath("cli_heights.csv"), "--grid-out", dir.filePath("cli_grid.csv"), "--disparity",
                        dir.filePath("cli_disparity.png"), "--rectified-left", dir.filePath("cli_rectified-left.png"),
                        "--rectified-right", dir.filePath("cli_rectified-right.png"), "--points-out",
                        dir.filePath("cli_points.ply"), "--raster", dir.filePath("cli_raster.png")});
  ASSERT_TRUE(cli.waitForFinished(kTimeoutMs));
  ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
  // The raster's YAML names its own PNG.
  EXPECT_TRUE(readAll(dir.filePath("gui_raster.yaml")).replace("gui_raster.png", "cli_raster.png") ==
              readAll(dir.filePath("cli_raster.yaml")));
  for (const char* name : {"heights.csv", "grid.csv", "disparity.png", "rectified-left.png", "rectified-right.png",
                           "points.ply", "raster.png"}) {
    const QByteArray gui = readAll(dir.filePath(QString("gui_") + name));
    ASSERT_FALSE(gui.isEmpty()) << name;
    EXPECT_TRUE(gui == readAll(dir.filePath(QString("cli_") + name))) << name;
  }

  // The application's headless hook writes the same file (the demo's default parameters
  // are the first computation's).
  QProcess app;
  app.start(FSLAB_GUI, {"--demo", "--export-heights", dir.filePath("app_heights.csv"), "--export-rectified-left",
                        dir.filePath("app_rectified-left.png"), "--export-disparity",
                        dir.filePath("app_disparity.png"), "--export-points", dir.filePath("app_points-ros.pcd"),
                        "--z-up"});
  ASSERT_TRUE(app.waitForFinished(kTimeoutMs));
  ASSERT_EQ(app.exitCode(), 0) << app.readAllStandardError().toStdString();
  EXPECT_TRUE(readAll(dir.filePath("app_heights.csv")) == readAll(dir.filePath("cli_heights.csv")));
  // --export-ID for every row of the exports table (core/tasks/exports.h).
  for (const char* name : {"rectified-left.png", "disparity.png"}) {
    const QByteArray written = readAll(dir.filePath(QString("app_") + name));
    ASSERT_FALSE(written.isEmpty()) << name;
    EXPECT_TRUE(written == readAll(dir.filePath(QString("cli_") + name))) << name;
  }
  // --z-up: the cloud in ROS's frame, as the window's export in that frame.
  EXPECT_FALSE(readAll(dir.filePath("app_points-ros.pcd")).isEmpty());
  EXPECT_TRUE(readAll(dir.filePath("app_points-ros.pcd")) == readAll(dir.filePath("gui_points-ros.pcd")));
}

// The File menu's export entries are the exports table's rows, in its order, floor then
// objects; the heights export keeps its Ctrl+E. After them the profile's CSV: what the
// profile view shows (its sections, core writeProfileCsv), not a frame's result, so it is
// the view's export and no row of the frame's table.
TEST_F(FloorGuiTest, FileMenuExportsAreTheTable) {
  QStringList expected;
  for (const auto& e : floorExports()) expected << "Export " + QString::fromStdString(e.menu_text) + "…";
  for (const auto& e : objectsExports()) expected << "Export " + QString::fromStdString(e.menu_text) + "…";
  expected << "Export &profile CSV…";
  QStringList found;
  QAction* heights = nullptr;
  for (QAction* menu : window->menuBar()->actions()) {
    if (!menu->menu()) continue;
    for (QAction* a : menu->menu()->actions()) {
      if (!a->text().startsWith("Export ")) continue;
      found << a->text();
      if (a->text() == "Export &heights CSV…") heights = a;
    }
  }
  EXPECT_EQ(found, expected);
  ASSERT_EQ(expected.size(), 10);
  ASSERT_TRUE(heights);
  EXPECT_EQ(heights->shortcut(), QKeySequence(QStringLiteral("Ctrl+E")));
}

TEST_F(FloorGuiTest, PanelEditChangesTheResultWhileTheEventLoopRuns) {
  FloorParamsPanel* panel = window->floorParamsPanel();
  QDoubleSpinBox* cx = panel->doubleField("center_x");
  ASSERT_TRUE(cx);
  const auto before = settle(window);
  const int dropped = window->floor()->droppedRequests();
  int ticks = 0;
  QTimer timer;
  QObject::connect(&timer, &QTimer::timeout, [&ticks]() { ++ticks; });
  timer.start(1);
  // Three edits in a row: the middle one is stale by the time the first is done.
  cx->setValue(-0.30);
  cx->setValue(-0.25);
  cx->setValue(-0.20);
  EXPECT_TRUE(window->floor()->busy());
  const auto after = settle(window);
  timer.stop();
  EXPECT_GT(ticks, 0);  // the GUI thread kept turning while the worker computed
  EXPECT_GE(window->floor()->droppedRequests(), dropped + 1);
  ASSERT_TRUE(after);
  EXPECT_DOUBLE_EQ(after->params.target_area.center.x(), -0.20);
  EXPECT_FALSE(sameSamples(*after, *before));
  // The 3D/top views follow the measured area.
  ASSERT_TRUE(window->targetAreaView()->targetArea());
  EXPECT_DOUBLE_EQ(window->targetAreaView()->targetArea()->center.x(), -0.20);
}

TEST_F(FloorGuiTest, DraggingTheTopViewMovesAndResizesTheArea) {
  TargetAreaView* top = window->targetAreaView();
  const auto before = settle(window);
  const TargetArea a0 = before->params.target_area;
  // Move: press at the centre, drag 20 px right and 10 px down (+X, +Z).
  const QPointF c = top->widgetFromFloor(a0.center.x(), a0.center.z());
  sendMouse(top, QEvent::MouseButtonPress, c, Qt::LeftButton);
  for (int i = 1; i <= 4; ++i) sendMouse(top, QEvent::MouseMove, c + QPointF(5 * i, 2.5 * i), Qt::LeftButton);
  sendMouse(top, QEvent::MouseButtonRelease, c + QPointF(20, 10), Qt::NoButton);
  const Eigen::Vector2d moved = top->floorFromWidget(c + QPointF(20, 10)) - top->floorFromWidget(c);
  auto after = settle(window);
  ASSERT_TRUE(after);
  EXPECT_NEAR(after->params.target_area.center.x(), a0.center.x() + moved.x(), 1e-3);  // panel: 3 decimals
  EXPECT_NEAR(after->params.target_area.center.z(), a0.center.z() + moved.y(), 1e-3);
  EXPECT_GT(moved.x(), 0.05);
  EXPECT_FALSE(sameSamples(*after, *before));

  // Resize: drag corner 2 outward; corner 0 stays.
  const TargetArea a1 = after->params.target_area;
  const Eigen::Vector3d fixed = targetAreaCorners(a1)[0];
  const QPointF h = top->cornerHandles()[2];
  sendMouse(top, QEvent::MouseButtonPress, h, Qt::LeftButton);
  sendMouse(top, QEvent::MouseMove, h + QPointF(10, 10), Qt::LeftButton);
  sendMouse(top, QEvent::MouseButtonRelease, h + QPointF(10, 10), Qt::NoButton);
  after = settle(window);
  const TargetArea a2 = after->params.target_area;
  EXPECT_GT(a2.width, a1.width + 0.05);
  EXPECT_GT(a2.length, a1.length + 0.05);
  EXPECT_NEAR(targetAreaCorners(a2)[0].x(), fixed.x(), 2e-3);
  EXPECT_NEAR(targetAreaCorners(a2)[0].z(), fixed.z(), 2e-3);
  EXPECT_GT(after->result.samples.size(), before->result.samples.size());
}

TEST_F(FloorGuiTest, DraggingTheRotationHandleTurnsTheArea) {
  TargetAreaView* top = window->targetAreaView();
  const auto before = settle(window);
  const TargetArea a0 = before->params.target_area;
  const QPointF c = top->widgetFromFloor(a0.center.x(), a0.center.z());
  const QPointF h = top->rotationHandle();
  // Swing the handle a quarter turn about the centre: to the +X side of the centre.
  const double r = QLineF(c, h).length();
  const QPointF target = top->widgetFromFloor(a0.center.x() + 1.0, a0.center.z());
  const QPointF end = c + (target - c) * (r / QLineF(c, target).length());
  sendMouse(top, QEvent::MouseButtonPress, h, Qt::LeftButton);
  sendMouse(top, QEvent::MouseMove, (h + end) / 2, Qt::LeftButton);
  sendMouse(top, QEvent::MouseMove, end, Qt::LeftButton);
  sendMouse(top, QEvent::MouseButtonRelease, end, Qt::NoButton);
  const auto after = settle(window);
  ASSERT_TRUE(after);
  // The length axis (sin θf, 0, cos θf) now points along +X: θf = 90°.
  EXPECT_NEAR(after->params.target_area.direction_deg, a0.direction_deg + 90.0, 0.1);
  EXPECT_NEAR(after->params.target_area.center.x(), a0.center.x(), 1e-9);
  EXPECT_FALSE(sameSamples(*after, *before));
  window->floorParamsPanel()->doubleField("direction_deg")->setValue(a0.direction_deg);
  settle(window);
}

TEST_F(FloorGuiTest, InvalidParametersShowAMessageAndComputeNothing) {
  FloorParamsPanel* panel = window->floorParamsPanel();
  settle(window);
  const int runs = window->floor()->completedRuns();
  QSpinBox* patch = panel->intField("patch_size");
  ASSERT_TRUE(patch);
  patch->setValue(30);
  EXPECT_TRUE(panel->errorText().contains("patch_size")) << panel->errorText().toStdString();
  EXPECT_TRUE(window->floorStatus().contains("patch_size"));
  EXPECT_FALSE(window->floor()->busy());
  QTest::qWait(50);
  EXPECT_EQ(window->floor()->completedRuns(), runs);
  patch->setValue(31);
  EXPECT_TRUE(panel->errorText().isEmpty());
  settle(window);
  EXPECT_EQ(window->floor()->completedRuns(), runs + 1);
}

TEST_F(FloorGuiTest, APipelineErrorShowsItsMessageAndKeepsTheLastResult) {
  FloorParamsPanel* panel = window->floorParamsPanel();
  const auto before = settle(window);
  QSignalSpy failed(window->floor(), &FloorController::failed);
  // Valid for check(), but the demo's cameras are only 1.2 m above the floor: the
  // rectification refuses a max_height above them.
  panel->doubleField("max_height")->setValue(1.5);
  settle(window);
  ASSERT_EQ(failed.size(), 1);
  EXPECT_TRUE(window->floorStatus().contains("above the base plane")) << window->floorStatus().toStdString();
  EXPECT_EQ(window->floor()->latest(), before);
  panel->doubleField("max_height")->setValue(0.2);
  const auto again = settle(window);
  ASSERT_TRUE(again);
  EXPECT_NE(again, before);
  EXPECT_TRUE(sameSamples(*again, *before));
}

// The panel has no field for subpixel_method: a loaded file's method survives edits of
// the other fields (it used to be dropped with every edit).
TEST_F(FloorGuiTest, SubpixelMethodSurvivesAnEdit) {
  FloorParamsPanel* panel = window->floorParamsPanel();
  settle(window);
  FloorParams p = panel->params();
  EXPECT_EQ(p.subpixel_method, SubpixelMethod::kRefined);
  p.subpixel_method = SubpixelMethod::kParabola;
  panel->setParams(p);
  panel->intField("sample")->setValue(p.sample + 1);
  EXPECT_EQ(panel->params().subpixel_method, SubpixelMethod::kParabola);
  EXPECT_EQ(panel->params().sample, p.sample + 1);
  p.subpixel_method = SubpixelMethod::kRefined;
  panel->setParams(p);
  settle(window);
}

TEST_F(FloorGuiTest, SwitchingToZnccStartsFromItsThreshold) {
  FloorParamsPanel* panel = window->floorParamsPanel();
  settle(window);
  panel->costField()->setCurrentIndex(panel->costField()->findText("zncc"));
  EXPECT_TRUE(panel->errorText().isEmpty()) << panel->errorText().toStdString();
  auto c = settle(window);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->params.cost, MatchCost::kZncc);
  EXPECT_DOUBLE_EQ(c->params.corr_thresh, kZnccDefaultCorrThresh);
  EXPECT_GT(c->result.valid_fraction, 0.3) << c->params.target_area.center.transpose() << " "
                                            << c->params.target_area.width << " " << c->params.target_area.length;
  panel->costField()->setCurrentIndex(panel->costField()->findText("ssd"));
  c = settle(window);
  EXPECT_EQ(c->params.cost, MatchCost::kSsd);
  EXPECT_DOUBLE_EQ(c->params.corr_thresh, 50.0);
}

}  // namespace
}  // namespace fslab::ui
