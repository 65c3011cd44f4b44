#include "ui/views/image_view.h"

#include <algorithm>
#include <cmath>

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <opencv2/core.hpp>

#include "core/util/error.h"

namespace fslab::ui {
namespace {

constexpr double kMinScale = 1.0 / 64.0;
constexpr double kMaxScale = 64.0;
// A press that moves farther than this (widget px) is a drag, not a click.
constexpr double kDragThreshold = 4.0;
// Wheel zoom: one notch (120 units) zooms by 1.2x.
constexpr double kZoomPerNotch = 1.2;

const std::vector<ImageMarker> kNoMarkers;

}  // namespace

QImage qimageFromMat(const cv::Mat& image) {
  if (image.empty()) return {};
  if (image.type() == CV_8UC1) {
    QImage out(image.cols, image.rows, QImage::Format_Grayscale8);
    for (int r = 0; r < image.rows; ++r) {
      std::copy_n(image.ptr<unsigned char>(r), image.cols, out.scanLine(r));
    }
    return out;
  }
  if (image.type() == CV_8UC3) {
    QImage out(image.cols, image.rows, QImage::Format_RGB888);
    for (int r = 0; r < image.rows; ++r) {
      const unsigned char* src = image.ptr<unsigned char>(r);
      unsigned char* dst = out.scanLine(r);
      for (int c = 0; c < image.cols; ++c) {  // BGR -> RGB
        dst[3 * c + 0] = src[3 * c + 2];
        dst[3 * c + 1] = src[3 * c + 1];
        dst[3 * c + 2] = src[3 * c + 0];
      }
    }
    return out;
  }
  throw InputError("image view: unsupported image type " + std::to_string(image.type()) +
                   " (need 8-bit grey or BGR)");
}

ImageView::ImageView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(120, 120);
  setAutoFillBackground(false);
}

void ImageView::setImage(const QImage& image) {
  const bool same_size = !image_.isNull() && image.size() == image_.size();
  image_ = image;
  pixmap_ = QPixmap::fromImage(image_);
  if (!same_size) fit_ = true;
  if (fit_) applyFit();
  update();
  emit viewChanged();
}

void ImageView::setImage(const cv::Mat& image) { setImage(qimageFromMat(image)); }

void ImageView::clearImage() {
  image_ = QImage();
  pixmap_ = QPixmap();
  update();
}

void ImageView::setImageCircle(const QPolygonF& curve) {
  circle_ = curve;
  update();
}

void ImageView::setImageCircleVisible(bool visible) {
  circle_visible_ = visible;
  update();
}

void ImageView::setMarkers(const QString& layer, std::vector<ImageMarker> markers) {
  layers_[layer] = std::move(markers);
  update();
}

void ImageView::clearMarkers(const QString& layer) {
  layers_.erase(layer);
  update();
}

const std::vector<ImageMarker>& ImageView::markers(const QString& layer) const {
  auto it = layers_.find(layer);
  return it == layers_.end() ? kNoMarkers : it->second;
}

void ImageView::setOutlines(const QString& layer, std::vector<ImageOutline> outlines) {
  if (outlines.empty()) outline_layers_.erase(layer);
  else outline_layers_[layer] = std::move(outlines);
  update();
}

const std::vector<ImageOutline>& ImageView::outlines(const QString& layer) const {
  static const std::vector<ImageOutline> kNone;
  auto it = outline_layers_.find(layer);
  return it == outline_layers_.end() ? kNone : it->second;
}

void ImageView::setMarkersVisible(bool visible) {
  markers_visible_ = visible;
  update();
}

QPointF ImageView::imageFromWidget(const QPointF& widget_pos) const {
  return (widget_pos - origin_) / scale_ - QPointF(0.5, 0.5);
}

QPointF ImageView::widgetFromImage(const QPointF& image_pos) const {
  return origin_ + scale_ * (image_pos + QPointF(0.5, 0.5));
}

QRectF ImageView::imageRectInWidget() const {
  return QRectF(origin_, QSizeF(image_.width() * scale_, image_.height() * scale_));
}

bool ImageView::insideImage(const QPointF& p) const {
  return !image_.isNull() && p.x() >= -0.5 && p.y() >= -0.5 && p.x() < image_.width() - 0.5 &&
         p.y() < image_.height() - 0.5;
}

void ImageView::fitToWindow() {
  fit_ = true;
  applyFit();
  update();
  emit viewChanged();
}

void ImageView::applyFit() {
  if (image_.isNull() || width() <= 0 || height() <= 0) return;
  scale_ = std::clamp(std::min(double(width()) / image_.width(), double(height()) / image_.height()),
                      kMinScale, kMaxScale);
  origin_ = QPointF((width() - scale_ * image_.width()) / 2.0,
                    (height() - scale_ * image_.height()) / 2.0);
}

void ImageView::zoomBy(double factor, const QPointF& anchor) {
  if (!(factor > 0)) return;
  const QPointF fixed = imageFromWidget(anchor);
  scale_ = std::clamp(scale_ * factor, kMinScale, kMaxScale);
  origin_ = anchor - scale_ * (fixed + QPointF(0.5, 0.5));
  fit_ = false;
  update();
  emit viewChanged();
}

void ImageView::zoomBy(double factor) { zoomBy(factor, QPointF(width() / 2.0, height() / 2.0)); }

void ImageView::setScale(double scale) { zoomBy(scale / scale_); }

void ImageView::panBy(const QPointF& delta) {
  origin_ += delta;
  fit_ = false;
  update();
  emit viewChanged();
}

void ImageView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(32, 32, 36));
  if (pixmap_.isNull()) {
    p.setPen(QColor(150, 150, 150));
    p.drawText(rect(), Qt::AlignCenter, tr("No image"));
    return;
  }
  // Smooth when shrinking (a 1536 px fisheye in a 500 px pane), nearest when magnifying
  // so that single pixels stay visible for picking.
  p.setRenderHint(QPainter::SmoothPixmapTransform, scale_ < 1.0);
  p.drawPixmap(imageRectInWidget(), pixmap_, QRectF(pixmap_.rect()));

  p.setRenderHint(QPainter::Antialiasing, true);
  if (circle_visible_ && circle_.size() > 2) {
    QPolygonF mapped;
    mapped.reserve(circle_.size());
    for (const QPointF& q : circle_) mapped << widgetFromImage(q);
    p.setPen(QPen(QColor(0, 200, 255, 200), 1.5, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    p.drawPolygon(mapped);
  }
  for (const auto& [layer, outlines] : outline_layers_) {
    for (const ImageOutline& o : outlines) {
      QPolygonF mapped;
      mapped.reserve(o.points.size());
      for (const QPointF& q : o.points) mapped << widgetFromImage(q);
      p.setPen(QPen(o.color, 2.0));
      p.setBrush(Qt::NoBrush);
      if (o.closed) p.drawPolygon(mapped);
      else p.drawPolyline(mapped);
    }
  }
  if (markers_visible_) {
    QFont font = p.font();
    font.setPointSizeF(std::max(7.0, font.pointSizeF() * 0.9));
    p.setFont(font);
    for (const auto& [layer, markers] : layers_) {
      for (const ImageMarker& m : markers) {
        const QPointF c = widgetFromImage(m.pixel);
        const double r = 6.0;
        p.setPen(QPen(m.color, 1.8));
        p.setBrush(Qt::NoBrush);
        if (m.shape == ImageMarker::Shape::kCircle) {
          p.drawEllipse(c, r, r);
        } else {
          p.drawLine(c + QPointF(-r, -r), c + QPointF(r, r));
          p.drawLine(c + QPointF(-r, r), c + QPointF(r, -r));
        }
        if (!m.label.isEmpty()) {
          // A dark outline keeps the label readable on bright texture.
          QPainterPath path;
          path.addText(c + QPointF(r + 3, -r - 1), p.font(), m.label);
          p.setPen(QPen(QColor(0, 0, 0, 200), 3.0));
          p.drawPath(path);
          p.fillPath(path, m.color);
        }
      }
    }
  }
}

void ImageView::resizeEvent(QResizeEvent*) {
  if (fit_) {
    applyFit();
    emit viewChanged();
  }
}

void ImageView::wheelEvent(QWheelEvent* event) {
  const double notches = event->angleDelta().y() / 120.0;
  if (notches != 0.0) zoomBy(std::pow(kZoomPerNotch, notches), event->position());
  event->accept();
}

void ImageView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    pressed_ = true;
    dragging_ = false;
    press_pos_ = last_pos_ = event->localPos();
  }
  event->accept();
}

void ImageView::mouseMoveEvent(QMouseEvent* event) {
  const QPointF pos = event->localPos();
  if (pressed_) {
    if (!dragging_ && QLineF(pos, press_pos_).length() > kDragThreshold) {
      dragging_ = true;
      setCursor(Qt::ClosedHandCursor);
    }
    if (dragging_) {
      panBy(pos - last_pos_);
      last_pos_ = pos;
    }
  }
  const QPointF pixel = imageFromWidget(pos);
  if (insideImage(pixel)) emit pixelHovered(pixel);
}

void ImageView::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || !pressed_) return;
  pressed_ = false;
  if (dragging_) {
    dragging_ = false;
    unsetCursor();
    return;
  }
  const QPointF pixel = imageFromWidget(event->localPos());
  if (insideImage(pixel)) emit pixelClicked(pixel);
}

}  // namespace fslab::ui
