// The floor pipeline's images (the floor-plane rectification paper, Fig. 8): the rectified left and right images and
// the disparity image (core disparityImage(): grey 128 + d * 127 / D, black where no
// match), side by side, each a zoomable ImageView under its title.
#pragma once

#include <QWidget>

#include "ui/floor/floor_controller.h"

namespace fslab::ui {

class ImageView;

class FloorResultsView : public QWidget {
  Q_OBJECT

 public:
  explicit FloorResultsView(QWidget* parent = nullptr);

  ImageView* rectifiedLeft() const { return left_; }
  ImageView* rectifiedRight() const { return right_; }
  ImageView* disparity() const { return disparity_; }

 public slots:
  void showComputation(std::shared_ptr<const fslab::ui::FloorComputation> computation);
  void clear();

 private:
  ImageView* left_;
  ImageView* right_;
  ImageView* disparity_;
};

}  // namespace fslab::ui
