#include "ui/floor/floor_params_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QSpinBox>

#include "ui/common/param_fields.h"

namespace fslab::ui {

FloorParamsPanel::FloorParamsPanel(QWidget* parent) : QWidget(parent) {
  auto* form = new QFormLayout(this);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  ParamRows rows(form, [this] { edited(); });
  // Ranges are wide on purpose: the panel lets check() judge, so that its message (which
  // names the key) is what the user sees, not a silently clamped value.
  cx_ = rows.addDouble("center_x", tr("Centre X"), -50, 50, 3, 0.05, " m",
                       tr("target_area.center X: the target area's centre on the floor, world X (m)"));
  cz_ = rows.addDouble("center_z", tr("Centre Z"), -50, 50, 3, 0.05, " m",
                       tr("target_area.center Z: the target area's centre on the floor, world Z (m)"));
  width_ = rows.addDouble("width", tr("Width"), -10, 50, 3, 0.05, " m",
                          tr("target_area.width: the area's extent across its length axis (m)"));
  length_ = rows.addDouble("length", tr("Length"), -10, 50, 3, 0.05, " m",
                           tr("target_area.length: the area's extent along (sin θf, 0, cos θf) (m)"));
  direction_ = rows.addDouble("direction_deg", tr("Direction"), -360, 360, 1, 1, " °",
                              tr("target_area.direction_deg θf: the length axis' heading, from +Z toward +X "
                                 "(degrees)"));
  resolution_ = rows.addDouble("height_resolution", tr("Height resolution"), -100, 1000, 2, 1, " mm",
                               tr("height_resolution: the height one pixel of disparity stands for at the "
                                  "area's centre; fixes the rectified pixel size psize (mm)"));
  max_height_ = rows.addDouble("max_height", tr("Max height"), -10, 10, 3, 0.05, " m",
                               tr("max_height: heights searched are ±max_height; the disparity search range "
                                  "is ±round(max_height / height_resolution) px (m)"));
  patch_ = rows.addInt("patch_size", tr("Patch size"), -1, 201, 2, " px",
                       tr("patch_size: side of the square matching window in rectified pixels (px, odd)"));
  corr_ = rows.addDouble("corr_thresh", tr("Corr. threshold"), -1, 65025, 3, 5, "",
                         tr("corr_thresh: ssd/zssd: the largest mean squared grey difference per patch "
                            "pixel a match may have; zncc: the least correlation (0..1]"));
  sample_ = rows.addInt("sample", tr("Sample step"), -1, 1000, 1, " px",
                        tr("sample: the step of the output grid of rectified pixels (px)"));
  subpixel_ = new QCheckBox(tr("Sub-pixel disparity"));
  subpixel_->setToolTip(tr("subpixel: refine disparities below a pixel (off: integer disparities, as the paper)"));
  form->addRow(QString(), subpixel_);
  cost_ = rows.addCost(tr("Cost"), tr("cost: ssd (the paper), zssd (mean removed: robust to a brightness "
                                      "difference between the cameras) or zncc (normalised correlation)"));
  grid_cell_ = rows.addDouble("grid_cell", tr("Grid cell"), -100, 10000, 1, 5, " mm",
                              tr("grid_cell: the cell size of the world-grid height map (mm)"));
  error_ = rows.addError();

  setParams(FloorParams{});
  connect(subpixel_, &QCheckBox::toggled, this, &FloorParamsPanel::edited);
  connect(cost_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this]() {
    // corr_thresh means a different thing for zncc (a correlation, not a squared
    // difference): switching between the two kinds starts from that kind's default.
    if (!silent_) {
      silent_ = true;
      corr_->setValue(corrThreshForCost(MatchCost(cost_->currentData().toInt()), corr_->value(),
                                        kZnccDefaultCorrThresh, FloorParams{}.corr_thresh));
      silent_ = false;
    }
    edited();
  });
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
  p.subpixel_method = subpixel_method_;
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
  subpixel_method_ = p.subpixel_method;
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
  if (showCheck(error_, [&p] { p.check(); }))
    emit paramsChanged(p);
  else
    emit invalidParams(error_->text());
}

}  // namespace fslab::ui
