// ProfileView on hand-made data (the real pipeline's result is in height_map_view_test):
// the series a source gives and their order, names, styles and colours; a replaced
// source keeps its colour; plain series are drawn where widgetFromPlot() says; the axes
// keep the floor (0 mm) in view; wheel zoom about the cursor, drag pan, double-click
// reset, a zoom kept across new data and dropped for a new section; the CSV export's rows.
#include "ui/views/profile_view.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <QApplication>
#include <QFileInfo>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>
#include <gtest/gtest.h>

#include "core/floor/rectification.h"
#include "core/synth/scene.h"
#include "core/tasks/workspace.h"
#include "core/util/error.h"
#include "tests/ui/gui_window.h"
#include "ui/floor/heights_panel.h"

namespace fslab::ui {
namespace {

// A result with three samples on the section Z = 0, X from 0 to 1, and a 2 x 50 grid of
// 2 cm cells over X in [0, 1]: 40 mm where X > 0.5.
std::shared_ptr<const FloorResult> handMadeResult() {
  FloorParams params;
  params.target_area = TargetArea{Eigen::Vector3d(0.5, 0, 0), 0.04, 1.0, 90.0};  // length along +X
  auto result = std::make_shared<FloorResult>();
  result->rect = std::make_shared<FloorRectification>(Eigen::Vector3d(0.55, 1.2, -1.0),
                                                      Eigen::Vector3d(0.45, 1.2, -1.0), params);
  for (double x : {0.2, 0.6, 0.8}) {
    FloorSample s;
    s.valid = true;
    s.point = Eigen::Vector3d(x, x > 0.5 ? 0.04 : 0.0, 0.001);
    s.height_approx = s.point.y() + 0.002;
    result->samples.push_back(s);
  }
  HeightGrid g;
  g.cell = 0.02;
  g.cols = 2;
  g.rows = 50;
  // buildHeightGrid's layout at direction 90: width axis (0, 1) in (X, Z), length axis (1, 0).
  for (int j = 0; j < g.rows; ++j)
    for (int i = 0; i < g.cols; ++i) {
      HeightCell c;
      c.center_xz = Eigen::Vector2d(0.01 + 0.02 * j, -0.01 + 0.02 * i);
      c.count = 3;
      c.mean = c.center_xz.x() > 0.5 ? 0.04 : 0.0;
      g.cells.push_back(c);
    }
  result->grid = g;
  return result;
}

TEST(ProfileView, ASourceGivesGridMeasuredAndApproxSeries) {
  ProfileView view;
  view.resize(600, 300);
  const auto result = handMadeResult();
  view.setTruth([](double x, double) { return x > 0.5 ? 0.04 : 0.0; });
  view.addResult("pose 1", result);
  EXPECT_TRUE(view.series().empty());  // no section yet
  const Eigen::Vector2d a(0, 0), b(1, 0);
  view.setSection(a, b);
  const auto& s = view.series();
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].name, "truth");
  EXPECT_EQ(s[0].style, ProfileSeries::Style::kLine);
  EXPECT_EQ(s[0].profile.size(), 1001u);  // 1 mm steps
  EXPECT_EQ(s[1].name, "pose 1 grid");
  const HeightProfile grid = sampleProfile(*result->grid, a, b, 0.005);
  ASSERT_EQ(s[1].profile.distance, grid.distance);
  for (size_t i = 0; i < grid.size(); ++i)  // NaN past the grid's end (X = 1)
    EXPECT_TRUE(s[1].profile.height[i] == grid.height[i] || (std::isnan(s[1].profile.height[i]) && std::isnan(grid.height[i])));
  EXPECT_EQ(s[1].profile.height[10], 0.0);
  EXPECT_EQ(s[1].profile.height[150], 0.04);
  EXPECT_EQ(s[2].name, "pose 1 measured");
  EXPECT_EQ(s[2].style, ProfileSeries::Style::kCrosses);
  // Default strip: half the sample spacing on the floor, 0.5 * 20 * psize (~2.6 cm here
  // would catch all three samples at Z = 1 mm).
  const double hw = 0.5 * 20 * result->rect->psize();
  ASSERT_GT(hw, 0.001);
  EXPECT_EQ(s[2].profile.distance, (std::vector<double>{0.2, 0.6, 0.8}));
  EXPECT_EQ(s[2].profile.height, (std::vector<double>{0.0, 0.04, 0.04}));
  EXPECT_EQ(s[3].name, "pose 1 disparity × 20 mm");
  EXPECT_EQ(s[3].style, ProfileSeries::Style::kDots);
  EXPECT_DOUBLE_EQ(s[3].profile.height[1], 0.042);
  EXPECT_EQ(s[2].color, QColor(214, 39, 40));  // the palette's first

  // Replacing the source keeps its colour; a second one takes the next colour.
  view.addResult("pose 1", result);
  EXPECT_EQ(view.series()[2].color, QColor(214, 39, 40));
  view.addResult("pose 2", result);
  ASSERT_EQ(view.series().size(), 7u);
  EXPECT_EQ(view.series()[5].name, "pose 2 measured");
  EXPECT_NE(view.series()[5].color, view.series()[2].color);
  view.removeResult("pose 1");
  EXPECT_EQ(view.series().size(), 4u);
  view.clearSection();
  EXPECT_TRUE(view.series().empty());
}

TEST(ProfileView, PlainSeriesAreDrawnWhereTheMappingSays) {
  ProfileView view;
  view.resize(600, 300);
  ProfileSeries line{"level", QColor(0, 0, 255), ProfileSeries::Style::kLine, {{0.0, 0.5, 1.0}, {0.03, 0.03, 0.03}}};
  ProfileSeries gap{"gap", QColor(255, 0, 0), ProfileSeries::Style::kLine, {}};
  for (int i = 0; i <= 10; ++i) {
    gap.profile.distance.push_back(0.1 * i);
    gap.profile.height.push_back(i == 5 ? NAN : 0.01);
  }
  view.setSeries({line, gap});
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  // y: 0 .. 30 mm with headroom; x: 0 .. 1 m.
  EXPECT_LT(view.heightRangeMm().first, 0.0);
  EXPECT_GT(view.heightRangeMm().second, 30.0);
  EXPECT_DOUBLE_EQ(view.distanceRange().second, 1.0);
  const QRectF r = view.plotRect();
  EXPECT_DOUBLE_EQ(view.widgetFromPlot(0.0, 0.0).x(), r.left());
  EXPECT_DOUBLE_EQ(view.widgetFromPlot(1.0, 0.0).x(), r.right());
  const QImage shot = view.grab().toImage();
  const QPointF p = view.widgetFromPlot(0.3, 0.03);
  const QColor c(shot.pixel(int(std::round(p.x())), int(std::round(p.y()))));
  EXPECT_GT(c.blue(), 150);
  EXPECT_LT(c.red(), 120);
  // The NaN breaks the red line: nothing red at its middle.
  const QPointF q = view.widgetFromPlot(0.5, 0.01);
  const QColor d(shot.pixel(int(std::round(q.x())), int(std::round(q.y()))));
  EXPECT_FALSE(d.red() > 150 && d.green() < 100) << d.name().toStdString();
  const QPointF q2 = view.widgetFromPlot(0.25, 0.01);
  const QColor d2(shot.pixel(int(std::round(q2.x())), int(std::round(q2.y()))));
  EXPECT_TRUE(d2.red() > 150 && d2.green() < 120) << d2.name().toStdString();
}

// One wheel notch at `pos` with `mods`, as the user turns it.
void wheel(ProfileView& view, const QPointF& pos, int notches, Qt::KeyboardModifiers mods = Qt::NoModifier) {
  QWheelEvent e(pos, view.mapToGlobal(pos.toPoint()), QPoint(), QPoint(0, 120 * notches), Qt::NoButton, mods,
                Qt::NoScrollPhase, false);
  QApplication::sendEvent(&view, &e);
}

void mouse(ProfileView& view, QEvent::Type type, const QPoint& pos, Qt::MouseButtons buttons) {
  QMouseEvent e(type, pos, view.mapToGlobal(pos), type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton, buttons,
                Qt::NoModifier);
  QApplication::sendEvent(&view, &e);
}

TEST(ProfileView, WheelZoomsAboutTheCursorDragPansDoubleClickResets) {
  ProfileView view;
  view.resize(600, 300);
  view.addResult("pose 1", handMadeResult());
  view.setSection({0, 0}, {1, 0});
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  QSignalSpy zoom(&view, &ProfileView::zoomChanged);
  const auto [x0, x1] = view.distanceRange();
  const auto [y0, y1] = view.heightRangeMm();
  EXPECT_FALSE(view.zoomed());

  // Two notches in at the plot point (0.25 m, 10 mm): it stays under the cursor, both
  // spans shrink by 0.8^2.
  const QPointF at = view.widgetFromPlot(0.25, 0.010);
  wheel(view, at, 2);
  EXPECT_TRUE(view.zoomed());
  ASSERT_EQ(zoom.count(), 1);
  EXPECT_TRUE(zoom.at(0).at(0).toBool());
  EXPECT_NEAR(view.distanceRange().second - view.distanceRange().first, 0.64 * (x1 - x0), 1e-9);
  EXPECT_NEAR(view.heightRangeMm().second - view.heightRangeMm().first, 0.64 * (y1 - y0), 1e-9);
  const QPointF still = view.widgetFromPlot(0.25, 0.010);
  EXPECT_NEAR(still.x(), at.x(), 1e-6);
  EXPECT_NEAR(still.y(), at.y(), 1e-6);

  // Ctrl+wheel: the distance only; Shift+wheel: the height only.
  const auto yz = view.heightRangeMm();
  wheel(view, at, -1, Qt::ControlModifier);
  EXPECT_NEAR(view.distanceRange().second - view.distanceRange().first, 0.64 / 0.8 * (x1 - x0), 1e-9);
  EXPECT_EQ(view.heightRangeMm(), yz);
  const auto xz = view.distanceRange();
  wheel(view, at, 1, Qt::ShiftModifier);
  EXPECT_EQ(view.distanceRange(), xz);
  EXPECT_NEAR(view.heightRangeMm().second - view.heightRangeMm().first, 0.8 * (yz.second - yz.first), 1e-9);

  // A left drag of 60 px right and 30 px down moves the data with the mouse.
  const QPoint from = view.plotRect().center().toPoint();
  const auto [dx_m, dy_m] = view.plotFromWidget(from);
  mouse(view, QEvent::MouseButtonPress, from, Qt::LeftButton);
  mouse(view, QEvent::MouseMove, from + QPoint(20, 10), Qt::LeftButton);
  mouse(view, QEvent::MouseMove, from + QPoint(60, 30), Qt::LeftButton);
  mouse(view, QEvent::MouseButtonRelease, from + QPoint(60, 30), Qt::NoButton);
  const QPointF moved = view.widgetFromPlot(dx_m, dy_m);
  EXPECT_NEAR(moved.x(), from.x() + 60, 1e-6);
  EXPECT_NEAR(moved.y(), from.y() + 30, 1e-6);

  // New data for the same section (a live frame) keeps the user's view ...
  const auto kept_x = view.distanceRange();
  view.addResult("pose 1", handMadeResult());
  EXPECT_EQ(view.distanceRange(), kept_x);
  // ... a double-click goes back to the data's ranges.
  mouse(view, QEvent::MouseButtonDblClick, from, Qt::LeftButton);
  EXPECT_FALSE(view.zoomed());
  EXPECT_EQ(view.distanceRange(), std::make_pair(x0, x1));
  EXPECT_EQ(view.heightRangeMm(), std::make_pair(y0, y1));
  ASSERT_EQ(zoom.count(), 2);
  EXPECT_FALSE(zoom.at(1).at(0).toBool());

  // Another section drops the zoom: the old ranges mean nothing on it.
  wheel(view, at, 3);
  EXPECT_TRUE(view.zoomed());
  view.setSection({0, 0}, {0.5, 0});
  EXPECT_FALSE(view.zoomed());
  EXPECT_DOUBLE_EQ(view.distanceRange().second, 0.5);
}

// What the CSV export writes: every shown series, whole, in the legend's order.
TEST(ProfileView, ProfilesAreTheShownSeriesWhole) {
  ProfileView view;
  view.resize(600, 300);
  view.setTruth([](double x, double) { return x > 0.5 ? 0.04 : 0.0; });
  view.addResult("pose 1", handMadeResult());
  view.setSection({0, 0}, {1, 0});
  view.zoomAt(view.widgetFromPlot(0.9, 0.0), 0.1);  // only the end in view: still all written
  const std::vector<NamedProfile> p = view.profiles();
  ASSERT_EQ(p.size(), view.series().size());
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i].name, view.series()[i].name.toStdString());
    EXPECT_EQ(p[i].profile.distance, view.series()[i].profile.distance);
  }
  EXPECT_EQ(p[0].name, "truth");
  EXPECT_EQ(p[0].profile.size(), 1001u);  // 1 mm steps over 1 m
  const std::string csv = profileCsv(p, {0, 0}, {1, 0});
  size_t rows = 0;
  for (const NamedProfile& np : p) rows += np.profile.size();
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), rows + 1);
  EXPECT_NE(csv.find("pose 1 measured,0.600000,0.600000,0.000000,0.040000,"), std::string::npos);
}

// File → Export profile CSV on the demo scene: one row per point of every shown series,
// the truth rows the scene's own height at the written (X, Z); the zoomed profile is
// saved to test-output/ui/profile-zoomed.png to be looked at.
TEST(ProfileView, TheDemosProfileExportsAsCsvAgainstTheTruth) {
  auto w = testing::demoWindow();
  ProfileView* view = w->heightsPanel()->profile();
  ASSERT_TRUE(view->section());
  ASSERT_FALSE(view->series().empty());
  QTemporaryDir dir;
  const QString path = dir.filePath("profile.csv");
  w->exportProfile(path);
  std::ifstream in(path.toStdString());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "series,distance,X,Z,height,sigma");
  const Scene& scene = *w->workspace().scene;
  std::map<std::string, size_t> rows;
  size_t truth_rows = 0, truth_off = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string name, d, x, z, h, sigma;
    std::getline(ss, name, ',');
    std::getline(ss, d, ',');
    std::getline(ss, x, ',');
    std::getline(ss, z, ',');
    std::getline(ss, h, ',');
    std::getline(ss, sigma);
    ++rows[name];
    if (name != "truth") continue;
    ++truth_rows;
    // X, Z rounded to 1 µm: only a point within 1 µm of a box edge may read the other side.
    if (std::abs(std::stod(h) - scene.heightAt(std::stod(x), std::stod(z))) > 1e-6) ++truth_off;
  }
  ASSERT_EQ(rows.size(), view->series().size());
  for (const ProfileSeries& s : view->series()) EXPECT_EQ(rows[s.name.toStdString()], s.profile.size());
  EXPECT_GT(truth_rows, 1000u);
  EXPECT_LE(truth_off, 4u);

  // The window's profile zoomed about the ramp (wheel, as the user does) and the same
  // profile larger, as the guide shows it (docs/images/guide-profile-zoom.png).
  const auto section = *view->section();
  const QPointF ramp = view->widgetFromPlot(0.62, 0.045);
  QWheelEvent notch(ramp, view->mapToGlobal(ramp.toPoint()), QPoint(), QPoint(0, 360), Qt::NoButton, Qt::NoModifier,
                    Qt::NoScrollPhase, false);
  QApplication::sendEvent(view, &notch);
  EXPECT_TRUE(view->zoomed());
  ProfileView large;
  large.resize(900, 360);
  const auto c = w->floor()->latest();
  ASSERT_TRUE(c);
  large.setTruth([&scene](double x, double z) { return scene.heightAt(x, z); });
  large.addResult("current", std::shared_ptr<const FloorResult>(c, &c->result));
  large.setSection(section.first, section.second);
  large.zoomAt(large.widgetFromPlot(0.62, 0.045), 0.5);
  const std::filesystem::path out = std::filesystem::path(FSLAB_BINARY_DIR) / "test-output" / "ui";
  std::filesystem::create_directories(out);
  w->grab().save(QString::fromStdString((out / "profile-zoomed-window.png").string()));
  large.grab().save(QString::fromStdString((out / "profile-zoomed.png").string()));

  // No section: a named failure, not an empty file.
  view->clearSection();
  EXPECT_THROW(w->exportProfile(dir.filePath("none.csv")), InputError);
  EXPECT_FALSE(QFileInfo::exists(dir.filePath("none.csv")));
}

}  // namespace
}  // namespace fslab::ui
