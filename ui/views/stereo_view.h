// The two fisheye images side by side, left | right, each under its camera's title.
#pragma once

#include <QString>
#include <QWidget>

class QLabel;

namespace fslab::ui {

class ImageView;

class StereoView : public QWidget {
  Q_OBJECT

 public:
  explicit StereoView(QWidget* parent = nullptr);

  ImageView* left() const { return left_; }
  ImageView* right() const { return right_; }
  // The view of the camera named "left" or "right"; nullptr for other names.
  ImageView* view(const QString& camera) const;

  void setTitles(const QString& left, const QString& right);

 public slots:
  void fitToWindow();
  void setImageCirclesVisible(bool visible);
  void setMarkersVisible(bool visible);

 signals:
  // Forwarded from the image views; `camera` is "left" or "right".
  void pixelClicked(const QString& camera, const QPointF& pixel);
  void pixelHovered(const QString& camera, const QPointF& pixel);

 private:
  ImageView* left_;
  ImageView* right_;
  QLabel* left_title_;
  QLabel* right_title_;
};

}  // namespace fslab::ui
