#include "ui/views/profile_view.h"

#include <algorithm>
#include <cmath>

#include <QContextMenuEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>

#include "ui/views/colormap.h"

namespace fslab::ui {
namespace {

// Room for the tick labels and axis titles.
constexpr double kLeft = 62, kTop = 12, kRight = 14, kBottom = 42;

const QColor kPalette[] = {QColor(214, 39, 40), QColor(31, 119, 180), QColor(44, 160, 44),
                           QColor(255, 127, 14), QColor(148, 103, 189), QColor(140, 86, 75)};
const QColor kTruthColor(40, 40, 40);
// One wheel notch (120 eighths of a degree) zooms in by this factor.
constexpr double kZoomPerNotch = 0.8;
// The narrowest view: 1 mm along the section, 0.01 mm in height.
constexpr double kMinDistanceSpan = 1e-3, kMinHeightSpanMm = 1e-2;

void drawMarker(QPainter& p, ProfileSeries::Style style, const QPointF& c, const QColor& color) {
  constexpr double r = 3.5;
  switch (style) {
    case ProfileSeries::Style::kCrosses:
      p.setPen(QPen(color, 1.6));
      p.drawLine(c + QPointF(-r, -r), c + QPointF(r, r));
      p.drawLine(c + QPointF(-r, r), c + QPointF(r, -r));
      break;
    case ProfileSeries::Style::kDots:
      p.setPen(Qt::NoPen);
      p.setBrush(color);
      p.drawEllipse(c, 2.3, 2.3);
      break;
    case ProfileSeries::Style::kSquares:
      p.setPen(QPen(color, 1.4));
      p.setBrush(Qt::NoBrush);
      p.drawRect(QRectF(c.x() - r, c.y() - r, 2 * r, 2 * r));
      break;
    case ProfileSeries::Style::kLine: break;
  }
}

}  // namespace

ProfileView::ProfileView(QWidget* parent) : QWidget(parent) { setAttribute(Qt::WA_OpaquePaintEvent); }

void ProfileView::addResult(const QString& name, std::shared_ptr<const FloorResult> result, QColor color) {
  auto it = std::find_if(sources_.begin(), sources_.end(), [&](const Source& s) { return s.name == name; });
  if (!color.isValid()) {
    color = it != sources_.end() ? it->color : kPalette[next_color_++ % std::size(kPalette)];
  }
  if (it != sources_.end()) {
    *it = Source{name, std::move(result), color};
  } else {
    sources_.push_back(Source{name, std::move(result), color});
  }
  resample();
}

void ProfileView::removeResult(const QString& name) {
  sources_.erase(std::remove_if(sources_.begin(), sources_.end(), [&](const Source& s) { return s.name == name; }),
                 sources_.end());
  resample();
}

void ProfileView::clearResults() {
  sources_.clear();
  next_color_ = 0;
  resample();
}

void ProfileView::setTruth(std::function<double(double, double)> height_at) {
  truth_ = std::move(height_at);
  resample();
}

void ProfileView::setSampling(const ProfileSampling& sampling) {
  sampling_ = sampling;
  resample();
}

void ProfileView::setSection(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  // Another section: the old view means nothing on it.
  if (!section_ || section_->first != a || section_->second != b) setZoomed(false);
  section_ = std::make_pair(a, b);
  resample();
}

void ProfileView::clearSection() {
  section_.reset();
  setZoomed(false);
  resample();
}

void ProfileView::resetZoom() {
  setZoomed(false);
  updateRanges();
  update();
}

void ProfileView::setZoomed(bool on) {
  if (zoomed_ == on) return;
  zoomed_ = on;
  emit zoomChanged(on);
}

std::pair<double, double> ProfileView::plotFromWidget(const QPointF& p) const {
  const QRectF r = plotRect();
  return {x_lo_ + (p.x() - r.left()) / r.width() * (x_hi_ - x_lo_),
          (y_lo_ + (r.bottom() - p.y()) / r.height() * (y_hi_ - y_lo_)) / 1000};
}

void ProfileView::zoomAt(const QPointF& center, double factor, bool distance, bool height) {
  const auto [cx, cy_m] = plotFromWidget(center);
  const double cy = 1000 * cy_m;
  if (distance && (x_hi_ - x_lo_) * factor >= kMinDistanceSpan) {
    x_lo_ = cx + (x_lo_ - cx) * factor;
    x_hi_ = cx + (x_hi_ - cx) * factor;
  }
  if (height && (y_hi_ - y_lo_) * factor >= kMinHeightSpanMm) {
    y_lo_ = cy + (y_lo_ - cy) * factor;
    y_hi_ = cy + (y_hi_ - cy) * factor;
  }
  setZoomed(true);
  update();
}

void ProfileView::panBy(const QPointF& delta) {
  const QRectF r = plotRect();
  const double dx = delta.x() / r.width() * (x_hi_ - x_lo_);
  const double dy = delta.y() / r.height() * (y_hi_ - y_lo_);
  x_lo_ -= dx;
  x_hi_ -= dx;
  y_lo_ += dy;
  y_hi_ += dy;
  setZoomed(true);
  update();
}

void ProfileView::wheelEvent(QWheelEvent* event) {
  const double notches = event->angleDelta().y() / 120.0;
  if (notches == 0) return;
  const Qt::KeyboardModifiers m = event->modifiers();
  zoomAt(event->position(), std::pow(kZoomPerNotch, notches), !(m & Qt::ShiftModifier), !(m & Qt::ControlModifier));
  event->accept();
}

void ProfileView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton && plotRect().contains(event->localPos())) {
    drag_from_ = event->localPos();
    setCursor(Qt::ClosedHandCursor);
  }
}

void ProfileView::mouseMoveEvent(QMouseEvent* event) {
  if (!drag_from_) return;
  panBy(event->localPos() - *drag_from_);
  drag_from_ = event->localPos();
}

void ProfileView::mouseReleaseEvent(QMouseEvent*) {
  drag_from_.reset();
  unsetCursor();
}

void ProfileView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) resetZoom();
}

void ProfileView::contextMenuEvent(QContextMenuEvent* event) {
  QMenu menu(this);
  QAction* reset = menu.addAction(tr("Reset zoom (double-click)"), this, &ProfileView::resetZoom);
  reset->setEnabled(zoomed_);
  QAction* save = menu.addAction(tr("Export profile CSV…"), this, &ProfileView::exportRequested);
  save->setEnabled(!series_.empty());
  menu.exec(event->globalPos());
}

std::vector<NamedProfile> ProfileView::profiles() const {
  std::vector<NamedProfile> out;
  for (const ProfileSeries& s : series_) out.push_back({s.name.toStdString(), s.profile});
  return out;
}

void ProfileView::setSeries(std::vector<ProfileSeries> series) {
  series_ = std::move(series);
  updateRanges();
  update();
}

void ProfileView::resample() {
  std::vector<ProfileSeries> out;
  if (section_) {
    const auto& [a, b] = *section_;
    if (truth_) {
      out.push_back({tr("truth"), kTruthColor, ProfileSeries::Style::kLine,
                     sampleProfile(truth_, a, b, sampling_.truth_step)});
    }
    for (const Source& s : sources_) {
      if (!s.result) continue;
      const FloorResult& r = *s.result;
      double half_width = sampling_.half_width;
      if (half_width <= 0 && r.rect) half_width = 0.5 * r.rect->params().sample * r.rect->psize();
      if (r.grid && sampling_.show_grid) {
        QColor c = s.color;
        c.setAlpha(150);
        out.push_back({s.name + tr(" grid"), c, ProfileSeries::Style::kLine, sampleProfile(*r.grid, a, b, sampling_.step)});
      }
      HeightProfile measured = sampleProfile(r.samples, a, b, half_width, SampleHeight::kMeasured);
      if (!sampling_.show_sigma) measured.sigma.clear();
      out.push_back({s.name + tr(" measured"), s.color, ProfileSeries::Style::kCrosses, std::move(measured)});
      if (sampling_.show_approx && r.rect) {
        const double hr_mm = 1000 * r.rect->params().height_resolution;
        out.push_back({s.name + tr(" disparity × %1 mm").arg(hr_mm, 0, 'g', 3), s.color.darker(170),
                       ProfileSeries::Style::kDots, sampleProfile(r.samples, a, b, half_width, SampleHeight::kApprox)});
      }
    }
  }
  setSeries(std::move(out));
}

void ProfileView::updateRanges() {
  if (zoomed_) return;  // the user's view stays until reset
  x_lo_ = 0;
  x_hi_ = section_ ? (section_->second - section_->first).norm() : 1.0;
  double lo = INFINITY, hi = -INFINITY;
  for (const ProfileSeries& s : series_) {
    for (size_t i = 0; i < s.profile.size(); ++i) {
      x_hi_ = std::max(x_hi_, s.profile.distance[i]);
      const double h = s.profile.height[i];
      if (!std::isfinite(h)) continue;
      const double e = i < s.profile.sigma.size() && std::isfinite(s.profile.sigma[i]) ? s.profile.sigma[i] : 0.0;
      lo = std::min(lo, 1000 * (h - e));
      hi = std::max(hi, 1000 * (h + e));
    }
  }
  if (!(x_hi_ > x_lo_)) x_hi_ = x_lo_ + 1;
  if (lo > hi) lo = hi = 0;
  // The floor (0) always in view; at least 20 mm tall; 8 % headroom.
  lo = std::min(lo, 0.0);
  hi = std::max({hi, 0.0, lo + 20});
  const double pad = 0.08 * (hi - lo);
  y_lo_ = lo - pad;
  y_hi_ = hi + pad;
}

QRectF ProfileView::plotRect() const {
  return QRectF(kLeft, kTop, std::max(1.0, width() - kLeft - kRight), std::max(1.0, height() - kTop - kBottom));
}

QPointF ProfileView::widgetFromPlot(double distance_m, double height_m) const {
  const QRectF r = plotRect();
  return {r.left() + (distance_m - x_lo_) / (x_hi_ - x_lo_) * r.width(),
          r.bottom() - (1000 * height_m - y_lo_) / (y_hi_ - y_lo_) * r.height()};
}

void ProfileView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::white);
  p.setRenderHint(QPainter::Antialiasing, true);
  const QRectF r = plotRect();
  const QFontMetricsF fm(font());
  const QColor text(30, 30, 30), grid(225, 225, 225);

  // Grid lines and ticks: x in m along the section, y in mm.
  const auto xt = niceTicks(x_lo_, x_hi_, std::max(2, int(r.width() / 80)));
  const auto yt = niceTicks(y_lo_, y_hi_, std::max(2, int(r.height() / 40)));
  const int xd = tickDecimals(xt), yd = tickDecimals(yt);
  for (double x : xt) {
    const double px = widgetFromPlot(x, 0).x();
    p.setPen(grid);
    p.drawLine(QPointF(px, r.top()), QPointF(px, r.bottom()));
    p.setPen(text);
    p.drawLine(QPointF(px, r.bottom()), QPointF(px, r.bottom() + 4));
    const QString s = QString::number(x, 'f', xd);
    p.drawText(QPointF(px - fm.horizontalAdvance(s) / 2, r.bottom() + 5 + fm.ascent()), s);
  }
  for (double y : yt) {
    const double py = widgetFromPlot(0, y / 1000).y();
    p.setPen(std::abs(y) < 1e-9 ? QColor(170, 170, 170) : grid);
    p.drawLine(QPointF(r.left(), py), QPointF(r.right(), py));
    p.setPen(text);
    p.drawLine(QPointF(r.left() - 4, py), QPointF(r.left(), py));
    const QString s = QString::number(y, 'f', yd);
    p.drawText(QPointF(r.left() - 7 - fm.horizontalAdvance(s), py + fm.ascent() / 2 - 1), s);
  }
  p.setPen(text);
  p.setBrush(Qt::NoBrush);
  p.drawRect(r);
  drawAxisTitles(p, r, height() - 5, tr("distance along the section A→B (m)"), 14, tr("height (mm)"));

  if (series_.empty()) {
    p.setPen(QColor(120, 120, 120));
    p.drawText(r, Qt::AlignCenter, section_ ? tr("no data along the section") : tr("drag a section on the height map"));
    return;
  }
  p.save();
  p.setClipRect(r.adjusted(-4, -4, 4, 4));
  for (const ProfileSeries& s : series_) {
    if (s.style == ProfileSeries::Style::kLine) {
      QPainterPath path;
      bool open = false;
      for (size_t i = 0; i < s.profile.size(); ++i) {
        if (!std::isfinite(s.profile.height[i])) {
          open = false;
          continue;
        }
        const QPointF q = widgetFromPlot(s.profile.distance[i], s.profile.height[i]);
        if (open) {
          path.lineTo(q);
        } else {
          path.moveTo(q);
          open = true;
        }
      }
      p.setPen(QPen(s.color, 1.5));
      p.setBrush(Qt::NoBrush);
      p.drawPath(path);
    } else {
      drawErrorBars(p, s);
      for (size_t i = 0; i < s.profile.size(); ++i)
        if (std::isfinite(s.profile.height[i]))
          drawMarker(p, s.style, widgetFromPlot(s.profile.distance[i], s.profile.height[i]), s.color);
    }
  }
  p.restore();
  drawLegend(p);
}

void ProfileView::drawErrorBars(QPainter& p, const ProfileSeries& s) const {
  if (s.profile.sigma.size() != s.profile.size()) return;
  QColor c = s.color;
  c.setAlpha(140);
  p.setPen(QPen(c, 1.0));
  constexpr double cap = 2.5;
  for (size_t i = 0; i < s.profile.size(); ++i) {
    const double h = s.profile.height[i], e = s.profile.sigma[i];
    if (!std::isfinite(h) || !std::isfinite(e) || e <= 0) continue;
    const QPointF top = widgetFromPlot(s.profile.distance[i], h + e);
    const QPointF bottom = widgetFromPlot(s.profile.distance[i], h - e);
    p.drawLine(top, bottom);
    p.drawLine(top - QPointF(cap, 0), top + QPointF(cap, 0));
    p.drawLine(bottom - QPointF(cap, 0), bottom + QPointF(cap, 0));
  }
}

void ProfileView::drawLegend(QPainter& p) const {
  QFont f = font();
  f.setPointSizeF(f.pointSizeF() * 0.9);
  p.setFont(f);
  const QFontMetricsF fm(f);
  constexpr double swatch = 22, pad = 6;
  double w = 0;
  for (const ProfileSeries& s : series_) w = std::max(w, fm.horizontalAdvance(s.name));
  const double line = fm.height();
  const QRectF r = plotRect();
  const QRectF box(r.right() - w - swatch - 3 * pad, r.top() + pad, w + swatch + 3 * pad,
                   line * series_.size() + pad);
  p.setPen(QColor(190, 190, 190));
  p.setBrush(QColor(255, 255, 255, 215));
  p.drawRect(box);
  for (size_t i = 0; i < series_.size(); ++i) {
    const ProfileSeries& s = series_[i];
    const double y = box.top() + pad / 2 + (i + 0.5) * line;
    const QPointF c(box.left() + pad + swatch / 2, y);
    if (s.style == ProfileSeries::Style::kLine) {
      p.setPen(QPen(s.color, 1.6));
      p.drawLine(c - QPointF(swatch / 2, 0), c + QPointF(swatch / 2, 0));
    } else {
      if (!s.profile.sigma.empty()) {  // the error bar's sign beside the marker
        p.setPen(QPen(s.color, 1.0));
        p.drawLine(c - QPointF(0, line / 2 - 1), c + QPointF(0, line / 2 - 1));
      }
      drawMarker(p, s.style, c, s.color);
    }
    p.setPen(QColor(30, 30, 30));
    p.drawText(QPointF(box.left() + 2 * pad + swatch, y + fm.ascent() / 2 - 1), s.name);
  }
  p.setFont(font());
}

}  // namespace fslab::ui
