// The measured floor in the 3D view and the ruler, on the demo scene: the surface has one
// quad per four occupied neighbouring grid cells, every valid sample is a point, the
// colour bar spans the heights; a point picked on the floor or on a box top is the world
// point drawn there (within a few mm), and two Ctrl+clicks read the distance and height
// difference between them. The heights dock's profile carries the scene's truth.
#include <QApplication>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <gtest/gtest.h>

#include "core/synth/scene.h"
#include "tests/ui/gui_window.h"
#include "ui/floor/floor_controller.h"
#include "ui/floor/heights_panel.h"
#include "ui/common/job_controller.h"
#include "ui/main_window.h"
#include "ui/views/profile_view.h"
#include "ui/views/scene_view_3d.h"

namespace fslab::ui {
namespace {

class Heights3dTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    window = testing::demoWindow().release();
    ASSERT_TRUE(window->floor()->latest());
  }
  static void TearDownTestSuite() {
    delete window;
    window = nullptr;
  }
  static MainWindow* window;
};
MainWindow* Heights3dTest::window = nullptr;

TEST_F(Heights3dTest, SurfacePointsAndColourBarFollowTheResult) {
  const auto c = window->floor()->latest();
  ASSERT_TRUE(c->result.grid.has_value());
  const HeightGrid& g = *c->result.grid;
  int quads = 0;
  double hi = -1e9, lo = 1e9;
  for (int r = 0; r + 1 < g.rows; ++r) {
    for (int k = 0; k + 1 < g.cols; ++k) {
      auto occ = [&](int rr, int cc) { return g.cells[size_t(rr * g.cols + cc)].count > 0; };
      if (occ(r, k) && occ(r, k + 1) && occ(r + 1, k) && occ(r + 1, k + 1)) ++quads;
    }
  }
  for (const HeightCell& cell : g.cells) {
    if (cell.count == 0) continue;
    hi = std::max(hi, cell.mean);
    lo = std::min(lo, cell.mean);
  }
  int valid = 0;
  for (const FloorSample& s : c->result.samples) valid += s.valid ? 1 : 0;
  SceneView3D* scene = window->sceneView();
  EXPECT_GT(quads, 1000);
  EXPECT_EQ(scene->shownSurfaceCells(), quads);
  EXPECT_EQ(scene->shownSamplePoints(), valid);
  const auto range = scene->heightRange();
  ASSERT_TRUE(range.has_value());
  EXPECT_LE(range->first, lo);
  EXPECT_GE(range->second, hi);
  // The floor scene's tallest object is 0.15 m high: the bar reaches it, rounded to cm.
  EXPECT_NEAR(range->second, 0.16, 0.011);

  // Exaggeration redraws the same cells.
  scene->setHeightExaggeration(5.0);
  EXPECT_EQ(scene->shownSurfaceCells(), quads);
  scene->setHeightExaggeration(1.0);

  // Objects as cylindroids: drawn, and cleared with the next workspace.
  ObjectModel o;
  o.id = 1;
  o.x = 2;
  o.z = -3;
  o.major = 1.0;
  o.minor = 0.5;
  o.height = 1.2;
  scene->setObjects({o, o});
  EXPECT_EQ(scene->shownObjects(), 2);
  scene->setObjects({});
  EXPECT_EQ(scene->shownObjects(), 0);
}

TEST_F(Heights3dTest, PickedPointsAreTheWorldPointsDrawnThere) {
  SceneView3D* scene = window->sceneView();
  const Scene truth = builtinScene("floor");
  // A floor point beside the target area and a point on a measured box top.
  const Eigen::Vector3d floor_point(0.9, 0.0, -0.5);
  const auto c = window->floor()->latest();
  std::optional<Eigen::Vector3d> top;
  for (const FloorSample& s : c->result.samples) {
    if (s.valid && truth.heightAt(s.point.x(), s.point.z()) > 0.09 && std::abs(s.point.y() - 0.1) < 0.003) {
      top = s.point;
      break;
    }
  }
  ASSERT_TRUE(top.has_value());
  for (const Eigen::Vector3d& p : {floor_point, *top}) {
    const auto at = scene->widgetFromWorld(p);
    ASSERT_TRUE(at.has_value());
    const auto picked = scene->pickAt(at->toPoint());
    ASSERT_TRUE(picked.has_value()) << p.transpose();
    // A pixel is a few mm on the floor at this distance; the surface is the cell means.
    EXPECT_NEAR(picked->x(), p.x(), 0.02);
    EXPECT_NEAR(picked->z(), p.z(), 0.02);
    EXPECT_NEAR(picked->y(), p.y(), 0.01);
  }

  // Two Ctrl+clicks in the render widget: the ruler reads their distance.
  QSignalSpy picked(scene, &SceneView3D::pointPicked);
  QWidget* gl = scene->renderWidget();
  for (const Eigen::Vector3d& p : {floor_point, *top}) {
    const QPoint at = scene->widgetFromWorld(p)->toPoint();
    QTest::mouseClick(gl, Qt::LeftButton, Qt::ControlModifier, at);
  }
  ASSERT_EQ(picked.count(), 2);
  const Eigen::Vector3d a = picked[0][0].value<Eigen::Vector3d>(), b = picked[1][0].value<Eigen::Vector3d>();
  const double d = (b - a).norm();
  EXPECT_NEAR(d, (*top - floor_point).norm(), 0.03);
  EXPECT_TRUE(window->rulerText().startsWith(QString::number(d, 'f', 3) + " m"));
  EXPECT_TRUE(window->rulerText().contains("height difference"));
}

TEST_F(Heights3dTest, ProfileCarriesTheTruthAndTheCurrentResult) {
  ProfileView* profile = window->heightsPanel()->profile();
  ASSERT_TRUE(profile->section().has_value());
  QStringList names;
  for (const ProfileSeries& s : profile->series()) names << s.name;
  EXPECT_TRUE(names.contains("truth"));
  EXPECT_TRUE(names.contains("current measured"));
  window->heightsPanel()->keepCurrent();
  names.clear();
  for (const ProfileSeries& s : profile->series()) names << s.name;
  EXPECT_TRUE(names.contains("kept 1 measured"));
}

}  // namespace
}  // namespace fslab::ui
