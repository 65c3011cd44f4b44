// What the parameter panels (FloorParamsPanel, ObjectsPanel) build alike: a QFormLayout
// row per parameter key, the red line that shows check()'s message, and corr_thresh's
// reset when the cost switches between zncc and ssd/zssd.
//
// A field is a spin box named by its key (the panels, and their tests, find fields by
// it), with the unit as its suffix and the key's meaning as its tooltip. Keyboard tracking
// is off: one recomputation per value, not per keystroke.
//
//   ParamRows rows(form, [this] { edited(); });
//   QDoubleSpinBox* width = rows.addDouble("width", tr("Width"), -10, 50, 3, 0.05, " m", tr("…"));
#pragma once

#include <functional>

#include <QString>

#include "core/io/floor_params.h"  // MatchCost

class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QSpinBox;

namespace fslab::ui {

// Adds rows to `form`; every value a spin box takes calls `edited`.
class ParamRows {
 public:
  ParamRows(QFormLayout* form, std::function<void()> edited);

  // `suffix` is the unit with its leading space (" m", " px"), or "" for none.
  QDoubleSpinBox* addDouble(const QString& key, const QString& label, double min, double max, int decimals,
                            double step, const QString& suffix, const QString& tip);
  QSpinBox* addInt(const QString& key, const QString& label, int min, int max, int step, const QString& suffix,
                   const QString& tip);
  // The cost combo: ssd, zssd, zncc, each with int(MatchCost) as its data. Not connected:
  // the panel connects it (see corrThreshForCost).
  QComboBox* addCost(const QString& label, const QString& tip);
  // The label for check()'s message, word-wrapped, red, hidden, in a row of its own.
  QLabel* addError();

 private:
  QFormLayout* form_;
  std::function<void()> edited_;
};

// Runs `check` (a parameter set's check()). On an InputError shows its message (it names
// the key) in `error` and returns false; otherwise hides and clears `error`, returns true.
bool showCheck(QLabel* error, const std::function<void()>& check);

// corr_thresh means a correlation for zncc (at most 1) and a mean squared grey difference
// for ssd/zssd: after the cost became `cost`, `corr_thresh` if it already is of that
// kind, else that kind's default.
double corrThreshForCost(MatchCost cost, double corr_thresh, double zncc_default, double ssd_default);

}  // namespace fslab::ui
