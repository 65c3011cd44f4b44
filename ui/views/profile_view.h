// A height profile along a section of the floor, as the floor-plane rectification paper, Figs. 11 and 12: x = the
// distance along the section from its start A (m), y = height (mm). Each floor result
// (one per pose) is a named source drawn in its own colour:
//   "<name> measured"                 the samples' ray-intersection heights (IV.B), crosses
//                                     with +-1 sigma error bars (FloorSample::sigma)
//   "<name> grid"                     the world-grid cell means under the section, a line
//                                     (only when the result has a grid)
//   "<name> disparity × <hr> mm"      the same samples' disparity × height_resolution, dots
// and, when a truth function is set (demo scenes: Scene::heightAt), "truth" as a
// solid dark line. The values come from core sampleProfile() (core/floor/profile.h); the
// view only draws them. setSeries() instead shows any series given as plain data.
//
// Feed: addResult(name, result) for each pose, setTruth(...), then setSection(a, b) —
// the slot HeightMapView::sectionChanged connects to.
//
// Zoom and pan: the wheel zooms about the cursor (both axes; Ctrl+wheel the distance only,
// Shift+wheel the height only), a left drag pans, a double-click (or resetZoom(), or the
// context menu) goes back to the ranges that fit the data. A zoomed view keeps its ranges
// while new results arrive (a live source), until reset. The context menu also asks for
// the shown profile as CSV (exportRequested(); profiles() is what is written).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <QColor>
#include <QRectF>
#include <QString>
#include <QWidget>

#include "core/floor/floor_pipeline.h"
#include "core/floor/profile.h"

namespace fslab::ui {

struct ProfileSeries {
  enum class Style { kLine, kCrosses, kDots, kSquares };
  QString name;  // the legend's text
  QColor color;
  Style style = Style::kLine;
  HeightProfile profile;  // distance m, height m (NaN: a gap)
};

// How the view samples its sources along the section.
struct ProfileSampling {
  double step = 0.005;        // m between grid-profile points
  double truth_step = 0.001;  // m between truth points (edges stay sharp)
  // m either side of the section within which samples count; <= 0: half the result's
  // sample spacing on the floor (0.5 * sample * psize), one sample row wide.
  double half_width = 0;
  bool show_grid = true;
  bool show_approx = true;
  bool show_sigma = true;  // error bars on the measured samples
};

class ProfileView : public QWidget {
  Q_OBJECT

 public:
  explicit ProfileView(QWidget* parent = nullptr);

  // Adds the source `name` (replacing one of that name). An invalid colour picks the next
  // of the palette (red, blue, green, orange, purple, ...).
  void addResult(const QString& name, std::shared_ptr<const FloorResult> result, QColor color = {});
  void removeResult(const QString& name);
  void clearResults();
  // The true height at (X, Z) in metres; an empty function removes the truth curve.
  void setTruth(std::function<double(double x, double z)> height_at);
  void setSampling(const ProfileSampling& sampling);
  const ProfileSampling& sampling() const { return sampling_; }

  // Replaces the sampled series with these (until the next setSection / add / remove).
  void setSeries(std::vector<ProfileSeries> series);
  const std::vector<ProfileSeries>& series() const { return series_; }
  const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& section() const { return section_; }

  // Plot area and its mapping (distance m, height m) -> widget pixels.
  QRectF plotRect() const;
  QPointF widgetFromPlot(double distance_m, double height_m) const;
  // The axes' ranges: x in m, y in mm.
  std::pair<double, double> distanceRange() const { return {x_lo_, x_hi_}; }
  std::pair<double, double> heightRangeMm() const { return {y_lo_, y_hi_}; }
  // The plot point (distance m, height m) under a widget pixel.
  std::pair<double, double> plotFromWidget(const QPointF& p) const;
  // Zooms by `factor` (< 1: in) about the plot point under `center`, on the axes asked for.
  void zoomAt(const QPointF& center, double factor, bool distance = true, bool height = true);
  // Moves the view by a widget-pixel offset (a drag of `delta` moves the data with it).
  void panBy(const QPointF& delta);
  bool zoomed() const { return zoomed_; }

  // The shown series as plain data, in the legend's order (the whole series, not only the
  // part in view): what the CSV export writes.
  std::vector<NamedProfile> profiles() const;

  QSize sizeHint() const override { return {600, 300}; }
  QSize minimumSizeHint() const override { return {300, 160}; }

 public slots:
  // The section from a to b, world (X, Z) in metres; resamples every source.
  void setSection(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
  void clearSection();
  // Back to the ranges that fit the data.
  void resetZoom();

 signals:
  void zoomChanged(bool zoomed);
  // The user asked (context menu) to save the shown profile as CSV.
  void exportRequested();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;

 private:
  struct Source {
    QString name;
    std::shared_ptr<const FloorResult> result;
    QColor color;
  };
  void resample();
  void updateRanges();
  void drawLegend(class QPainter& p) const;
  void drawErrorBars(class QPainter& p, const ProfileSeries& s) const;
  void setZoomed(bool on);

  std::vector<Source> sources_;
  std::function<double(double, double)> truth_;
  ProfileSampling sampling_;
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> section_;
  std::vector<ProfileSeries> series_;
  int next_color_ = 0;
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = -10, y_hi_ = 10;  // m, mm
  bool zoomed_ = false;               // the ranges are the user's, not the data's
  std::optional<QPointF> drag_from_;  // a pan in progress: the last mouse position
};

}  // namespace fslab::ui
