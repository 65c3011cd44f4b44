// The floor heights in the window (the floor-plane rectification paper): the parameters
// panel, the target area's top view, the rectified images and disparity, the heights map
// and profile, each in its dock; the floor status line of the status bar; the controller
// that recomputes on every change. The shell (ui/main_window.h) feeds it the workspace,
// new frames and new rigs.
#pragma once

#include <memory>
#include <optional>

#include <QObject>
#include <QString>

#include "core/io/floor_params.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "ui/app_context.h"

class QLabel;

namespace fslab::ui {

class FloorController;
struct FloorComputation;
class FloorParamsPanel;
class FloorResultsView;
class HeightsPanel;
class TargetAreaView;

class FloorFeature : public QObject {
  Q_OBJECT

 public:
  // Adds the docks to ctx.window (the top view under ctx.scene_dock).
  explicit FloorFeature(const AppContext& ctx);

  FloorController* controller() const { return controller_; }
  FloorParamsPanel* paramsPanel() const { return params_panel_; }
  TargetAreaView* topView() const { return top_view_; }
  FloorResultsView* resultsView() const { return results_; }
  HeightsPanel* heightsPanel() const { return heights_; }
  // The floor status line (for the status bar): psize, sizes, timings, warnings; errors.
  QLabel* statusLabel() const { return label_; }

  // A new workspace (ctx.workspace): the views cleared, its rig measured with its
  // parameters (or target area) and `tracking` landmarks (empty: no pose tracking).
  void showWorkspace(const Landmarks& tracking);
  // A new rig (ctx.workspace->rig): measured again when a target area is chosen.
  void showRig();
  // A new pair of the workspace (ctx.workspace->left/right, fields); `layout_changed`:
  // fields where there were none or the other way round.
  void showFrame(bool layout_changed);
  // Shows `params` in the panel and recomputes (the target area in the top view too).
  void applyParams(const FloorParams& params);
  // The floor parameters in use, or nullopt before a target area was chosen.
  std::optional<FloorParams> currentParams() const;
  // Runs the current parameters again when there are any.
  void requestAgain();
  void setTracking(const Landmarks& landmarks);

 signals:
  // A frame was measured with tracked poses: ctx.workspace->rig holds them (the scene and
  // the top view show them already).
  void rigTracked();

 private:
  void showComputation();
  void showError(const QString& message);

  AppContext ctx_;
  FloorController* controller_;
  FloorParamsPanel* params_panel_;
  TargetAreaView* top_view_;
  FloorResultsView* results_;
  HeightsPanel* heights_;
  QLabel* label_;
};

}  // namespace fslab::ui
