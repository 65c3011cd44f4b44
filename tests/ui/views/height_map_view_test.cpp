// HeightMapView and ProfileView on the real floor pipeline's result for the built-in floor
// scene (the floor-plane rectification paper's setup, true poses, dense + grid): the widget <-> world mapping is the
// header's formula, a cell's drawn pixels are colorFor() of its mean height, a mouse drag
// emits the section's ends in world (X, Z), and the connected ProfileView then holds
// exactly what core sampleProfile() gives for that section (Figs. 11, 12: two poses
// overlaid). Both widgets are saved as PNGs under the build folder for a look.
#include "ui/views/height_map_view.h"

#include <cmath>
#include <filesystem>

#include <QApplication>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <gtest/gtest.h>

#include "core/floor/floor_pipeline.h"
#include "core/floor/profile.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "ui/views/colormap.h"
#include "ui/views/profile_view.h"

namespace fslab::ui {
namespace {

// The floor scene measured with the rig at `left`, `right` (Table 1 positions).
std::shared_ptr<const FloorResult> measure(const Scene& scene) {
  const RenderedScene r = renderScene(scene);
  FloorParams params;
  params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  FloorPipeline pipeline;
  pipeline.configure(r.rig.left(), r.rig.right(), params);
  return std::make_shared<FloorResult>(pipeline.process(r.left, r.right, {.dense = true, .grid = true}));
}

void sendMouse(QWidget* w, QEvent::Type type, const QPointF& pos, Qt::MouseButton button, Qt::MouseButtons buttons) {
  QMouseEvent e(type, pos, w->mapToGlobal(pos.toPoint()), button, buttons, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

void save(QWidget* w, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(FSLAB_BINARY_DIR) / "test-output";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(w->grab().save(QString::fromStdString((dir / name).string())));
}

void expectSameProfile(const HeightProfile& got, const HeightProfile& want, const QString& what) {
  SCOPED_TRACE(what.toStdString());
  ASSERT_EQ(got.size(), want.size());
  EXPECT_EQ(got.distance, want.distance);
  for (size_t i = 0; i < got.size(); ++i) {
    if (std::isnan(want.height[i])) {
      EXPECT_TRUE(std::isnan(got.height[i])) << i;
    } else {
      EXPECT_EQ(got.height[i], want.height[i]) << i;
    }
  }
}

class HeightMapViewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene = new Scene(builtinScene("floor"));
    result = measure(*scene);
    ASSERT_TRUE(result->grid);
  }
  static void TearDownTestSuite() {
    delete scene;
    scene = nullptr;
    result.reset();
  }
  void SetUp() override {
    view.resize(600, 420);
    view.setGrid(*result->grid);
    view.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  }

  static Scene* scene;
  static std::shared_ptr<const FloorResult> result;
  HeightMapView view;
};

Scene* HeightMapViewTest::scene = nullptr;
std::shared_ptr<const FloorResult> HeightMapViewTest::result;

// The target area is X in [-1.2, 0.4], Z in [-2.0, 0.0]: 1.6 m x 2.0 m.
TEST_F(HeightMapViewTest, MappingIsTheHeadersFormula) {
  const QRectF r = view.plotRect();
  const double s = std::min(r.width() / 1.6, r.height() / 2.0);
  EXPECT_NEAR(view.scale(), s, 1e-9);
  EXPECT_NEAR(view.viewCenter().x(), -0.4, 1e-9);
  EXPECT_NEAR(view.viewCenter().y(), -1.0, 1e-9);
  // +X right, +Z down.
  const QPointF corner = view.widgetFromWorld({0.4, 0.0});
  EXPECT_NEAR(corner.x(), r.center().x() + 0.8 * s, 1e-9);
  EXPECT_NEAR(corner.y(), r.center().y() + 1.0 * s, 1e-9);
  const Eigen::Vector2d back = view.worldFromWidget(QPointF(123.5, 77.25));
  EXPECT_NEAR(back.x(), -0.4 + (123.5 - r.center().x()) / s, 1e-12);
  EXPECT_NEAR(back.y(), -1.0 + (77.25 - r.center().y()) / s, 1e-12);
}

TEST_F(HeightMapViewTest, CellPixelsAreTheColourOfTheirHeight) {
  const QImage shot = view.grab().toImage();
  const HeightGrid& g = *result->grid;
  const HeightGridFrame f = gridFrame(g);
  const ColorRange range = view.colorRange();
  EXPECT_LE(range.lo, 0.0);
  EXPECT_GE(range.hi, 0.15);  // box-a's top
  int checked = 0, on_top = 0;
  // Box-a's centre, the cylinder's, the step's, and bare floor.
  for (const Eigen::Vector2d& xz : {Eigen::Vector2d(-0.90, -1.40), Eigen::Vector2d(-0.90, -0.70),
                                   Eigen::Vector2d(-0.35, -0.70), Eigen::Vector2d(-1.10, -0.20),
                                   Eigen::Vector2d(0.30, -0.30)}) {
    const int k = cellIndexAt(g, f, xz);
    ASSERT_GE(k, 0);
    const HeightCell& c = g.cells[k];
    ASSERT_GT(c.count, 0);
    // The cell centre's pixel, from the mapping formula checked above.
    const QRectF r = view.plotRect();
    const double px = r.center().x() + view.scale() * (c.center_xz.x() + 0.4);
    const double py = r.center().y() + view.scale() * (c.center_xz.y() + 1.0);
    const QColor want = colorFor((c.mean - range.lo) / (range.hi - range.lo));
    EXPECT_EQ(QColor(shot.pixel(int(px), int(py))), want) << "cell at " << xz.transpose();
    ++checked;
    on_top += std::abs(c.mean - scene->heightAt(xz.x(), xz.y())) < 0.003 && c.mean > 0.04;
  }
  EXPECT_EQ(checked, 5);
  EXPECT_EQ(on_top, 3);
  // An empty cell shows the hatch, not a colour of the map.
  int empty = -1;
  for (int k = 0; k < static_cast<int>(g.cells.size()) && empty < 0; ++k)
    if (g.cells[k].count == 0) {
      const auto nb = [&](int d) { return k + d >= 0 && k + d < int(g.cells.size()) && g.cells[k + d].count == 0; };
      if (nb(-1) && nb(1) && nb(-g.cols) && nb(g.cols)) empty = k;
    }
  ASSERT_GE(empty, 0);
  const QPointF e = view.widgetFromWorld(g.cells[empty].center_xz);
  for (int dx = -2; dx <= 2; ++dx) {
    const QColor c(shot.pixel(int(e.x()) + dx, int(e.y())));
    EXPECT_EQ(c.red(), c.green()) << "grey hatch, not viridis";
    EXPECT_EQ(c.green(), c.blue());
  }
}

TEST_F(HeightMapViewTest, HoverDescribesTheCellUnderTheCursor) {
  QSignalSpy hovered(&view, &HeightMapView::hovered);
  const QPointF at = view.widgetFromWorld({-0.90, -1.40});
  sendMouse(&view, QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton);
  ASSERT_EQ(hovered.count(), 1);
  EXPECT_NEAR(hovered.at(0).at(0).toDouble(), -0.90, 1e-9);
  EXPECT_NEAR(hovered.at(0).at(1).toDouble(), -1.40, 1e-9);
  EXPECT_NEAR(hovered.at(0).at(2).toDouble(), 0.15, 0.003);
  EXPECT_TRUE(view.describe(at).startsWith("X -0.900 m  Z -1.400 m  1")) << view.describe(at).toStdString();
  EXPECT_TRUE(view.describe(at).contains(" mm")) << view.describe(at).toStdString();
}

TEST_F(HeightMapViewTest, DragEmitsTheSectionInWorldCoordinatesAndDrivesTheProfile) {
  ProfileView profile;
  profile.resize(600, 300);
  profile.setTruth([](double x, double z) { return scene->heightAt(x, z); });
  profile.addResult("pose 1", result);
  QObject::connect(&view, &HeightMapView::sectionChanged, &profile, &ProfileView::setSection);
  profile.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&profile));

  QSignalSpy changed(&view, &HeightMapView::sectionChanged);
  const QRectF r = view.plotRect();
  const double s = view.scale();
  // Along X = -0.9 from Z = -1.95 to -0.05: over box-a and the cylinder.
  const QPointF start(r.center().x() + s * (-0.9 + 0.4), r.center().y() + s * (-1.95 + 1.0));
  const QPointF end(start.x(), r.center().y() + s * (-0.05 + 1.0));
  sendMouse(&view, QEvent::MouseButtonPress, start, Qt::LeftButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseMove, (start + end) / 2, Qt::NoButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseMove, end, Qt::NoButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseButtonRelease, end, Qt::LeftButton, Qt::NoButton);
  ASSERT_GE(changed.count(), 2);  // live while dragging, and on release
  const auto a = changed.last().at(0).value<Eigen::Vector2d>();
  const auto b = changed.last().at(1).value<Eigen::Vector2d>();
  EXPECT_NEAR(a.x(), -0.9, 1e-9);
  EXPECT_NEAR(a.y(), -1.95, 1e-9);
  EXPECT_NEAR(b.x(), -0.9, 1e-9);
  EXPECT_NEAR(b.y(), -0.05, 1e-9);
  ASSERT_TRUE(view.section());
  EXPECT_EQ(view.section()->second, b);

  // The profile followed, with core's values.
  ASSERT_TRUE(profile.section());
  EXPECT_EQ(profile.section()->first, a);
  EXPECT_EQ(profile.section()->second, b);
  const ProfileSampling& sp = profile.sampling();
  const double half_width = 0.5 * result->rect->params().sample * result->rect->psize();
  const auto& series = profile.series();
  ASSERT_EQ(series.size(), 4u);  // truth, grid, measured, approx
  expectSameProfile(series[0].profile, sampleProfile([](double x, double z) { return scene->heightAt(x, z); }, a, b,
                                                     sp.truth_step), series[0].name);
  expectSameProfile(series[1].profile, sampleProfile(*result->grid, a, b, sp.step), series[1].name);
  expectSameProfile(series[2].profile, sampleProfile(result->samples, a, b, half_width, SampleHeight::kMeasured),
                    series[2].name);
  expectSameProfile(series[3].profile, sampleProfile(result->samples, a, b, half_width, SampleHeight::kApprox),
                    series[3].name);
  EXPECT_EQ(series[0].name, "truth");
  EXPECT_EQ(series[2].name, "pose 1 measured");
  EXPECT_EQ(series[3].name, "pose 1 disparity × 20 mm");
  EXPECT_GT(series[2].profile.size(), 15u);
  // x axis: the section's length; y axis in mm covers box-a's 150 mm and the floor.
  EXPECT_NEAR(profile.distanceRange().second, 1.9, 1e-9);
  EXPECT_LT(profile.heightRangeMm().first, 0.0);
  EXPECT_GT(profile.heightRangeMm().second, 150.0);
  // A measured point is drawn where the mapping puts it.
  const QImage shot = profile.grab().toImage();
  const size_t mid = series[2].profile.size() / 2;
  const QPointF m = profile.widgetFromPlot(series[2].profile.distance[mid], series[2].profile.height[mid]);
  EXPECT_NE(QColor(shot.pixel(int(std::round(m.x())), int(std::round(m.y())))), QColor(Qt::white));
  save(&view, "height_map_view.png");
  save(&profile, "profile_view.png");

  // Fig. 12: a second pose (Table 1, pose 2) overlaid, in its own colour.
  Scene moved = *scene;
  moved.rig.cameras[0].pose->position = {-0.240, 1.204, -1.626};
  moved.rig.cameras[1].pose->position = {-0.394, 1.212, -1.619};
  const auto pose2 = measure(moved);
  ProfileSampling only_measured = sp;
  only_measured.show_approx = only_measured.show_grid = false;
  profile.setSampling(only_measured);
  profile.addResult("pose 2", pose2);
  ASSERT_EQ(profile.series().size(), 3u);
  EXPECT_EQ(profile.series()[2].name, "pose 2 measured");
  EXPECT_NE(profile.series()[1].color, profile.series()[2].color);
  const double hw2 = 0.5 * pose2->rect->params().sample * pose2->rect->psize();
  expectSameProfile(profile.series()[2].profile, sampleProfile(pose2->samples, a, b, hw2, SampleHeight::kMeasured),
                    "pose 2");
  save(&profile, "profile_view_two_poses.png");
}

TEST_F(HeightMapViewTest, AClickWithoutDraggingEmitsNoSection) {
  QSignalSpy changed(&view, &HeightMapView::sectionChanged);
  const QPointF at = view.plotRect().center();
  sendMouse(&view, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
  sendMouse(&view, QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton);
  EXPECT_EQ(changed.count(), 0);
  EXPECT_FALSE(view.section());
}

}  // namespace
}  // namespace fslab::ui
