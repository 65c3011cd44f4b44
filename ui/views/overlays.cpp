#include "ui/views/overlays.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fslab::ui {

QPolygonF imageCircle(const CameraModel& model, int samples) {
  QPolygonF curve;
  // Just inside the limit, so that rounding never puts the ray past max theta.
  const double theta = model.maxTheta() * (1.0 - 1e-9);
  for (int i = 0; i < samples; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / samples;
    const Eigen::Vector3d ray(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
    Eigen::Vector2d pixel;
    if (model.project(ray, &pixel)) curve << QPointF(pixel.x(), pixel.y());
  }
  return curve;
}

std::vector<ImageMarker> observationMarkers(
    const std::map<std::string, Eigen::Vector2d>& observed, const QColor& color) {
  std::vector<ImageMarker> markers;
  for (const auto& [id, pixel] : observed) {
    markers.push_back({QPointF(pixel.x(), pixel.y()), QString::fromStdString(id), color,
                       ImageMarker::Shape::kCircle});
  }
  return markers;
}

std::vector<ImageMarker> predictionMarkers(const RigCamera& camera, const Landmarks& landmarks,
                                           const QColor& color) {
  std::vector<ImageMarker> markers;
  if (!camera.pose) return markers;
  for (const Landmark& lm : landmarks.landmarks) {
    Eigen::Vector2d pixel;
    if (camera.model.project(camera.pose->camFromWorld(lm.position), &pixel)) {
      markers.push_back({QPointF(pixel.x(), pixel.y()), QString::fromStdString(lm.id), color,
                         ImageMarker::Shape::kCross});
    }
  }
  return markers;
}

std::vector<Eigen::Vector3d> targetAreaCorners(const TargetArea& area) {
  const double th = area.direction_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d along(std::sin(th), 0.0, std::cos(th));
  const Eigen::Vector3d across(std::cos(th), 0.0, -std::sin(th));  // along x (+Y)
  const Eigen::Vector3d c(area.center.x(), 0.0, area.center.z());
  const double hw = area.width / 2, hl = area.length / 2;
  return {c - hw * across - hl * along, c + hw * across - hl * along,
          c + hw * across + hl * along, c - hw * across + hl * along};
}

std::vector<QPolygonF> targetAreaOutline(const RigCamera& camera, const TargetArea& area,
                                         double step) {
  std::vector<QPolygonF> pieces;
  if (!camera.pose) return pieces;
  const std::vector<Eigen::Vector3d> corners = targetAreaCorners(area);
  QPolygonF piece;
  auto flush = [&]() {
    if (piece.size() > 1) pieces.push_back(piece);
    piece.clear();
  };
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector3d& a = corners[e];
    const Eigen::Vector3d& b = corners[(e + 1) % 4];
    const int n = std::max(2, int(std::ceil((b - a).norm() / step)));
    for (int i = (e == 0 ? 0 : 1); i <= n; ++i) {
      const Eigen::Vector3d w = a + (b - a) * (double(i) / n);
      Eigen::Vector2d pixel;
      if (camera.model.project(camera.pose->camFromWorld(w), &pixel)) {
        piece << QPointF(pixel.x(), pixel.y());
      } else {
        flush();
      }
    }
  }
  flush();
  // One unbroken loop: first and last points coincide (corner 0); the caller draws it open.
  return pieces;
}

}  // namespace fslab::ui
