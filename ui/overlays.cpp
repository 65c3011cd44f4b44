#include "ui/overlays.h"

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

}  // namespace fslab::ui
