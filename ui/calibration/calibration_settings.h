// The calibration page's choices: the board (checkerboard COLSxROWS inner corners, or
// ChArUco COLSxROWS squares with marker size and dictionary; square size in metres) and
// the model (every model core/calib calibrates, polynomial terms, outlier dropping, and
// whether the stereo step keeps each camera's own intrinsics). They build the same
// BoardSpec and CalibOptions as `fslab-cli calibrate --board --model`.
#pragma once

#include <QWidget>

#include "core/calib/board.h"
#include "core/calib/calibrate.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace fslab::ui {

class CalibrationSettings : public QWidget {
  Q_OBJECT

 public:
  explicit CalibrationSettings(QWidget* parent = nullptr);

  // Through BoardSpec::parse, so a bad board is the same InputError as on the CLI.
  BoardSpec board() const;
  void setBoard(const BoardSpec& board);
  // progress and cancel are left empty (the page fills them).
  CalibOptions options() const;
  void setOptions(const CalibOptions& options);

 signals:
  void boardChanged();

 private:
  void updateEnabled();

  QComboBox* kind_;
  QSpinBox* cols_;
  QSpinBox* rows_;
  QLabel* size_label_;
  QDoubleSpinBox* square_m_;
  QDoubleSpinBox* marker_m_;
  QComboBox* dictionary_;
  QComboBox* model_;
  QSpinBox* terms_;
  QCheckBox* drop_outliers_;
  QCheckBox* fix_intrinsics_;
};

}  // namespace fslab::ui
