// What SessionManager needs from the window it opens and saves for: the state to save
// (the workspace and the floor parameters in use), the ways to restore it (a workspace,
// a new frame, rig, landmarks, observations or parameters; a live source or the road
// demo's objects to start again), the job controller that loads, and where messages go.
// MainWindow implements it; a test can implement it without a window.
#pragma once

#include <optional>

#include <QString>

#include "core/capture/source_spec.h"
#include "core/io/floor_params.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"

class QWidget;

namespace fslab {
struct Workspace;  // core/tasks/workspace.h
}  // namespace fslab

namespace fslab::ui {

class JobController;

class SessionHost {
 public:
  virtual ~SessionHost() = default;

  // Saving.
  virtual const Workspace& workspace() const = 0;
  virtual std::optional<FloorParams> currentFloorParams() const = 0;

  // Restoring.
  virtual void setWorkspace(Workspace workspace) = 0;
  virtual void showFrame(const cv::Mat& left, const cv::Mat& right, long index, bool fields, bool swap_fields) = 0;
  virtual void applyRig(const Rig& rig) = 0;
  virtual void setLandmarks(const Landmarks& landmarks) = 0;
  virtual void setObservations(const Observations& observations) = 0;
  virtual void applyFloorParams(const FloorParams& params) = 0;
  virtual void openLiveSource(const CaptureRequest& request) = 0;
  virtual void openRoadDemo(bool keep_workspace) = 0;

  // Loading and messages.
  virtual JobController* jobs() const = 0;
  virtual QWidget* dialogParent() = 0;
  virtual void showStatus(const QString& text, int timeout_ms) = 0;
  // "title: text" in the status bar, kept as a warning, and a message box when interactive.
  virtual void showWarning(const QString& title, const QString& text) = 0;
  // Errors also open a message box.
  virtual bool interactive() const = 0;
};

}  // namespace fslab::ui
