// The application window: the stereo images in the centre, the 3D scene in a dock, a
// status bar with the cursor's pixel and the running job's progress. Each task has its
// own widget (stereo_view, scene_view_3d, …); this class only lays them out, owns the
// workspace and starts jobs through the JobController.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include <QMainWindow>
#include <QString>

#include "core/capture/source_spec.h"
#include "core/objects/objects_pipeline.h"
#include "core/tasks/exports.h"
#include "core/tasks/workspace.h"

class QAction;
class QDockWidget;
class QLabel;
class QProgressBar;
class QSpinBox;
class QTimer;
class QToolBar;
class QToolButton;

namespace fslab::ui {

class FloorController;
struct FloorComputation;
class FloorParamsPanel;
class FloorResultsView;
class HeightsPanel;
class ObjectsController;
struct ObjectsComputation;
class ObjectsPanel;
class CalibrationPage;
class JobController;
class LandmarkPanel;
class LiveSource;
class SceneView3D;
class SessionManager;
class StereoView;
class TargetAreaView;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  StereoView* stereoView() const { return stereo_; }
  SceneView3D* sceneView() const { return scene_; }
  JobController* jobs() const { return jobs_; }
  FloorController* floor() const { return floor_; }
  FloorParamsPanel* floorParamsPanel() const { return params_panel_; }
  TargetAreaView* targetAreaView() const { return top_view_; }
  FloorResultsView* floorResultsView() const { return results_; }
  HeightsPanel* heightsPanel() const { return heights_; }
  ObjectsController* objects() const { return objects_; }
  ObjectsPanel* objectsPanel() const { return objects_panel_; }
  // The road scene of seed 001 with its empty background: objects measured, cylindroids
  // in 3D, the objects table with the truth. `keep_workspace`: only (re)load the objects
  // input for the road workspace already shown (a reopened session).
  void openRoadDemo(bool keep_workspace = false);
  // The calibration page (created on first use, in its own window).
  CalibrationPage* calibrationPage();
  // Saves the pair shown (a live frame, typically) as the next calibration view in the
  // capture folder (left-NNN.png, right-NNN.png) and adds it to the calibration page's
  // images. False, with a message, when no pair is shown or it cannot be written.
  bool captureCalibrationView();

  // Objects on the user's own frames (the Objects menu), as `fslab-cli objects`: frames of
  // the empty scene are added to the background, then the shown frame is measured, and
  // with a live source or a recording every new frame after it (the background stays).
  // A mixed source's fields are measured as the mixed frame they came from.
  int addObjectsBackground();  // the number of background frames now; 0 if none is shown
  bool measureObjects();       // false (with a message) without a frame or a background
  void clearObjectsBackground();
  int objectsBackgroundFrames() const { return static_cast<int>(objects_background_.size()); }
  QString calibrationCaptureFolder() const { return capture_folder_; }
  LandmarkPanel* landmarkPanel() const { return landmark_panel_; }
  SessionManager* sessions() const { return sessions_; }
  LiveSource* live() const { return live_; }
  // The floor status line (psize, rectified size, valid share, stage timings).
  QString floorStatus() const;
  // The ruler's last reading ("0.512 m, height difference +35 mm"), "" when none.
  QString rulerText() const { return ruler_text_; }
  // Shows and raises the dock `name` ("floorParams", "landmarks", "heights", "floorResults",
  // "objects", "scene", "targetArea"); false for an unknown name.
  bool raiseDock(const QString& name);
  // A job, a floor or an objects computation is running or pending.
  bool busy() const;
  const Workspace& workspace() const { return workspace_; }

  // Shows `workspace`: images, image circles and landmark markers in the stereo view,
  // rig, landmarks and target area in the 3D view. Emits workspaceChanged().
  void setWorkspace(Workspace workspace);

  // A new rig (a pose solve, a rig file): overlays, 3D view, top view and heights follow.
  void applyRig(const Rig& rig);
  // Pose → Track the pose on every frame: each frame's poses are refined from the
  // landmarks found in it, starting from the last frame's (FloorController::setTracking).
  void setPoseTracking(bool on);
  bool poseTracking() const;
  void setLandmarks(const Landmarks& landmarks);
  void setObservations(const Observations& observations);
  // Shows `params` in the panel and recomputes (the target area in the top view too).
  void applyFloorParams(const FloorParams& params);
  // The floor parameters in use, or nullopt before a target area was chosen.
  std::optional<FloorParams> currentFloorParams() const;
  // Another pair for the same rig (a recording's frame, a live frame): the images and
  // the heights follow, the rig, landmarks, picks and parameters stay. A pair of another
  // size than the rig's is refused with a message.
  // A live or recorded frame; fields: the two fields of a mixed frame (Workspace::fields).
  void showFrame(const cv::Mat& left, const cv::Mat& right, long index, bool fields = false,
                 bool swap_fields = false);
  // Opens live cameras (or any SOURCE of the spec) with the window's rig; for
  // "synthetic:floor|road" without a rig, the scene's rig and landmarks. The request's
  // settings are the camera settings `fslab-cli record` takes.
  void openLiveSource(const capture::CaptureRequest& request);
  void openLiveSource(const QString& spec);
  void stopLiveSource();
  // File → Record live frames: every pair of the live source from now on into `dir` (a
  // new or empty folder), as `fslab-cli record` writes it, with the window's rig in its
  // session.json; false (and a message) without a live source. Ends with stopRecording(),
  // the source's end or a fault; recordingFinished() then.
  bool startRecording(const QString& dir);
  void stopRecording();
  bool isRecording() const;
  // The folder of the last recording that ended here ("" before): File → Open the last
  // recording opens it (the live source is stopped first).
  QString lastRecording() const { return last_recording_; }
  void openLastRecording();

  // Errors also open a message box (false for --screenshot and tests: status bar only).
  bool interactive() const { return interactive_; }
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
  void createMenus();
  void createStatusBar();
  void showOverlays();
  void saveScreenshotDialog();
  // One view's picture (taken now) to a PNG the user names.
  void saveViewDialog(const QString& what, const QString& name, const QImage& image);
  void createFloorDocks();
  void showFloorComputation();
  void createLandmarkDock();
  void createFrameToolBar();
  void openLiveSourceDialog();
  void recordDialog();
  void showRecordingState();
  // "Export &heights CSV…": an export's File menu entry.
  static QString exportMenuText(const std::string& menu_text);
  // Writes `spec`'s file for the latest floor result after a save dialog.
  void exportDialog(const ExportSpec<FloorExportSource>& spec);
  // Same for the latest objects result.
  void exportObjectsDialog(const ExportSpec<ObjectsExportSource>& spec);
  // Asks for a path (the last export folder first); "" when the user cancels.
  QString askExportPath(const QString& title, const QString& name, const QString& filter);
  void runExport(const QString& title, const QString& path, const std::function<void()>& write);
  void createObjectsDock();
  void showPixel(const QString& camera, const QPointF& pixel);

  StereoView* stereo_;
  SceneView3D* scene_;
  QDockWidget* scene_dock_;
  JobController* jobs_;
  FloorController* floor_;
  FloorParamsPanel* params_panel_ = nullptr;
  TargetAreaView* top_view_ = nullptr;
  FloorResultsView* results_ = nullptr;
  HeightsPanel* heights_ = nullptr;
  ObjectsController* objects_ = nullptr;
  ObjectsPanel* objects_panel_ = nullptr;
  QDockWidget* objects_dock_ = nullptr;
  std::vector<FrameImages> objects_background_;
  bool objects_follow_frames_ = false;  // measureObjects() on a live source or recording
  QWidget* calibration_window_ = nullptr;
  CalibrationPage* calibration_page_ = nullptr;
  std::optional<Rig> calibrated_rig_;
  QString capture_folder_;
  int captured_views_ = 0;
  std::optional<Eigen::Vector3d> ruler_start_;
  QAction* use_calibrated_action_ = nullptr;
  QAction* track_pose_action_ = nullptr;
  LandmarkPanel* landmark_panel_ = nullptr;
  QLabel* floor_label_ = nullptr;
  Workspace workspace_;
  bool save_settings_ = true;
  bool interactive_ = true;
  SessionManager* sessions_ = nullptr;
  LiveSource* live_ = nullptr;
  QAction* record_action_ = nullptr;
  QAction* open_last_recording_action_ = nullptr;
  QString last_recording_;  // the folder the last recording of this window went to
  QLabel* record_label_ = nullptr;
  QTimer* record_timer_ = nullptr;
  QString ruler_text_;
  QToolBar* frame_bar_ = nullptr;
  QSpinBox* frame_spin_ = nullptr;

  QAction* open_demo_action_ = nullptr;
  QLabel* pixel_label_ = nullptr;
  QProgressBar* progress_bar_ = nullptr;
  QToolButton* cancel_button_ = nullptr;
  QTimer* progress_delay_ = nullptr;
};

}  // namespace fslab::ui
