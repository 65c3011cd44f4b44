// The heights' uncertainty and warnings in the app, on the real floor pipeline's result
// for the built-in floor scene: the map's sigma layer colours each cell by its sigma, the
// profile's measured samples carry their +-1 sigma error bars, and a frame that matches
// nothing lists its low_match warning in amber above the map (the objects panel likewise).
// The widgets are saved as PNGs under the build folder for a look.
#include <cmath>
#include <filesystem>
#include <optional>

#include <QComboBox>
#include <QLabel>
#include <QTest>
#include <gtest/gtest.h>

#include "core/floor/floor_pipeline.h"
#include "core/floor/floor_warnings.h"
#include "core/floor/profile.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "ui/floor/floor_controller.h"
#include "ui/views/height_map_view.h"
#include "ui/floor/heights_panel.h"
#include "ui/objects/objects_controller.h"
#include "ui/objects/objects_panel.h"
#include "ui/views/profile_view.h"

namespace fslab::ui {
namespace {

void save(QWidget* w, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(FSLAB_BINARY_DIR) / "test-output";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(w->grab().save(QString::fromStdString((dir / name).string())));
}

// The floor scene measured as the app does (dense, with the grid), with its warnings;
// `flat_right` replaces the right image by a flat grey one, which matches nowhere.
std::shared_ptr<const FloorComputation> compute(const RenderedScene& r, bool flat_right) {
  auto c = std::make_shared<FloorComputation>();
  c->params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  FloorPipeline pipeline;
  pipeline.configure(r.rig.left(), r.rig.right(), c->params);
  const cv::Mat right = flat_right ? cv::Mat(r.right.size(), CV_8U, cv::Scalar(128)) : r.right;
  c->result = pipeline.process(r.left, right, {.dense = true, .grid = true});
  c->warnings = floorWarnings(c->result, c->params, std::nullopt, std::nullopt);
  return c;
}

class HeightsSigmaTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // With sensor noise, as a camera has.
    Scene scene = builtinScene("floor");
    scene.noise_sigma = 1.5;
    rendered = new RenderedScene(renderScene(scene));
    good = compute(*rendered, false);
    ASSERT_TRUE(good->result.grid);
  }
  static void TearDownTestSuite() {
    delete rendered;
    rendered = nullptr;
    good.reset();
  }
  void SetUp() override {
    panel.resize(1200, 520);
    panel.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  }

  static RenderedScene* rendered;
  static std::shared_ptr<const FloorComputation> good;
  HeightsPanel panel;
};
RenderedScene* HeightsSigmaTest::rendered = nullptr;
std::shared_ptr<const FloorComputation> HeightsSigmaTest::good;

TEST_F(HeightsSigmaTest, SigmaLayerColoursEachCellByItsSigma) {
  panel.showComputation(good);
  HeightMapView* map = panel.heightMap();
  ASSERT_EQ(map->layer(), HeightMapLayer::kHeight);
  panel.layerBox()->setCurrentIndex(1);
  ASSERT_EQ(map->layer(), HeightMapLayer::kSigma);
  const ColorRange range = map->sigmaRange();
  EXPECT_EQ(range.lo, 0.0);
  const HeightGrid& g = *good->result.grid;
  double sigma_max = 0;
  for (const HeightCell& c : g.cells)
    if (c.count > 0) sigma_max = std::max(sigma_max, c.sigma);
  EXPECT_GE(range.hi, sigma_max);
  EXPECT_LT(range.hi, sigma_max + 0.001 + 1e-9);
  QTest::qWait(20);
  const QImage shot = map->grab().toImage();
  const HeightGridFrame f = gridFrame(g);
  int checked = 0, differs = 0;
  // Near (Z -0.2) and far (Z -1.8) floor, box-a's top, the step.
  for (const Eigen::Vector2d& xz : {Eigen::Vector2d(-0.6, -0.2), Eigen::Vector2d(-0.6, -1.8),
                                   Eigen::Vector2d(-0.90, -1.40), Eigen::Vector2d(-0.35, -0.70)}) {
    const int k = cellIndexAt(g, f, xz);
    ASSERT_GE(k, 0);
    const HeightCell& c = g.cells[k];
    ASSERT_GT(c.count, 0);
    EXPECT_GT(c.sigma, 0.0);
    const QPointF p = map->widgetFromWorld(c.center_xz);
    const QColor got(shot.pixel(int(p.x()), int(p.y())));
    EXPECT_EQ(got, range.colorOf(c.sigma)) << "cell at " << xz.transpose();
    differs += got != map->colorRange().colorOf(c.mean);
    ++checked;
  }
  EXPECT_EQ(checked, 4);
  EXPECT_GE(differs, 3);  // not the height layer's colours
  // The layer is not uniform: on this rig the near floor's sigma is the larger one
  // (heights_test's HonestNearAndFar: its errors are larger too).
  EXPECT_GT(g.cells[cellIndexAt(g, f, {-0.6, -0.2})].sigma, 2 * g.cells[cellIndexAt(g, f, {-0.6, -1.8})].sigma);
  EXPECT_TRUE(map->describe(map->widgetFromWorld({-0.90, -1.40})).contains(" ± ")) ;
  save(map, "height_map_sigma.png");
  panel.layerBox()->setCurrentIndex(0);
  EXPECT_EQ(map->layer(), HeightMapLayer::kHeight);
}

TEST_F(HeightsSigmaTest, ProfileSamplesCarryTheirSigmaAsErrorBars) {
  panel.showComputation(good);
  ProfileView* profile = panel.profile();
  // A section across the near floor, whose sigma (about 1.7 mm) is long enough on the
  // plot's 20 mm minimum range to tell a bar from its marker.
  const Eigen::Vector2d a(-1.1, -0.25), b(0.3, -0.25);
  profile->setSection(a, b);
  // Without the grid's line, which can cover a short bar's few pixels.
  ProfileSampling sampling = profile->sampling();
  sampling.show_grid = false;
  profile->setSampling(sampling);
  // A copy: changing the sampling below replaces the view's series.
  std::optional<ProfileSeries> measured;
  for (const ProfileSeries& s : profile->series())
    if (s.name == "current measured") measured = s;
  ASSERT_TRUE(measured.has_value());
  const HeightProfile want = sampleProfile(good->result.samples, a, b,
                                           0.5 * good->params.sample * good->result.rect->psize(),
                                           SampleHeight::kMeasured);
  ASSERT_GT(want.size(), 5u);
  ASSERT_EQ(measured->profile.sigma, want.sigma);
  for (double s : measured->profile.sigma) EXPECT_GT(s, 0.0);
  // Each bar: the pixels along the sample's column between the bar's end and the marker
  // are the series' colour (reddish) with the bars, and not without them. Positions are
  // taken from each drawing's own plot ranges (the bars widen the height axis).
  auto reddish = [](QRgb c) { return qRed(c) > qGreen(c) + 25 && qRed(c) > qBlue(c) + 25; };
  auto barPixels = [&](const QImage& shot, size_t i, int* long_bar) {
    const double d = measured->profile.distance[i], h = measured->profile.height[i], e = measured->profile.sigma[i];
    const QPointF top = profile->widgetFromPlot(d, h + e), mid = profile->widgetFromPlot(d, h);
    *long_bar = mid.y() - top.y() >= 8;  // shorter ones are hard to tell from the marker
    int drawn = 0;
    // An antialiased 1 px line at a fractional x shares itself between two columns.
    const int x = int(std::floor(top.x()));
    for (int y = int(std::ceil(top.y())) + 1; y < int(mid.y()) - 5; ++y)
      drawn += reddish(shot.pixel(x, y)) || reddish(shot.pixel(x + 1, y));
    return drawn;
  };
  QTest::qWait(20);
  const QImage with_bars = profile->grab().toImage();
  save(profile, "profile_error_bars.png");
  int bars = 0, long_bars = 0;
  for (size_t i = 0; i < measured->profile.size(); ++i) {
    int long_bar = 0;
    const int drawn = barPixels(with_bars, i, &long_bar);
    if (!long_bar) continue;
    ++long_bars;
    bars += drawn > 0;
  }
  EXPECT_GT(long_bars, 10);
  EXPECT_EQ(bars, long_bars);
  ProfileSampling no_bars = profile->sampling();
  no_bars.show_sigma = false;
  profile->setSampling(no_bars);
  const QImage without = profile->grab().toImage();
  int drawn_without = 0;
  for (size_t i = 0; i < measured->profile.size(); ++i) {
    int long_bar = 0;
    drawn_without += barPixels(without, i, &long_bar);
  }
  EXPECT_EQ(drawn_without, 0);
  no_bars.show_sigma = true;
  profile->setSampling(no_bars);
}

TEST_F(HeightsSigmaTest, AFrameThatMatchesNothingIsAmberWithItsWarning) {
  panel.showComputation(good);
  EXPECT_TRUE(good->warnings.empty());
  EXPECT_EQ(panel.warningsText(), QString());
  const auto flat = compute(*rendered, true);
  ASSERT_EQ(flat->warnings.size(), 1u);
  panel.showComputation(flat);
  EXPECT_TRUE(panel.warningsText().contains("low_match: 0/")) << panel.warningsText().toStdString();
  QLabel* label = nullptr;
  for (QLabel* l : panel.findChildren<QLabel*>())
    if (l->text() == panel.warningsText()) label = l;
  ASSERT_NE(label, nullptr);
  QTest::qWait(20);
  const QImage shot = label->grab().toImage();
  EXPECT_EQ(QColor(shot.pixel(2, 2)), QColor(0xff, 0xbf, 0x00));  // amber
  EXPECT_TRUE(FloorController::statusLine(*flat).contains("1 warning")) << FloorController::statusLine(*flat).toStdString();
  save(&panel, "heights_panel_warning.png");
  // The next ordinary frame clears it.
  panel.showComputation(good);
  EXPECT_EQ(panel.warningsText(), QString());
  EXPECT_TRUE(label->isHidden());
}

TEST(ObjectsPanelWarnings, ShowsTheComputationsWarningsInAmber) {
  ObjectsPanel panel;
  panel.resize(900, 400);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  auto c = std::make_shared<ObjectsComputation>();
  c->warnings = {{"low_match", "0.0 % of the seen pixels matched (below 10.0 %)", std::nullopt}};
  panel.showResult(c);
  EXPECT_TRUE(panel.warningsText().contains("low_match: 0.0 %")) << panel.warningsText().toStdString();
  save(&panel, "objects_panel_warning.png");
  panel.showResult(std::make_shared<ObjectsComputation>());
  EXPECT_EQ(panel.warningsText(), QString());
}

}  // namespace
}  // namespace fslab::ui
