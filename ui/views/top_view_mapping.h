// The world <-> widget mapping of fslab's top views of the floor (the heights heat map,
// the target-area view): seen from above, +X to the right and +Z down,
//   widget = anchor + scale * ((X, Z) - center),
// `scale` px per metre, the world point `center` at the widget point `anchor` (the
// centre of the drawing area, passed in since it moves when the widget is resized).
#pragma once

#include <algorithm>

#include <Eigen/Core>
#include <QPointF>
#include <QSizeF>

namespace fslab::ui {

struct TopViewMapping {
  double scale = 100;                                // px per metre
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // (X, Z) shown at the anchor

  // The box lo..hi (X, Z) as large as it fits into an area of `size` px, centred.
  void fit(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const QSizeF& size) {
    const Eigen::Vector2d extent = (hi - lo).cwiseMax(1e-6);
    scale = std::min(size.width() / extent.x(), size.height() / extent.y());
    center = 0.5 * (lo + hi);
  }
  QPointF widgetFromWorld(const Eigen::Vector2d& xz, const QPointF& anchor) const {
    return {anchor.x() + scale * (xz.x() - center.x()), anchor.y() + scale * (xz.y() - center.y())};
  }
  Eigen::Vector2d worldFromWidget(const QPointF& p, const QPointF& anchor) const {
    return {center.x() + (p.x() - anchor.x()) / scale, center.y() + (p.y() - anchor.y()) / scale};
  }
};

}  // namespace fslab::ui
