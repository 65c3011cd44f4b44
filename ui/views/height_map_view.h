// A top-view heat map of the world-grid heights (core HeightGrid, the `--grid-out` map):
// each cell with samples filled with colorFor() of its mean height (ui/views/colormap.h, the
// map the 3D surface uses), cells without data left transparent over a hatched target
// area, a colour bar in mm at the right, X and Z ticks in metres. The sigma layer
// (setLayer) colours each cell by its sigma instead (HeightCell::sigma, the uncertainty
// of its mean, from 0 up), with its own colour bar.
//
// Orientation as TargetAreaView: seen from above, world +X to the right, world +Z down
// the widget (so -Z is up and the picture is not mirrored). Mapping (TopViewMapping,
// ui/views/top_view_mapping.h, shared with the target-area view), fixed by the grid
// and the widget size (recomputed on resize and setGrid):
//   widget = plotRect().center() + scale() * ((X, Z) - viewCenter())
//   scale() = min(plotRect().width / extent X, plotRect().height / extent Z) px per m,
//   extent and viewCenter() = the bounding box of the grid's outer corners.
//
// Mouse: hovering shows X, Z and the cell's height in a tooltip and emits hovered();
// dragging with the left button draws a section from the press point to the cursor and
// emits sectionChanged(a, b) on every move step and on release (world (X, Z), m), so a
// ProfileView connected to it follows the drag.
#pragma once

#include <optional>
#include <utility>

#include <Eigen/Core>
#include <QRectF>
#include <QString>
#include <QWidget>

#include "core/floor/heights.h"
#include "core/floor/profile.h"
#include "ui/views/colormap.h"
#include "ui/views/top_view_mapping.h"

namespace fslab::ui {

// What the cells' colours show.
enum class HeightMapLayer { kHeight, kSigma };

class HeightMapView : public QWidget {
  Q_OBJECT

 public:
  explicit HeightMapView(QWidget* parent = nullptr);

  // Shows `grid`; the colour range follows its cell means (rangeOf, whole cm, at least
  // 2 cm wide) unless setColorRange() fixed one. An empty grid clears the view.
  void setGrid(const HeightGrid& grid);
  void clear();
  const HeightGrid& grid() const { return grid_; }
  bool hasGrid() const { return !grid_.cells.empty(); }

  // Heights in metres; nullopt: automatic (above).
  void setColorRange(const std::optional<ColorRange>& range);
  ColorRange colorRange() const { return range_; }

  void setLayer(HeightMapLayer layer);
  HeightMapLayer layer() const { return layer_; }
  // The sigma layer's range: 0 to its largest cell sigma, whole mm, at least 1 mm.
  ColorRange sigmaRange() const { return sigma_range_; }
  // A cell's colour in the current layer.
  QColor cellColor(const HeightCell& cell) const;

  // Shows a section without emitting sectionChanged(); nullopt hides it.
  void setSection(const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& section);
  const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& section() const { return section_; }

  // The mapping of the top of this file.
  QRectF plotRect() const;
  double scale() const { return mapping_.scale; }
  const Eigen::Vector2d& viewCenter() const { return mapping_.center; }
  QPointF widgetFromWorld(const Eigen::Vector2d& xz) const;
  Eigen::Vector2d worldFromWidget(const QPointF& p) const;
  // The text the tooltip shows for a widget point ("X -0.900 m  Z -1.400 m  149.8 mm").
  QString describe(const QPointF& p) const;

  QSize sizeHint() const override { return {600, 420}; }
  QSize minimumSizeHint() const override { return {240, 180}; }

 signals:
  void sectionChanged(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
  // Under the cursor: world (X, Z) and the cell's mean height (m), NaN without data.
  void hovered(double x, double z, double height);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void updateMapping();
  void drawColorBar(class QPainter& p) const;
  void drawAxes(class QPainter& p) const;

  HeightGrid grid_;
  HeightGridFrame frame_;
  std::optional<ColorRange> fixed_range_;
  ColorRange range_, sigma_range_{0.0, 0.001};
  HeightMapLayer layer_ = HeightMapLayer::kHeight;
  std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> section_;
  TopViewMapping mapping_{1.0, Eigen::Vector2d::Zero()};
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();  // grid bounding box
  bool dragging_ = false;
};

}  // namespace fslab::ui

Q_DECLARE_METATYPE(Eigen::Vector2d)
