#include "ui/floor/heights_panel.h"

#include <cmath>
#include <numbers>

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QVBoxLayout>

#include "ui/floor/floor_controller.h"
#include "ui/views/height_map_view.h"
#include "ui/views/profile_view.h"
#include "ui/common/warnings_label.h"

namespace fslab::ui {

HeightsPanel::HeightsPanel(QWidget* parent)
    : QWidget(parent), map_(new HeightMapView), profile_(new ProfileView), hover_(new QLabel),
      warnings_(new QLabel), layer_(new QComboBox), keep_(new QPushButton(tr("Keep for comparison"))) {
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(map_);
  split->addWidget(profile_);
  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 3);
  auto* clear = new QPushButton(tr("Clear kept"));
  auto* reset_zoom = new QPushButton(tr("Reset zoom"));
  reset_zoom->setObjectName("resetProfileZoom");
  reset_zoom->setToolTip(tr("The profile's ranges back to its data (wheel: zoom, drag: pan, double-click: reset)"));
  reset_zoom->setEnabled(false);
  keep_->setToolTip(tr("Overlay the current result in the profile (another pose or other parameters) "
                       "until cleared (Ctrl+K)"));
  keep_->setShortcut(QKeySequence(QStringLiteral("Ctrl+K")));
  keep_->setEnabled(false);
  map_->setToolTip(tr("World-grid heights seen from above. Drag a line to choose the profile's section."));
  warnings_->setWordWrap(true);
  warnings_->hide();
  layer_->addItem(tr("Map: height"));
  layer_->addItem(tr("Map: σ (uncertainty)"));
  layer_->setToolTip(tr("Colour the map by each cell's mean height or by its 1σ uncertainty"));
  auto* row = new QHBoxLayout;
  row->setContentsMargins(4, 0, 4, 0);
  row->addWidget(layer_);
  row->addWidget(hover_, 1);
  row->addWidget(reset_zoom);
  row->addWidget(keep_);
  row->addWidget(clear);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  layout->addWidget(warnings_);
  layout->addWidget(split, 1);
  layout->addLayout(row);

  connect(map_, &HeightMapView::sectionChanged, profile_, &ProfileView::setSection);
  // A section the user drew stays; the default one follows the target area.
  connect(map_, &HeightMapView::sectionChanged, this, [this]() { user_section_ = true; });
  connect(map_, &HeightMapView::hovered, this, [this](double x, double z, double h) {
    hover_->setText(std::isnan(h) ? tr("X %1 m, Z %2 m: no data").arg(x, 0, 'f', 3).arg(z, 0, 'f', 3)
                                  : tr("X %1 m, Z %2 m: height %3 mm").arg(x, 0, 'f', 3).arg(z, 0, 'f', 3).arg(h * 1000, 0, 'f', 1));
  });
  connect(layer_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    map_->setLayer(i == 1 ? HeightMapLayer::kSigma : HeightMapLayer::kHeight);
  });
  connect(keep_, &QPushButton::clicked, this, &HeightsPanel::keepCurrent);
  connect(clear, &QPushButton::clicked, this, &HeightsPanel::clearKept);
  connect(reset_zoom, &QPushButton::clicked, profile_, &ProfileView::resetZoom);
  connect(profile_, &ProfileView::zoomChanged, reset_zoom, &QPushButton::setEnabled);
}

void HeightsPanel::showComputation(const std::shared_ptr<const FloorComputation>& c) {
  current_ = c;
  keep_->setEnabled(c != nullptr);
  showWarnings(warnings_, c ? c->warnings : std::vector<Warning>{});
  if (!c) return;
  if (c->result.grid) map_->setGrid(*c->result.grid);
  profile_->addResult(tr("current"), std::shared_ptr<const FloorResult>(c, &c->result));
  const TargetArea& a = c->params.target_area;
  const bool moved = !sectioned_area_ || sectioned_area_->center != a.center || sectioned_area_->width != a.width ||
                     sectioned_area_->length != a.length || sectioned_area_->direction_deg != a.direction_deg;
  if (moved && !user_section_) {
    // Along the area's length through its centre (direction 0: along Z).
    const double d = a.direction_deg * std::numbers::pi / 180.0;
    const Eigen::Vector2d along(std::sin(d), std::cos(d));
    const Eigen::Vector2d centre(a.center.x(), a.center.z());
    const Eigen::Vector2d p = centre - 0.5 * a.length * along, q = centre + 0.5 * a.length * along;
    map_->setSection(std::make_pair(p, q));
    profile_->setSection(p, q);
    sectioned_area_ = a;
  }
}

QString HeightsPanel::warningsText() const { return warnings_->isHidden() ? QString() : warnings_->text(); }

void HeightsPanel::setTruth(std::function<double(double, double)> height_at) {
  profile_->setTruth(std::move(height_at));
}

void HeightsPanel::keepCurrent() {
  if (!current_) return;
  ++kept_;
  profile_->addResult(tr("kept %1").arg(kept_), std::shared_ptr<const FloorResult>(current_, &current_->result));
}

void HeightsPanel::clearKept() {
  for (int i = 1; i <= kept_; ++i) profile_->removeResult(tr("kept %1").arg(i));
  kept_ = 0;
}

void HeightsPanel::clear() {
  clearKept();
  profile_->clearResults();
  profile_->clearSection();
  map_->clear();
  map_->setSection(std::nullopt);
  current_.reset();
  showWarnings(warnings_, {});
  sectioned_area_.reset();
  user_section_ = false;
  keep_->setEnabled(false);
}

}  // namespace fslab::ui
