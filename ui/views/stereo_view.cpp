#include "ui/views/stereo_view.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QSplitter>
#include <QVBoxLayout>

#include "ui/views/image_view.h"

namespace fslab::ui {
namespace {

QWidget* makePane(QLabel* title, ImageView* view) {
  auto* pane = new QWidget;
  auto* layout = new QVBoxLayout(pane);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(2);
  title->setAlignment(Qt::AlignCenter);
  QFont font = title->font();
  font.setBold(true);
  title->setFont(font);
  layout->addWidget(title);
  layout->addWidget(view, 1);
  return pane;
}

}  // namespace

StereoView::StereoView(QWidget* parent)
    : QWidget(parent),
      left_(new ImageView),
      right_(new ImageView),
      left_title_(new QLabel(tr("left"))),
      right_title_(new QLabel(tr("right"))) {
  left_->setObjectName("leftImageView");
  right_->setObjectName("rightImageView");
  auto* splitter = new QSplitter(Qt::Horizontal);
  splitter->addWidget(makePane(left_title_, left_));
  splitter->addWidget(makePane(right_title_, right_));
  splitter->setChildrenCollapsible(false);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(splitter);

  connect(left_, &ImageView::pixelClicked, this,
          [this](const QPointF& p) { emit pixelClicked("left", p); });
  connect(right_, &ImageView::pixelClicked, this,
          [this](const QPointF& p) { emit pixelClicked("right", p); });
  connect(left_, &ImageView::pixelHovered, this,
          [this](const QPointF& p) { emit pixelHovered("left", p); });
  connect(right_, &ImageView::pixelHovered, this,
          [this](const QPointF& p) { emit pixelHovered("right", p); });
}

ImageView* StereoView::view(const QString& camera) const {
  if (camera == "left") return left_;
  if (camera == "right") return right_;
  return nullptr;
}

void StereoView::setTitles(const QString& left, const QString& right) {
  left_title_->setText(left);
  right_title_->setText(right);
}

void StereoView::fitToWindow() {
  left_->fitToWindow();
  right_->fitToWindow();
}

void StereoView::setImageCirclesVisible(bool visible) {
  left_->setImageCircleVisible(visible);
  right_->setImageCircleVisible(visible);
}

void StereoView::setMarkersVisible(bool visible) {
  left_->setMarkersVisible(visible);
  right_->setMarkersVisible(visible);
}

}  // namespace fslab::ui
