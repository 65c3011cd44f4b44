#include "ui/views/target_area_view.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <QMouseEvent>
#include <QPainter>

#include "ui/views/overlays.h"

namespace fslab::ui {
namespace {

constexpr double kHandlePx = 7.0;
constexpr double kRotateOffsetPx = 18.0;  // rotation handle beyond the area's edge
constexpr double kMinSide = 0.05;  // m: the smallest width or length a drag makes

Eigen::Vector2d xz(const Eigen::Vector3d& p) { return {p.x(), p.z()}; }

// The area's unit axes on the floor as (X, Z): across (width) and along (length).
void axes(const TargetArea& a, Eigen::Vector2d* across, Eigen::Vector2d* along) {
  const double th = a.direction_deg * std::numbers::pi / 180.0;
  *along = {std::sin(th), std::cos(th)};
  *across = {std::cos(th), -std::sin(th)};
}

}  // namespace

TargetAreaView::TargetAreaView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setToolTip(tr("Top view of the floor (+X right, -Z up). Drag the target area to move it, "
                "a corner handle to resize it."));
}

void TargetAreaView::setRig(const Rig& rig) {
  cameras_.clear();
  for (const RigCamera& c : rig.cameras) {
    if (c.pose) cameras_.push_back(xz(c.pose->worldFromCam(Eigen::Vector3d::Zero())));
  }
  fitted_ = false;
  fitView();
}

void TargetAreaView::setTargetArea(const std::optional<TargetArea>& area) {
  area_ = area;
  if (!fitted_) fitView();
  update();
}

void TargetAreaView::fitView() {
  std::vector<Eigen::Vector2d> pts = cameras_;
  if (area_) {
    for (const Eigen::Vector3d& c : targetAreaCorners(*area_)) pts.push_back(xz(c));
  }
  if (pts.empty()) return;
  Eigen::Vector2d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Twice the content's extent (at least 1 m): room to drag the area around.
  const Eigen::Vector2d mid = (lo + hi) / 2;
  const Eigen::Vector2d half = (hi - lo).cwiseMax(Eigen::Vector2d(0.5, 0.5));
  mapping_.fit(mid - half, mid + half, QSizeF(width(), height()));
  fitted_ = area_.has_value();
  update();
}

QPointF TargetAreaView::widgetFromFloor(double x, double z) const {
  return mapping_.widgetFromWorld(Eigen::Vector2d(x, z), QPointF(width() / 2.0, height() / 2.0));
}

Eigen::Vector2d TargetAreaView::floorFromWidget(const QPointF& p) const {
  return mapping_.worldFromWidget(p, QPointF(width() / 2.0, height() / 2.0));
}

std::vector<QPointF> TargetAreaView::cornerHandles() const {
  std::vector<QPointF> out;
  if (!area_) return out;
  for (const Eigen::Vector3d& c : targetAreaCorners(*area_)) out.push_back(widgetFromFloor(c.x(), c.z()));
  return out;
}

QPointF TargetAreaView::rotationHandle() const {
  if (!area_) return {};
  Eigen::Vector2d across, along;
  axes(*area_, &across, &along);
  const Eigen::Vector2d h = xz(area_->center) + along * (area_->length / 2 + kRotateOffsetPx / mapping_.scale);
  return widgetFromFloor(h.x(), h.y());
}

bool TargetAreaView::insideArea(const Eigen::Vector2d& p) const {
  if (!area_) return false;
  Eigen::Vector2d across, along;
  axes(*area_, &across, &along);
  const Eigen::Vector2d d = p - xz(area_->center);
  return std::abs(d.dot(across)) <= area_->width / 2 && std::abs(d.dot(along)) <= area_->length / 2;
}

void TargetAreaView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(28, 30, 34));
  p.setRenderHint(QPainter::Antialiasing, true);
  // 0.5 m grid; the world axes through the origin in the 3D view's colours (X red, Z blue).
  const Eigen::Vector2d lo = floorFromWidget(QPointF(0, 0)), hi = floorFromWidget(QPointF(width(), height()));
  for (double x = std::floor(lo.x() * 2) / 2; x <= hi.x(); x += 0.5) {
    p.setPen(QPen(std::abs(x) < 1e-9 ? QColor(80, 120, 220) : QColor(60, 62, 68), 1));
    p.drawLine(widgetFromFloor(x, lo.y()), widgetFromFloor(x, hi.y()));
  }
  for (double z = std::floor(lo.y() * 2) / 2; z <= hi.y(); z += 0.5) {
    p.setPen(QPen(std::abs(z) < 1e-9 ? QColor(200, 80, 80) : QColor(60, 62, 68), 1));
    p.drawLine(widgetFromFloor(lo.x(), z), widgetFromFloor(hi.x(), z));
  }
  p.setPen(QColor(170, 170, 170));
  p.drawText(QRectF(4, 4, width() - 8, 20), Qt::AlignLeft, tr("top view: +X →, −Z ↑ (0.5 m grid)"));
  for (const Eigen::Vector2d& c : cameras_) {
    p.setPen(QPen(QColor(255, 140, 60), 2));
    p.setBrush(QColor(255, 140, 60));
    p.drawEllipse(widgetFromFloor(c.x(), c.y()), 4, 4);
  }
  if (!area_) return;
  QPolygonF poly;
  for (const QPointF& c : cornerHandles()) poly << c;
  p.setPen(QPen(QColor(255, 60, 220), 2));
  p.setBrush(QColor(255, 60, 220, 40));
  p.drawPolygon(poly);
  // The length axis, from the centre toward +length/2.
  Eigen::Vector2d across, along;
  axes(*area_, &across, &along);
  const Eigen::Vector2d c = xz(area_->center);
  p.drawLine(widgetFromFloor(c.x(), c.y()), rotationHandle());
  p.drawEllipse(rotationHandle(), kHandlePx / 2 + 1, kHandlePx / 2 + 1);
  p.setBrush(QColor(255, 60, 220));
  for (const QPointF& h : poly) p.drawRect(QRectF(h - QPointF(kHandlePx / 2, kHandlePx / 2), QSizeF(kHandlePx, kHandlePx)));
}

void TargetAreaView::resizeEvent(QResizeEvent*) {
  if (drag_ == Drag::kNone) fitView();
}

void TargetAreaView::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || !area_) return;
  const std::vector<QPointF> handles = cornerHandles();
  const std::vector<Eigen::Vector3d> corners = targetAreaCorners(*area_);
  for (size_t i = 0; i < handles.size(); ++i) {
    const QPointF d = e->localPos() - handles[i];
    if (std::hypot(d.x(), d.y()) <= kHandlePx) {
      drag_ = Drag::kCorner;
      fixed_corner_xz_ = xz(corners[(i + 2) % 4]);
      return;
    }
  }
  const QPointF r = e->localPos() - rotationHandle();
  if (std::hypot(r.x(), r.y()) <= kHandlePx) {
    drag_ = Drag::kRotate;
    return;
  }
  const Eigen::Vector2d p = floorFromWidget(e->localPos());
  if (insideArea(p)) {
    drag_ = Drag::kMove;
    drag_start_xz_ = p;
    area_start_xz_ = xz(area_->center);
  }
}

void TargetAreaView::mouseMoveEvent(QMouseEvent* e) {
  if (drag_ == Drag::kNone || !area_) return;
  const Eigen::Vector2d p = floorFromWidget(e->localPos());
  TargetArea a = *area_;
  if (drag_ == Drag::kMove) {
    const Eigen::Vector2d c = area_start_xz_ + (p - drag_start_xz_);
    a.center = Eigen::Vector3d(c.x(), 0.0, c.y());
  } else if (drag_ == Drag::kRotate) {
    // along = (sin θf, cos θf) in (X, Z): θf points the length axis at the cursor.
    const Eigen::Vector2d d = p - xz(a.center);
    if (d.norm() < 1e-6) return;
    a.direction_deg = std::atan2(d.x(), d.y()) * 180.0 / std::numbers::pi;
  } else {
    Eigen::Vector2d across, along;
    axes(a, &across, &along);
    const Eigen::Vector2d d = p - fixed_corner_xz_;
    double s_across = d.dot(across), s_along = d.dot(along);
    // Keep the side the handle was on: never flip through the fixed corner.
    s_across = std::copysign(std::max(std::abs(s_across), kMinSide), s_across == 0 ? 1.0 : s_across);
    s_along = std::copysign(std::max(std::abs(s_along), kMinSide), s_along == 0 ? 1.0 : s_along);
    const Eigen::Vector2d c = fixed_corner_xz_ + across * s_across / 2 + along * s_along / 2;
    a.center = Eigen::Vector3d(c.x(), 0.0, c.y());
    a.width = std::abs(s_across);
    a.length = std::abs(s_along);
  }
  area_ = a;
  update();
  emit targetAreaChanged(a);
}

void TargetAreaView::mouseReleaseEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton) drag_ = Drag::kNone;
}

}  // namespace fslab::ui
