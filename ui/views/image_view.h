// A zoomable, pannable view of one camera image with overlays.
//
// Coordinates: "image" coordinates follow the spec's pixel convention — u right, v down,
// (0, 0) the centre of the top-left pixel, so pixel (i, j) covers [i-0.5, i+0.5] x
// [j-0.5, j+0.5]. "Widget" coordinates are this widget's logical pixels. The view maps
//   widget = origin + scale * (image + (0.5, 0.5)),
// i.e. `origin` is where the image's outer top-left corner lies in the widget.
//
// Mouse: wheel zooms around the cursor, dragging with the left button pans, a left click
// without drag emits pixelClicked(image position).
#pragma once

#include <map>
#include <vector>

#include <QColor>
#include <QImage>
#include <QPixmap>
#include <QPointF>
#include <QPolygonF>
#include <QString>
#include <QWidget>

namespace cv {
class Mat;
}

namespace fslab::ui {

// A point drawn over the image, e.g. a landmark's predicted or observed pixel.
struct ImageMarker {
  enum class Shape { kCircle, kCross };
  QPointF pixel;  // image coordinates
  QString label;  // drawn beside the marker; may be empty
  QColor color = Qt::yellow;
  Shape shape = Shape::kCircle;
};

// A polyline drawn over the image (image coordinates), e.g. the target area's outline.
struct ImageOutline {
  QPolygonF points;
  QColor color = Qt::magenta;
  bool closed = false;
};

// Converts a CV_8UC1 (grey) or CV_8UC3 (BGR) image to a QImage that owns its pixels.
// Throws InputError for other types.
QImage qimageFromMat(const cv::Mat& image);

class ImageView : public QWidget {
  Q_OBJECT

 public:
  explicit ImageView(QWidget* parent = nullptr);

  // Shows `image` (Grayscale8 or any QImage format); keeps zoom and pan if the size is
  // unchanged, otherwise fits it to the window.
  void setImage(const QImage& image);
  void setImage(const cv::Mat& image);
  void clearImage();
  const QImage& image() const { return image_; }

  // The image circle: the curve theta = max theta, in image coordinates (see
  // overlays.h: imageCircle()). Empty: none drawn.
  void setImageCircle(const QPolygonF& curve);
  const QPolygonF& imageCircle() const { return circle_; }
  void setImageCircleVisible(bool visible);

  // Markers are kept in named layers ("observations", "predictions", …) so that each
  // tool replaces its own without touching the others'.
  void setMarkers(const QString& layer, std::vector<ImageMarker> markers);
  void clearMarkers(const QString& layer);
  const std::vector<ImageMarker>& markers(const QString& layer) const;
  void setMarkersVisible(bool visible);
  // Outlines, in named layers like the markers (drawn under them).
  void setOutlines(const QString& layer, std::vector<ImageOutline> outlines);
  const std::vector<ImageOutline>& outlines(const QString& layer) const;

  // View transform.
  double scale() const { return scale_; }  // widget px per image px
  QPointF origin() const { return origin_; }
  QPointF imageFromWidget(const QPointF& widget_pos) const;
  QPointF widgetFromImage(const QPointF& image_pos) const;
  // The image's outer rectangle in widget coordinates.
  QRectF imageRectInWidget() const;
  bool fitMode() const { return fit_; }

  // Multiplies the scale by `factor`, keeping the image point under `widget_anchor`
  // fixed. Leaves fit mode.
  void zoomBy(double factor, const QPointF& widget_anchor);
  void zoomBy(double factor);  // around the widget's centre
  // Sets the scale, keeping the image point under the widget's centre fixed.
  void setScale(double scale);
  // Moves the image by `widget_delta`. Leaves fit mode.
  void panBy(const QPointF& widget_delta);
  QSize sizeHint() const override { return {640, 640}; }

 public slots:
  // Fits the whole image into the widget, centred, and stays fitted on resize.
  void fitToWindow();

 signals:
  // A left click (press and release without dragging) on the image; pixel in image
  // coordinates, only for points inside the image.
  void pixelClicked(const QPointF& pixel);
  // The image point under the cursor, while it is inside the image.
  void pixelHovered(const QPointF& pixel);
  void viewChanged();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  bool insideImage(const QPointF& image_pos) const;
  void applyFit();

  QImage image_;
  QPixmap pixmap_;
  QPolygonF circle_;
  std::map<QString, std::vector<ImageMarker>> layers_;
  std::map<QString, std::vector<ImageOutline>> outline_layers_;
  bool circle_visible_ = true;
  bool markers_visible_ = true;

  double scale_ = 1.0;
  QPointF origin_{0, 0};
  bool fit_ = true;

  bool pressed_ = false;
  bool dragging_ = false;
  QPointF press_pos_, last_pos_;
};

}  // namespace fslab::ui
