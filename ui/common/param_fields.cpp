#include "ui/common/param_fields.h"

#include <type_traits>
#include <utility>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QSpinBox>

#include "core/util/error.h"

namespace fslab::ui {
namespace {

// A spin box's row; `decimals` applies to a QDoubleSpinBox only.
template <typename Box, typename T>
Box* addSpinRow(QFormLayout* form, const std::function<void()>& edited, const QString& key, const QString& label,
                T min, T max, int decimals, T step, const QString& suffix, const QString& tip) {
  auto* box = new Box;
  box->setObjectName(key);
  box->setRange(min, max);
  if constexpr (std::is_same_v<Box, QDoubleSpinBox>) box->setDecimals(decimals);
  box->setSingleStep(step);
  box->setSuffix(suffix);
  box->setToolTip(tip);
  box->setKeyboardTracking(false);
  QObject::connect(box, qOverload<T>(&Box::valueChanged), form, edited);
  form->addRow(label, box);
  return box;
}

}  // namespace

ParamRows::ParamRows(QFormLayout* form, std::function<void()> edited)
    : form_(form), edited_(std::move(edited)) {}

QDoubleSpinBox* ParamRows::addDouble(const QString& key, const QString& label, double min, double max,
                                     int decimals, double step, const QString& suffix, const QString& tip) {
  return addSpinRow<QDoubleSpinBox, double>(form_, edited_, key, label, min, max, decimals, step, suffix, tip);
}

QSpinBox* ParamRows::addInt(const QString& key, const QString& label, int min, int max, int step,
                            const QString& suffix, const QString& tip) {
  return addSpinRow<QSpinBox, int>(form_, edited_, key, label, min, max, 0, step, suffix, tip);
}

QComboBox* ParamRows::addCost(const QString& label, const QString& tip) {
  auto* cost = new QComboBox;
  for (MatchCost c : {MatchCost::kSsd, MatchCost::kZssd, MatchCost::kZncc})
    cost->addItem(QString::fromUtf8(matchCostName(c).data(), int(matchCostName(c).size())), int(c));
  cost->setToolTip(tip);
  form_->addRow(label, cost);
  return cost;
}

QLabel* ParamRows::addError() {
  auto* error = new QLabel;
  error->setWordWrap(true);
  error->setStyleSheet("color: #e04040;");
  error->hide();
  form_->addRow(error);
  return error;
}

bool showCheck(QLabel* error, const std::function<void()>& check) {
  try {
    check();
  } catch (const InputError& e) {
    error->setText(QString::fromStdString(e.what()));
    error->show();
    return false;
  }
  error->hide();
  error->clear();
  return true;
}

double corrThreshForCost(MatchCost cost, double corr_thresh, double zncc_default, double ssd_default) {
  const bool zncc = cost == MatchCost::kZncc;
  if (zncc == (corr_thresh <= 1.0)) return corr_thresh;
  return zncc ? zncc_default : ssd_default;
}

}  // namespace fslab::ui
