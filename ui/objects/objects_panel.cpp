#include "ui/objects/objects_panel.h"

#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "ui/objects/objects_controller.h"
#include "ui/common/param_fields.h"
#include "ui/common/warnings_label.h"

namespace fslab::ui {
namespace {

constexpr double kZnccDefault = 0.6, kSsdDefault = 400.0;  // objects_params.cpp's defaults

// The fields and the ObjectsParams members they show: params() and setParams() walk these.
struct DoubleKey {
  const char* key;
  double ObjectsParams::*member;
};
struct IntKey {
  const char* key;
  int ObjectsParams::*member;
};
const DoubleKey kDoubles[] = {
    {"rect_scale", &ObjectsParams::rect_scale},     {"corr_thresh", &ObjectsParams::corr_thresh},
    {"lr_tolerance", &ObjectsParams::lr_tolerance}, {"min_range", &ObjectsParams::min_range},
    {"min_height", &ObjectsParams::min_height},     {"max_height", &ObjectsParams::max_height},
    {"max_range", &ObjectsParams::max_range},       {"cluster_distance", &ObjectsParams::cluster_distance},
    {"height_percentile", &ObjectsParams::height_percentile}, {"top_band", &ObjectsParams::top_band}};
const IntKey kInts[] = {{"patch_size", &ObjectsParams::patch_size},
                        {"max_disparity", &ObjectsParams::max_disparity},
                        {"sample", &ObjectsParams::sample},
                        {"min_points", &ObjectsParams::min_points}};

enum Column { kId, kX, kZ, kHeight, kMajor, kMinor, kAngle, kPoints, kVolume, kTruth, kTrueHeight, kError, kColumns };

QTableWidgetItem* cell(const QString& text, double value) {
  auto* item = new QTableWidgetItem(text);
  item->setData(Qt::UserRole, value);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  return item;
}
QTableWidgetItem* metres(double v) { return cell(QString::number(v, 'f', 3), v); }

}  // namespace

ObjectsPanel::ObjectsPanel(QWidget* parent) : QWidget(parent) {
  auto* params_box = new QWidget;
  auto* form = new QFormLayout(params_box);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  ParamRows rows(form, [this] { edited(); });
  // Ranges are wide on purpose: check() judges, so its message (naming the key) is what
  // the user sees, not a silently clamped value.
  rows.addDouble("rect_scale", tr("Rectified scale"), -10, 10, 2, 0.05, "",
                 tr("rect_scale: rectified pixels per lens pixel at the left lens's centre (0.5 = a quarter "
                    "of the pixels, faster, less accurate for small far objects)"));
  rows.addInt("patch_size", tr("Patch size"), -1, 201, 2, " px",
              tr("patch_size: side of the square matching template in rectified pixels (px, odd)"));
  rows.addInt("max_disparity", tr("Max disparity"), -1, 2000, 4, " px",
              tr("max_disparity: disparities 0 … max are searched; 112 ≈ an object 2.2 m tall right below "
                 "a rig 4 m up (px)"));
  cost_ = rows.addCost(tr("Cost"), tr("cost: ssd, zssd (mean removed) or zncc (normalised correlation: a "
                                      "shadow's brightness change cancels)"));
  rows.addDouble("corr_thresh", tr("Corr. threshold"), -1, 65025, 3, 0.05, "",
                 tr("corr_thresh: zncc: the least correlation a match may have, in (0, 1]; ssd/zssd: the "
                    "largest mean squared grey difference per template pixel"));
  subpixel_ = new QCheckBox(tr("Sub-pixel disparity"));
  subpixel_->setToolTip(tr("subpixel: parabola refinement of the best disparity"));
  form->addRow(QString(), subpixel_);
  rows.addDouble("lr_tolerance", tr("Left-right tolerance"), -1, 100, 2, 0.25, " px",
                 tr("lr_tolerance: the left-right consistency check's tolerance (px)"));
  rows.addInt("sample", tr("Sample step"), -1, 100, 1, " px",
              tr("sample: step of the rectified pixels turned into points; around object points every "
                 "matched pixel is (px)"));
  rows.addDouble("min_range", tr("Min range"), -10, 100, 2, 0.1, " m",
                 tr("min_range: points nearer an optical centre are dropped (stray matches along the "
                    "baseline) (m)"));
  rows.addDouble("min_height", tr("Min height"), -10, 10, 3, 0.05, " m",
                 tr("min_height: an object point stands more than this above the background (m)"));
  rows.addDouble("max_height", tr("Max height"), -10, 100, 2, 0.1, " m",
                 tr("max_height: … and at most this far above it (m)"));
  rows.addDouble("max_range", tr("Max range"), -10, 1000, 1, 0.5, " m",
                 tr("max_range: horizontal distance from the rig's centre that is measured (m)"));
  rows.addDouble("cluster_distance", tr("Cluster distance"), -1, 10, 3, 0.01, " m",
                 tr("cluster_distance: points closer than this join one cluster (m)"));
  rows.addInt("min_points", tr("Min points"), -1, 10000000, 50, "",
              tr("min_points: clusters with fewer points are dropped as small lumps (points)"));
  rows.addDouble("height_percentile", tr("Height percentile"), -1, 200, 1, 0.5, " %",
                 tr("height_percentile: the top is this percentile of the object's heights … (%)"));
  rows.addDouble("top_band", tr("Top band"), -1, 10, 3, 0.01, " m",
                 tr("top_band: … and the height is the median of the points within this below it (m)"));
  error_ = rows.addError();

  table_ = new QTableWidget(0, kColumns);
  table_->setHorizontalHeaderLabels({tr("id"), tr("X m"), tr("Z m"), tr("height m"), tr("major m"),
                                     tr("minor m"), tr("angle °"), tr("points"), tr("volume m³"), tr("truth"),
                                     tr("true h m"), tr("error cm")});
  table_->horizontalHeaderItem(kAngle)->setToolTip(tr("heading of the major axis from +Z toward +X (degrees)"));
  table_->horizontalHeaderItem(kMajor)->setToolTip(tr("full major axis of the footprint's equal-moment ellipse (m)"));
  table_->horizontalHeaderItem(kVolume)->setToolTip(
      tr("footprint cells' area × their height above the background (m³)"));
  table_->horizontalHeaderItem(kError)->setToolTip(tr("measured minus true height (cm)"));
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  status_ = new QLabel(tr("No objects computed"));
  status_->setWordWrap(true);
  // Room for the counts and the timings: a wrapped label is not given its second line.
  status_->setMinimumHeight(2 * status_->fontMetrics().lineSpacing() + 4);
  status_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  warnings_ = new QLabel;
  warnings_->setWordWrap(true);
  warnings_->hide();
  auto* results = new QVBoxLayout;
  results->addWidget(table_, 1);
  results->addWidget(warnings_);
  results->addWidget(status_);
  auto* layout = new QHBoxLayout(this);
  layout->addWidget(params_box);
  layout->addLayout(results, 1);

  setParams(ObjectsParams{});
  setTruths({});
  connect(subpixel_, &QCheckBox::toggled, this, &ObjectsPanel::edited);
  connect(cost_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this]() {
    // corr_thresh means another thing for zncc (a correlation) than for ssd/zssd.
    if (!silent_) {
      QDoubleSpinBox* corr = doubleField("corr_thresh");
      silent_ = true;
      corr->setValue(corrThreshForCost(MatchCost(cost_->currentData().toInt()), corr->value(), kZnccDefault,
                                       kSsdDefault));
      silent_ = false;
    }
    edited();
  });
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this]() {
    const QList<QTableWidgetItem*> sel = table_->selectedItems();
    emit objectSelected(sel.isEmpty() ? 0 : table_->item(sel.front()->row(), kId)->data(Qt::UserRole).toInt());
  });
}

QDoubleSpinBox* ObjectsPanel::doubleField(const QString& key) const { return findChild<QDoubleSpinBox*>(key); }
QSpinBox* ObjectsPanel::intField(const QString& key) const { return findChild<QSpinBox*>(key); }

ObjectsParams ObjectsPanel::params() const {
  ObjectsParams p = base_;
  for (const DoubleKey& k : kDoubles) p.*k.member = doubleField(k.key)->value();
  for (const IntKey& k : kInts) p.*k.member = intField(k.key)->value();
  p.cost = MatchCost(cost_->currentData().toInt());
  p.subpixel = subpixel_->isChecked();
  return p;
}

void ObjectsPanel::setParams(const ObjectsParams& p) {
  silent_ = true;
  base_ = p;
  for (const DoubleKey& k : kDoubles) doubleField(k.key)->setValue(p.*k.member);
  for (const IntKey& k : kInts) intField(k.key)->setValue(p.*k.member);
  cost_->setCurrentIndex(cost_->findData(int(p.cost)));
  subpixel_->setChecked(p.subpixel);
  silent_ = false;
  error_->hide();
  error_->clear();
}

void ObjectsPanel::setTruths(std::vector<ObjectTruth> truths) {
  truths_ = std::move(truths);
  for (int c : {kTruth, kTrueHeight, kError}) table_->setColumnHidden(c, truths_.empty());
  fillTable();
}

QString ObjectsPanel::errorText() const { return error_->text(); }
QString ObjectsPanel::statusText() const { return status_->text(); }

QString ObjectsPanel::warningsText() const { return warnings_->isHidden() ? QString() : warnings_->text(); }

void ObjectsPanel::edited() {
  if (silent_) return;
  const ObjectsParams p = params();
  if (showCheck(error_, [&p] { p.check(); }))
    emit paramsChanged(p);
  else
    emit invalidParams(error_->text());
}

void ObjectsPanel::showResult(std::shared_ptr<const ObjectsComputation> computation) {
  shown_ = std::move(computation);
  status_->setStyleSheet(QString());
  status_->setText(shown_ ? ObjectsController::statusLine(*shown_) : tr("No objects computed"));
  showWarnings(warnings_, shown_ ? shown_->warnings : std::vector<Warning>{});
  fillTable();
}

void ObjectsPanel::showMessage(const QString& message) {
  status_->setStyleSheet("color: #e04040;");
  status_->setText(message);
}

void ObjectsPanel::selectObject(int id) {
  for (int row = 0; row < table_->rowCount(); ++row) {
    if (table_->item(row, kId)->data(Qt::UserRole).toInt() == id) {
      table_->selectRow(row);
      return;
    }
  }
  table_->clearSelection();
}

void ObjectsPanel::fillTable() {
  const std::vector<ObjectModel> none;
  const std::vector<ObjectModel>& objects = shown_ ? shown_->result.objects : none;
  const QSignalBlocker block(table_);  // a refill is not a user's selection
  table_->clearContents();
  table_->setRowCount(int(objects.size()));
  for (int row = 0; row < int(objects.size()); ++row) {
    const ObjectModel& o = objects[row];
    table_->setItem(row, kId, cell(QString::number(o.id), o.id));
    table_->setItem(row, kX, metres(o.x));
    table_->setItem(row, kZ, metres(o.z));
    table_->setItem(row, kHeight, metres(o.height));
    table_->setItem(row, kMajor, metres(o.major));
    table_->setItem(row, kMinor, metres(o.minor));
    table_->setItem(row, kAngle, cell(QString::number(o.angle_deg, 'f', 1), o.angle_deg));
    table_->setItem(row, kPoints, cell(QString::number(o.points), o.points));
    table_->setItem(row, kVolume, cell(QString::number(o.volume, 'f', 3), o.volume));
    // The true object whose centroid is nearest, within half a metre (as the accuracy test).
    const ObjectTruth* truth = nullptr;
    double best = 0.5;
    for (const ObjectTruth& t : truths_) {
      const double d = std::hypot(t.x - o.x, t.z - o.z);
      if (d < best) best = d, truth = &t;
    }
    if (!truth) continue;
    auto* label = new QTableWidgetItem(QString::fromStdString(truth->label));
    label->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
    table_->setItem(row, kTruth, label);
    table_->setItem(row, kTrueHeight, metres(truth->height));
    const double error_cm = (o.height - truth->height) * 100.0;
    table_->setItem(row, kError, cell(QString::number(error_cm, 'f', 1), error_cm));
  }
}

void connectObjects(ObjectsController* controller, ObjectsPanel* panel) {
  QObject::connect(panel, &ObjectsPanel::paramsChanged, controller, &ObjectsController::request);
  QObject::connect(panel, &ObjectsPanel::invalidParams, panel, &ObjectsPanel::showMessage);
  QObject::connect(controller, &ObjectsController::resultReady, panel, &ObjectsPanel::showResult);
  QObject::connect(controller, &ObjectsController::failed, panel, &ObjectsPanel::showMessage);
}

}  // namespace fslab::ui
