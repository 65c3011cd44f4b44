#include "ui/views/height_map_view.h"

#include <algorithm>
#include <cmath>

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QToolTip>


namespace fslab::ui {
namespace {

// Room around the map: Z ticks at the left, X ticks below, the colour bar at the right.
constexpr double kLeft = 52, kTop = 12, kBottom = 40, kRight = 96;

QPolygonF polygonOf(const std::array<Eigen::Vector2d, 4>& corners, const HeightMapView& view) {
  QPolygonF poly;
  for (const Eigen::Vector2d& c : corners) poly << view.widgetFromWorld(c);
  return poly;
}

}  // namespace

HeightMapView::HeightMapView(QWidget* parent) : QWidget(parent) {
  qRegisterMetaType<Eigen::Vector2d>();
  setMouseTracking(true);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void HeightMapView::setGrid(const HeightGrid& grid) {
  grid_ = grid;
  frame_ = gridFrame(grid_);
  std::vector<double> means;
  double sigma_max = 0;
  for (const HeightCell& c : grid_.cells) {
    if (c.count == 0) continue;
    means.push_back(c.mean);
    if (std::isfinite(c.sigma)) sigma_max = std::max(sigma_max, c.sigma);
  }
  range_ = fixed_range_ ? *fixed_range_ : rangeOf(means, 0.01, 0.02);
  sigma_range_ = {0.0, std::max(0.001, std::ceil(sigma_max * 1000 - 1e-9) / 1000)};
  if (hasGrid()) {
    lo_ = Eigen::Vector2d::Constant(INFINITY);
    hi_ = Eigen::Vector2d::Constant(-INFINITY);
    const int n = static_cast<int>(grid_.cells.size());
    for (int k : {0, grid_.cols - 1, n - grid_.cols, n - 1})
      for (const Eigen::Vector2d& c : cellCorners(grid_, frame_, k)) {
        lo_ = lo_.cwiseMin(c);
        hi_ = hi_.cwiseMax(c);
      }
  }
  updateMapping();
  update();
}

void HeightMapView::clear() { setGrid(HeightGrid{}); }

void HeightMapView::setColorRange(const std::optional<ColorRange>& range) {
  fixed_range_ = range;
  setGrid(grid_);
}

void HeightMapView::setLayer(HeightMapLayer layer) {
  layer_ = layer;
  update();
}

QColor HeightMapView::cellColor(const HeightCell& c) const {
  return layer_ == HeightMapLayer::kSigma ? sigma_range_.colorOf(c.sigma) : range_.colorOf(c.mean);
}

void HeightMapView::setSection(const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& section) {
  section_ = section;
  update();
}

QRectF HeightMapView::plotRect() const {
  return QRectF(kLeft, kTop, std::max(1.0, width() - kLeft - kRight), std::max(1.0, height() - kTop - kBottom));
}

void HeightMapView::updateMapping() {
  if (!hasGrid()) return;
  mapping_.fit(lo_, hi_, plotRect().size());
}

QPointF HeightMapView::widgetFromWorld(const Eigen::Vector2d& xz) const {
  return mapping_.widgetFromWorld(xz, plotRect().center());
}

Eigen::Vector2d HeightMapView::worldFromWidget(const QPointF& p) const {
  return mapping_.worldFromWidget(p, plotRect().center());
}

QString HeightMapView::describe(const QPointF& p) const {
  if (!hasGrid()) return {};
  const Eigen::Vector2d xz = worldFromWidget(p);
  const int k = cellIndexAt(grid_, frame_, xz);
  QString s = QString("X %1 m  Z %2 m").arg(xz.x(), 0, 'f', 3).arg(xz.y(), 0, 'f', 3);
  if (k < 0) return s + "  (outside the grid)";
  const HeightCell& c = grid_.cells[k];
  if (c.count == 0) return s + "  no data";
  return s + QString("  %1 ± %2 mm  (%3 samples, std %4 mm)")
                 .arg(1000 * c.mean, 0, 'f', 1)
                 .arg(1000 * c.sigma, 0, 'f', 1)
                 .arg(c.count)
                 .arg(1000 * c.std, 0, 'f', 1);
}

void HeightMapView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  updateMapping();
}

void HeightMapView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  if (!hasGrid()) {
    p.setPen(palette().color(QPalette::WindowText));
    p.drawText(rect(), Qt::AlignCenter, tr("no height grid"));
    return;
  }
  // The grid's outline, hatched: what shows through is a cell without data.
  const int n = static_cast<int>(grid_.cells.size());
  std::array<Eigen::Vector2d, 4> outline = {cellCorners(grid_, frame_, 0)[0],
                                            cellCorners(grid_, frame_, grid_.cols - 1)[1],
                                            cellCorners(grid_, frame_, n - 1)[2],
                                            cellCorners(grid_, frame_, n - grid_.cols)[3]};
  const QPolygonF area = polygonOf(outline, *this);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(235, 235, 235));
  p.drawPolygon(area);
  p.setBrush(QBrush(QColor(170, 170, 170), Qt::BDiagPattern));
  p.drawPolygon(area);

  // Cells: solid, unantialiased, so a cell's pixels are exactly colorFor(its height).
  p.setRenderHint(QPainter::Antialiasing, false);
  for (int k = 0; k < n; ++k) {
    const HeightCell& c = grid_.cells[k];
    if (c.count == 0) continue;
    p.setBrush(cellColor(c));
    p.drawPolygon(polygonOf(cellCorners(grid_, frame_, k), *this));
  }
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(QColor(90, 90, 90), 1));
  p.drawPolygon(area);

  if (section_) {
    const QPointF a = widgetFromWorld(section_->first), b = widgetFromWorld(section_->second);
    p.setPen(QPen(Qt::black, 4, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(a, b);
    p.setPen(QPen(Qt::white, 2, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(a, b);
    p.setBrush(Qt::white);
    p.setPen(QPen(Qt::black, 1));
    p.drawEllipse(a, 4, 4);
    p.drawEllipse(b, 4, 4);
    QFont f = font();
    f.setBold(true);
    p.setFont(f);
    const QPointF off(6, -6);
    p.setPen(Qt::black);
    p.drawText(a + off, "A");
    p.drawText(b + off, "B");
    p.setFont(font());
  }
  drawAxes(p);
  drawColorBar(p);
}

void HeightMapView::drawAxes(QPainter& p) const {
  const QRectF r = plotRect();
  const QColor text = palette().color(QPalette::WindowText);
  p.setPen(text);
  const QFontMetricsF fm(font());
  const Eigen::Vector2d w_lo = worldFromWidget(r.topLeft()), w_hi = worldFromWidget(r.bottomRight());
  // X along the bottom, Z along the left; ticks over the whole plot rectangle.
  const auto xt = niceTicks(w_lo.x(), w_hi.x(), std::max(2, int(r.width() / 70)));
  const auto zt = niceTicks(w_lo.y(), w_hi.y(), std::max(2, int(r.height() / 45)));
  const int xd = tickDecimals(xt), zd = tickDecimals(zt);
  for (double x : xt) {
    const double px = widgetFromWorld({x, 0}).x();
    p.drawLine(QPointF(px, r.bottom()), QPointF(px, r.bottom() + 4));
    const QString s = QString::number(x, 'f', xd);
    p.drawText(QPointF(px - fm.horizontalAdvance(s) / 2, r.bottom() + 4 + fm.ascent()), s);
  }
  for (double z : zt) {
    const double py = widgetFromWorld({0, z}).y();
    p.drawLine(QPointF(r.left() - 4, py), QPointF(r.left(), py));
    const QString s = QString::number(z, 'f', zd);
    p.drawText(QPointF(r.left() - 6 - fm.horizontalAdvance(s), py + fm.ascent() / 2 - 1), s);
  }
  drawAxisTitles(p, r, height() - 4, tr("X (m)"), 12, tr("Z (m)"));
}

void HeightMapView::drawColorBar(QPainter& p) const {
  const QRectF r = plotRect();
  const QFontMetricsF fm(font());
  const QRectF bar(r.right() + 18, r.top() + fm.height() + 6, 16, std::max(10.0, r.height() - fm.height() - 6));
  p.setRenderHint(QPainter::Antialiasing, false);
  for (int y = 0; y < int(bar.height()); ++y) {
    p.setPen(colorFor(1.0 - (y + 0.5) / bar.height()));
    p.drawLine(QPointF(bar.left(), bar.top() + y), QPointF(bar.right() - 1, bar.top() + y));
  }
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setPen(palette().color(QPalette::WindowText));
  p.setBrush(Qt::NoBrush);
  p.drawRect(bar);
  const bool sigma = layer_ == HeightMapLayer::kSigma;
  const ColorRange& range = sigma ? sigma_range_ : range_;
  const QString title = sigma ? tr("σ (mm)") : tr("height (mm)");
  p.drawText(QPointF(std::min(bar.left() - 8, width() - fm.horizontalAdvance(title) - 2), r.top() + fm.ascent()), title);
  for (double mm : niceTicks(1000 * range.lo, 1000 * range.hi, std::max(2, int(bar.height() / 35)))) {
    const double t = range.normalized(mm / 1000);
    const double y = bar.bottom() - t * bar.height();
    p.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + 4, y));
    p.drawText(QPointF(bar.right() + 6, y + fm.ascent() / 2 - 1), QString::number(mm, 'f', 0));
  }
}

void HeightMapView::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || !hasGrid() || !plotRect().contains(event->localPos())) {
    QWidget::mousePressEvent(event);
    return;
  }
  const Eigen::Vector2d a = worldFromWidget(event->localPos());
  section_ = std::make_pair(a, a);
  dragging_ = true;
  update();
}

void HeightMapView::mouseMoveEvent(QMouseEvent* event) {
  if (hasGrid()) {
    const Eigen::Vector2d xz = worldFromWidget(event->localPos());
    const int k = cellIndexAt(grid_, frame_, xz);
    const double h = k >= 0 && grid_.cells[k].count > 0 ? grid_.cells[k].mean : NAN;
    emit hovered(xz.x(), xz.y(), h);
    if (plotRect().contains(event->localPos()))
      QToolTip::showText(event->globalPos(), describe(event->localPos()), this);
    else
      QToolTip::hideText();
  }
  if (dragging_ && (event->buttons() & Qt::LeftButton)) {
    section_->second = worldFromWidget(event->localPos());
    update();
    if (section_->second != section_->first) emit sectionChanged(section_->first, section_->second);
  }
}

void HeightMapView::mouseReleaseEvent(QMouseEvent* event) {
  if (!dragging_ || event->button() != Qt::LeftButton) {
    QWidget::mouseReleaseEvent(event);
    return;
  }
  dragging_ = false;
  section_->second = worldFromWidget(event->localPos());
  if (section_->second == section_->first) {
    section_.reset();  // a click, not a drag: no section
  } else {
    emit sectionChanged(section_->first, section_->second);
  }
  update();
}

void HeightMapView::leaveEvent(QEvent* event) {
  QToolTip::hideText();
  QWidget::leaveEvent(event);
}

}  // namespace fslab::ui
