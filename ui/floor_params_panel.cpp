#include "ui/floor_params_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSpinBox>

#include "core/util/error.h"

namespace fslab::ui {

FloorParamsPanel::FloorParamsPanel(QWidget* parent) : QWidget(parent), form_(new QFormLayout(this)) {
  form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  // Ranges are wide on purpose: the panel lets check() judge, so that its message (which
  // names the key) is what the user sees, not a silently clamped value.
  cx_ = addDouble("center_x", tr("Centre X"), -50, 50, 3, 0.05, " m",
                  tr("target_area.center X: the target area's centre on the floor, world X (m)"));
  cz_ = addDouble("center_z", tr("Centre Z"), -50, 50, 3, 0.05, " m",
                  tr("target_area.center Z: the target area's centre on the floor, world Z (m)"));
  width_ = addDouble("width", tr("Width"), -10, 50, 3, 0.05, " m",
                     tr("target_area.width: the area's extent across its length axis (m)"));
  length_ = addDouble("length", tr("Length"), -10, 50, 3, 0.05, " m",
                      tr("target_area.length: the area's extent along (sin θf, 0, cos θf) (m)"));
  direction_ = addDouble("direction_deg", tr("Direction"), -360, 360, 1, 1, " °",
                         tr("target_area.direction_deg θf: the length axis' heading, from +Z toward +X (degrees)"));
  resolution_ = addDouble("height_resolution", tr("Height resolution"), -100, 1000, 2, 1, " mm",
                          tr("height_resolution: the height one pixel of disparity stands for at the "
                             "area's centre; fixes the rectified pixel size psize (mm)"));
  max_height_ = addDouble("max_height", tr("Max height"), -10, 10, 3, 0.05, " m",
                          tr("max_height: heights searched are ±max_height; the disparity search range "
                             "is ±round(max_height / height_resolution) px (m)"));
  patch_ = addInt("patch_size", tr("Patch size"), -1, 201, 2,
                  tr("patch_size: side of the square matching window in rectified pixels (px, odd)"));
  corr_ = addDouble("corr_thresh", tr("Corr. threshold"), -1, 65025, 3, 5, "",
                    tr("corr_thresh: ssd/zssd: the largest mean squared grey difference per patch "
                       "pixel a match may have; zncc: the least correlation (0..1]"));
  sample_ = addInt("sample", tr("Sample step"), -1, 1000, 1,
                   tr("sample: the step of the output grid of rectified pixels (px)"));
  subpixel_ = new QCheckBox(tr("Sub-pixel disparity"));
  subpixel_->setToolTip(tr("subpixel: refine disparities below a pixel (off: integer disparities, as the paper)"));
  form_->addRow(QString(), subpixel_);
  cost_ = new QComboBox;
  for (MatchCost c : {MatchCost::kSsd, MatchCost::kZssd, MatchCost::kZncc})
    cost_->addItem(QString::fromUtf8(matchCostName(c).data(), int(matchCostName(c).size())), int(c));
  cost_->setToolTip(tr("cost: ssd (the paper), zssd (mean removed: robust to a brightness difference "
                       "between the cameras) or zncc (normalised correlation)"));
  form_->addRow(tr("Cost"), cost_);
  grid_cell_ = addDouble("grid_cell", tr("Grid cell"), -100, 10000, 1, 5, " mm",
                         tr("grid_cell: the cell size of the world-grid height map (mm)"));
  error_ = new QLabel;
  error_->setWordWrap(true);
  error_->setStyleSheet("color: #e04040;");
  error_->hide();
  form_->addRow(error_);

  setParams(FloorParams{});
  connect(subpixel_, &QCheckBox::toggled, this, &FloorParamsPanel::edited);
  connect(cost_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this]() {
    // corr_thresh means a different thing for zncc (a correlation, not a squared
    // difference): switching between the two kinds starts from that kind's default.
    const bool zncc = MatchCost(cost_->currentData().toInt()) == MatchCost::kZncc;
    if (!silent_ && zncc != (corr_->value() <= 1.0)) {
      silent_ = true;
      corr_->setValue(zncc ? kZnccDefaultCorrThresh : FloorParams{}.corr_thresh);
      silent_ = false;
    }
    edited();
  });
}

QDoubleSpinBox* FloorParamsPanel::addDouble(const QString& key, const QString& label, double min,
                                            double max, int decimals, double step,
                                            const QString& suffix, const QString& tip) {
  auto* box = new QDoubleSpinBox;
  box->setObjectName(key);
  box->setRange(min, max);
  box->setDecimals(decimals);
  box->setSingleStep(step);
  box->setSuffix(suffix);
  box->setToolTip(tip);
  box->setKeyboardTracking(false);  // one recomputation per value, not per keystroke
  connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &FloorParamsPanel::edited);
  form_->addRow(label, box);
  return box;
}

QSpinBox* FloorParamsPanel::addInt(const QString& key, const QString& label, int min, int max, int step,
                                   const QString& tip) {
  auto* box = new QSpinBox;
  box->setObjectName(key);
  box->setRange(min, max);
  box->setSingleStep(step);
  box->setSuffix(" px");
  box->setToolTip(tip);
  box->setKeyboardTracking(false);
  connect(box, qOverload<int>(&QSpinBox::valueChanged), this, &FloorParamsPanel::edited);
  form_->addRow(label, box);
  return box;
}

QDoubleSpinBox* FloorParamsPanel::doubleField(const QString& key) const {
  return findChild<QDoubleSpinBox*>(key);
}
QSpinBox* FloorParamsPanel::intField(const QString& key) const { return findChild<QSpinBox*>(key); }

FloorParams FloorParamsPanel::params() const {
  FloorParams p;
  p.target_area.center = Eigen::Vector3d(cx_->value(), 0.0, cz_->value());
  p.target_area.width = width_->value();
  p.target_area.length = length_->value();
  p.target_area.direction_deg = direction_->value();
  p.height_resolution = resolution_->value() / 1000.0;
  p.max_height = max_height_->value();
  p.patch_size = patch_->value();
  p.corr_thresh = corr_->value();
  p.sample = sample_->value();
  p.subpixel = subpixel_->isChecked();
  p.cost = MatchCost(cost_->currentData().toInt());
  p.grid_cell = grid_cell_->value() / 1000.0;
  p.extra = extra_;
  return p;
}

void FloorParamsPanel::setParams(const FloorParams& p) {
  silent_ = true;
  cx_->setValue(p.target_area.center.x());
  cz_->setValue(p.target_area.center.z());
  width_->setValue(p.target_area.width);
  length_->setValue(p.target_area.length);
  direction_->setValue(p.target_area.direction_deg);
  resolution_->setValue(p.height_resolution * 1000.0);
  max_height_->setValue(p.max_height);
  patch_->setValue(p.patch_size);
  corr_->setValue(p.corr_thresh);
  sample_->setValue(p.sample);
  subpixel_->setChecked(p.subpixel);
  cost_->setCurrentIndex(cost_->findData(int(p.cost)));
  grid_cell_->setValue(p.grid_cell * 1000.0);
  extra_ = p.extra;
  silent_ = false;
  error_->hide();
  error_->clear();
}

void FloorParamsPanel::setTargetArea(const TargetArea& area) {
  silent_ = true;
  cx_->setValue(area.center.x());
  cz_->setValue(area.center.z());
  width_->setValue(area.width);
  length_->setValue(area.length);
  direction_->setValue(area.direction_deg);
  silent_ = false;
  edited();
}

QString FloorParamsPanel::errorText() const { return error_->text(); }

void FloorParamsPanel::edited() {
  if (silent_) return;
  const FloorParams p = params();
  try {
    p.check();
  } catch (const InputError& e) {
    error_->setText(QString::fromStdString(e.what()));
    error_->show();
    emit invalidParams(error_->text());
    return;
  }
  error_->hide();
  error_->clear();
  emit paramsChanged(p);
}

}  // namespace fslab::ui
