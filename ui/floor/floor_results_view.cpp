#include "ui/floor/floor_results_view.h"

#include <QGridLayout>
#include <QLabel>

#include "core/floor/floor_output.h"
#include "ui/views/image_view.h"

namespace fslab::ui {

FloorResultsView::FloorResultsView(QWidget* parent)
    : QWidget(parent), left_(new ImageView), right_(new ImageView), disparity_(new ImageView) {
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(2, 2, 2, 2);
  int col = 0;
  for (auto [view, title] : {std::pair{left_, tr("rectified left")}, std::pair{right_, tr("rectified right")},
                             std::pair{disparity_, tr("disparity (128 = floor level)")}}) {
    auto* label = new QLabel(title);
    label->setAlignment(Qt::AlignCenter);
    grid->addWidget(label, 0, col);
    grid->addWidget(view, 1, col);
    grid->setColumnStretch(col, 1);
    ++col;
  }
  grid->setRowStretch(1, 1);
}

void FloorResultsView::showComputation(std::shared_ptr<const FloorComputation> c) {
  if (!c) return clear();
  left_->setImage(c->result.rect_left);
  right_->setImage(c->result.rect_right);
  disparity_->setImage(disparityImage(c->result.disparity, c->params.searchRangePx()));
}

void FloorResultsView::clear() {
  left_->clearImage();
  right_->clearImage();
  disparity_->clearImage();
}

}  // namespace fslab::ui
