// The floor-height parameters (spec "Floor-height parameters") as spin boxes, a check
// box and a combo: one field per key of fslab.floor.v1. Every edit emits paramsChanged()
// with the whole set when FloorParams::check() accepts it; otherwise the panel shows
// check()'s message (it names the key) and emits invalidParams(message) instead.
//
// Switching the cost between zncc and ssd/zssd resets corr_thresh to that kind's default.
// Lengths are shown in the units a lab user thinks in: the target area in metres,
// height_resolution and grid_cell in millimetres; the FloorParams are always metres.
#pragma once

#include <QString>
#include <QWidget>

#include "core/io/floor_params.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace fslab::ui {

class FloorParamsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit FloorParamsPanel(QWidget* parent = nullptr);

  // The fields' values (not checked).
  FloorParams params() const;
  // Shows `params` without emitting paramsChanged(); `extra` is kept and passed on.
  void setParams(const FloorParams& params);
  // Only the target area (e.g. from a drag in the top view); emits as an edit does.
  void setTargetArea(const TargetArea& area);

  // The message shown for invalid values; empty while they are valid.
  QString errorText() const;

  // The fields by key, for tests: "center_x", "center_z", "width", "length",
  // "direction_deg", "height_resolution", "max_height", "corr_thresh", "grid_cell"
  // (QDoubleSpinBox); "patch_size", "sample" (QSpinBox).
  QDoubleSpinBox* doubleField(const QString& key) const;
  QSpinBox* intField(const QString& key) const;
  QComboBox* costField() const { return cost_; }
  QCheckBox* subpixelField() const { return subpixel_; }

 signals:
  void paramsChanged(const fslab::FloorParams& params);
  void invalidParams(const QString& message);

 private:
  void edited();

  QDoubleSpinBox *cx_, *cz_, *width_, *length_, *direction_, *resolution_, *max_height_, *corr_,
      *grid_cell_;
  QSpinBox *patch_, *sample_;
  QCheckBox* subpixel_;
  QComboBox* cost_;
  QLabel* error_;
  nlohmann::json extra_;
  // Kept from setParams (no field of its own yet): a file's subpixel_method survives edits.
  SubpixelMethod subpixel_method_ = SubpixelMethod::kRefined;
  bool silent_ = false;
};

}  // namespace fslab::ui
