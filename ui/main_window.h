// The application window, a shell that builds the features and lays them out: the stereo
// images in the centre, the 3D scene in a dock, the status bar with the cursor's pixel and
// the running job's progress. Each feature (ui/floor, objects, capture, calibration, pose,
// session; ui/views/ruler_tool) owns its state, docks, menu entries and actions; the
// shell owns the workspace on show and passes a new workspace, frame or rig to each.
// The accessors and one-line forwards below are the features' public faces (tests and
// app/gui/main.cpp use them).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>

#include <QMainWindow>
#include <QString>

#include "core/capture/source_spec.h"
#include "core/objects/objects_pipeline.h"
#include "core/tasks/exports.h"
#include "core/tasks/workspace.h"
#include "ui/app_context.h"
#include "ui/calibration/calibration_feature.h"
#include "ui/capture/capture_feature.h"
#include "ui/floor/floor_feature.h"
#include "ui/objects/objects_feature.h"
#include "ui/pose/pose_feature.h"
#include "ui/session/session_host.h"
#include "ui/views/ruler_tool.h"

class QAction;
class QDockWidget;
class QLabel;

namespace fslab::ui {

struct FloorComputation;
struct ObjectsComputation;
class CalibrationPage;
class FrameBar;
class HelpDialog;
class JobController;
class MessageLog;
class SceneView3D;
class SessionManager;
class StereoView;

class MainWindow : public QMainWindow, public SessionHost {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  StereoView* stereoView() const { return stereo_; }
  SceneView3D* sceneView() const { return scene_; }
  JobController* jobs() const override { return jobs_; }
  SessionManager* sessions() const { return sessions_; }
  // Every status-bar message and warning with its time (View → Messages).
  MessageLog* messages() const { return messages_; }

  // The floor heights (ui/floor/floor_feature.h).
  FloorController* floor() const { return floor_->controller(); }
  FloorParamsPanel* floorParamsPanel() const { return floor_->paramsPanel(); }
  TargetAreaView* targetAreaView() const { return floor_->topView(); }
  FloorResultsView* floorResultsView() const { return floor_->resultsView(); }
  HeightsPanel* heightsPanel() const { return floor_->heightsPanel(); }
  // The floor status line (psize, rectified size, valid share, stage timings).
  QString floorStatus() const;
  // Shows `params` in the panel and recomputes (the target area in the top view too).
  void applyFloorParams(const FloorParams& params) override;
  // The floor parameters in use, or nullopt before a target area was chosen.
  std::optional<FloorParams> currentFloorParams() const override { return floor_->currentParams(); }

  // The objects (ui/objects/objects_feature.h).
  ObjectsController* objects() const { return objects_->controller(); }
  ObjectsPanel* objectsPanel() const { return objects_->panel(); }
  void openRoadDemo(bool keep_workspace = false) override { objects_->openRoadDemo(keep_workspace); }
  int addObjectsBackground() { return objects_->addBackground(); }
  bool measureObjects() { return objects_->measure(); }
  void clearObjectsBackground() { objects_->clearBackground(); }
  int objectsBackgroundFrames() const { return objects_->backgroundFrames(); }

  // Calibration (ui/calibration/calibration_feature.h).
  CalibrationPage* calibrationPage() { return calibration_->page(); }
  bool captureCalibrationView() { return calibration_->captureView(); }
  QString calibrationCaptureFolder() const { return calibration_->captureFolder(); }

  // The pose (ui/pose/pose_feature.h).
  LandmarkPanel* landmarkPanel() const { return pose_->panel(); }
  // Pose → Track the pose on every frame: each frame's poses are refined from the
  // landmarks found in it, starting from the last frame's (FloorController::setTracking).
  void setPoseTracking(bool on) { pose_->setTracking(on); }
  bool poseTracking() const { return pose_->tracking(); }
  void setLandmarks(const Landmarks& landmarks) override;
  void setObservations(const Observations& observations) override;

  // Live cameras and recording (ui/capture/capture_feature.h).
  LiveSource* live() const { return capture_->live(); }
  void openLiveSource(const CaptureRequest& request) override { capture_->openLiveSource(request); }
  void openLiveSource(const QString& spec) {
    CaptureRequest request;
    request.source = spec.toStdString();
    openLiveSource(request);
  }
  void stopLiveSource() { capture_->stopLiveSource(); }
  bool startRecording(const QString& dir) { return capture_->startRecording(dir); }
  void stopRecording() { capture_->stopRecording(); }
  bool isRecording() const { return capture_->isRecording(); }
  QString lastRecording() const { return capture_->lastRecording(); }
  void openLastRecording() { capture_->openLastRecording(); }

  // The ruler's last reading ("0.512 m, height difference +35 mm"), "" when none.
  QString rulerText() const { return ruler_->text(); }
  // Shows and raises the dock `name` ("floorParams", "landmarks", "heights", "floorResults",
  // "objects", "messages", "scene", "targetArea"); false for an unknown name.
  bool raiseDock(const QString& name);
  // A job, a floor or an objects computation is running or pending.
  bool busy() const;
  const Workspace& workspace() const override { return workspace_; }

  // Shows `workspace`: images, image circles and landmark markers in the stereo view,
  // rig, landmarks and target area in the 3D view. Emits workspaceChanged().
  void setWorkspace(Workspace workspace) override;
  // A new rig (a pose solve, a rig file): overlays, 3D view, top view and heights follow.
  void applyRig(const Rig& rig) override;
  // Another pair for the same rig (a recording's frame, a live frame): the images and
  // the heights follow, the rig, landmarks, picks and parameters stay. A pair of another
  // size than the rig's is refused with a message.
  // A live or recorded frame; fields: the two fields of a mixed frame (Workspace::fields).
  void showFrame(const cv::Mat& left, const cv::Mat& right, long index, bool fields = false,
                 bool swap_fields = false) override;

  // Help → About fslab, User guide, Keyboard shortcuts: the window shown (nullptr when the
  // guide is not found: a warning names where it was looked for).
  HelpDialog* showAbout();
  HelpDialog* showUserGuide();
  HelpDialog* showShortcuts();

  // The session has changes since it was opened or saved (SessionManager::modified; the
  // title's "*"). Closing then asks Save / Discard / Cancel, when interactive.
  bool hasUnsavedChanges() const;
  // The shown profile (Heights dock) as CSV, after a save dialog (File → Export profile CSV).
  void exportProfileDialog();
  // Writes the shown profile to `path` (docs/formats.md, "Height profile — CSV"). Throws
  // InputError naming the path when there is no profile or it cannot be written.
  void exportProfile(const QString& path) const;

  // Errors also open a message box (false for --screenshot and tests: status bar only).
  bool interactive() const override { return interactive_; }
  void setInteractive(bool on) { interactive_ = on; }

  // Window geometry and dock state (QSettings). Screenshots and tests leave them alone.
  void restoreSettings();
  void setSaveSettingsOnClose(bool save) { save_settings_ = save; }

  // The whole window, 3D content included.
  QImage grabScreenshot();
  // Saves grabScreenshot() as a PNG, atomically. Throws InputError naming the path.
  void saveScreenshot(const QString& path);

 public slots:
  // Renders the built-in scene on a worker thread; the window stays responsive and shows
  // progress. workspaceChanged() follows on success, jobs()->failed() otherwise.
  void openBuiltinScene(const QString& name);
  void openDemoScene() { openBuiltinScene("floor"); }

 signals:
  void workspaceChanged();

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  // SessionHost.
  QWidget* dialogParent() override { return this; }
  void showStatus(const QString& text, int timeout_ms) override;
  void showWarning(const QString& title, const QString& text) override;

  void connectFeatures();
  void createMenus();
  void addFileMenu();
  void addViewMenu();
  void addHelpMenu();
  // Asks Save / Discard / Cancel for unsaved changes; true when the window may close.
  bool confirmClose();
  void createStatusBar();
  void saveScreenshotDialog();
  // One view's picture (taken now) to a PNG the user names.
  void saveViewDialog(const QString& what, const QString& name, const QImage& image);
  // "Export &heights CSV…": an export's File menu entry.
  static QString exportMenuText(const std::string& menu_text);
  // Writes `spec`'s file for the latest floor result after a save dialog.
  void exportDialog(const ExportSpec<FloorExportSource>& spec);
  // Same for the latest objects result.
  void exportObjectsDialog(const ExportSpec<ObjectsExportSource>& spec);
  // Same for what a view shows (viewExports(): the profile's CSV); the view's own message
  // in the status bar when it shows nothing.
  void exportViewDialog(const ExportSpec<ProfileExportSource>& spec);
  // Writes `spec`'s file of the view at `path`; InputError naming the path when the view
  // shows nothing.
  void exportView(const ExportSpec<ProfileExportSource>& spec, const QString& path) const;
  void showPixel(const QString& camera, const QPointF& pixel);

  StereoView* stereo_;
  SceneView3D* scene_;
  QDockWidget* scene_dock_;
  JobController* jobs_;
  Workspace workspace_;
  bool save_settings_ = true;
  bool interactive_ = true;
  MessageLog* messages_;
  AppContext ctx_;
  // The features, in the order their docks are laid out.
  FloorFeature* floor_;
  PoseFeature* pose_;
  ObjectsFeature* objects_;
  CaptureFeature* capture_;
  CalibrationFeature* calibration_;
  RulerTool* ruler_;
  SessionManager* sessions_;
  FrameBar* frame_bar_ = nullptr;
  QDockWidget* messages_dock_ = nullptr;
  QAction* messages_action_ = nullptr;  // View → Messages: the log's tab in front
  QAction* open_demo_action_ = nullptr;
  QLabel* pixel_label_ = nullptr;
};

}  // namespace fslab::ui
