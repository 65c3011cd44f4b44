// The objects of Yamaguchi's chapter in the GUI: the key ObjectsParams (fslab.objects.v1) as spin
// boxes, a check box and a combo; a table of the measured objects; a status line with the
// stage timings. Every edit emits paramsChanged() with the whole set when
// ObjectsParams::check() accepts it; otherwise the panel shows check()'s message (it names
// the key) and emits invalidParams(message) instead. Keys without a field keep the values
// of the last setParams().
//
// Table columns: id, X, Z, height, major, minor, angle, points, volume (metres, degrees,
// m³), and with
// truths (demo scenes) the nearest true object within 0.5 m: its label, true height and
// the height error in cm. Switching the cost between zncc and ssd/zssd resets corr_thresh
// to that kind's default (0.6, 400).
//
//   connectObjects(controller, panel);  // edits → request, results → table, errors → status
#pragma once

#include <memory>
#include <vector>

#include <QString>
#include <QWidget>

#include "core/objects/objects_params.h"
#include "core/synth/truth.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;
class QTableWidget;

namespace fslab::ui {

struct ObjectsComputation;
class ObjectsController;

class ObjectsPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ObjectsPanel(QWidget* parent = nullptr);

  // The fields' values over the last setParams() (not checked).
  ObjectsParams params() const;
  // Shows `params` without emitting paramsChanged().
  void setParams(const ObjectsParams& params);
  // The true objects of a demo scene (objectTruths); empty: no truth columns.
  void setTruths(std::vector<ObjectTruth> truths);

  // The message shown for invalid values; empty while they are valid.
  QString errorText() const;
  QString statusText() const;
  // The amber warnings' text ("" when the shown result has none).
  QString warningsText() const;

  // The fields by key, for tests: "rect_scale", "corr_thresh", "lr_tolerance",
  // "min_range", "min_height", "max_height", "max_range", "cluster_distance",
  // "height_percentile", "top_band" (QDoubleSpinBox); "patch_size", "max_disparity",
  // "sample", "min_points" (QSpinBox).
  QDoubleSpinBox* doubleField(const QString& key) const;
  QSpinBox* intField(const QString& key) const;
  QComboBox* costField() const { return cost_; }
  QCheckBox* subpixelField() const { return subpixel_; }
  QTableWidget* table() const { return table_; }

 public slots:
  // Fills the table and the status line (ObjectsController::statusLine).
  void showResult(std::shared_ptr<const fslab::ui::ObjectsComputation> computation);
  // A failure of the computation: shown in the status line; the table stays.
  void showMessage(const QString& message);
  // Selects the row of object `id` (e.g. picked in a 3D view); no row for an unknown id.
  void selectObject(int id);

 signals:
  void paramsChanged(const fslab::ObjectsParams& params);
  void invalidParams(const QString& message);
  // The selected row's object id; 0 when the selection is cleared.
  void objectSelected(int id);

 private:
  void edited();
  void fillTable();

  QComboBox* cost_;
  QCheckBox* subpixel_;
  QLabel* error_;
  QLabel* status_;
  QLabel* warnings_;  // the shown frame's warnings, amber (hidden without)
  QTableWidget* table_;
  ObjectsParams base_;  // keys without a field
  std::vector<ObjectTruth> truths_;
  std::shared_ptr<const ObjectsComputation> shown_;
  bool silent_ = false;
};

// Panel edits request a computation; results fill the table; failures show in its status.
void connectObjects(ObjectsController* controller, ObjectsPanel* panel);

}  // namespace fslab::ui
