#include "ui/main_window.h"

#include <cmath>

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QInputDialog>
#include <QMimeData>
#include <QScrollArea>
#include <QSpinBox>
#include <QToolBar>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>

#include "core/floor/floor_output.h"
#include "core/io/image_io.h"
#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/util/error.h"
#include "ui/floor_controller.h"
#include "ui/floor_export.h"
#include "ui/floor_params_panel.h"
#include "ui/floor_results_view.h"
#include "ui/height_map_view.h"
#include "ui/heights_panel.h"
#include "ui/profile_view.h"
#include "ui/objects_controller.h"
#include "ui/objects_export.h"
#include "ui/objects_panel.h"
#include "ui/calibration_page.h"
#include "ui/image_view.h"
#include "ui/job_controller.h"
#include "ui/landmark_panel.h"
#include "ui/live_source.h"
#include "ui/live_source_dialog.h"
#include "core/synth/scene.h"
#include "ui/overlays.h"
#include "ui/scene_view_3d.h"
#include "ui/screenshot.h"
#include "ui/session_manager.h"
#include "ui/stereo_view.h"
#include "ui/target_area_view.h"
#include "ui/warnings_label.h"

namespace fslab::ui {
namespace {

// The shown frame as the objects pipeline takes it: a pair, or a mixed source's fields.
FrameImages shownFrame(const Workspace& w) {
  if (w.fields) return FrameImages::mixedFields(w.left, w.right, w.title);
  return FrameImages::pair(w.left, w.right, w.title);
}


// F3D's habit: a progress bar only for work that takes longer than a moment.
constexpr int kProgressDelayMs = 300;

const QColor kObservedColor(255, 220, 40);
const QColor kPredictedColor(80, 255, 120);
const QColor kTargetAreaColor(255, 60, 220);

}  // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      stereo_(new StereoView),
      scene_(new SceneView3D),
      scene_dock_(new QDockWidget(tr("3D scene"))),
      jobs_(new JobController(this)),
      floor_(new FloorController(this)),
      sessions_(new SessionManager(this)),
      live_(new LiveSource(this)) {
  setWindowTitle("fslab");
  setAcceptDrops(true);
  setCentralWidget(stereo_);
  scene_dock_->setObjectName("sceneDock");
  scene_dock_->setWidget(scene_);
  addDockWidget(Qt::RightDockWidgetArea, scene_dock_);
  createFloorDocks();
  createLandmarkDock();
  createObjectsDock();
  createMenus();
  createFrameToolBar();
  createStatusBar();
  resize(1600, 900);
  resizeDocks({scene_dock_}, {520}, Qt::Horizontal);

  connect(stereo_, &StereoView::pixelHovered, this, &MainWindow::showPixel);
  // The ruler: the first Ctrl+click sets one end, the second the other and reads it.
  connect(scene_, &SceneView3D::pointPicked, this, [this](const Eigen::Vector3d& p) {
    if (!ruler_start_) {
      ruler_start_ = p;
      scene_->setRuler(std::make_pair(p, p));
      statusBar()->showMessage(tr("Ruler from (%1, %2, %3) m: Ctrl+click the other end")
                                   .arg(p.x(), 0, 'f', 3).arg(p.y(), 0, 'f', 3).arg(p.z(), 0, 'f', 3), 10000);
      return;
    }
    const Eigen::Vector3d a = *ruler_start_;
    ruler_start_.reset();
    scene_->setRuler(std::make_pair(a, p));
    const Eigen::Vector3d d = p - a;
    ruler_text_ = tr("%1 m, horizontal %2 m, height difference %3 mm")
                      .arg(d.norm(), 0, 'f', 3)
                      .arg(std::hypot(d.x(), d.z()), 0, 'f', 3)
                      .arg(1000.0 * d.y(), 0, 'f', 1);
    statusBar()->showMessage(tr("Ruler: %1").arg(ruler_text_), 30000);
  });
  connect(stereo_, &StereoView::pixelClicked, this, [this](const QString& cam, const QPointF& p) {
    statusBar()->showMessage(
        tr("clicked %1 (u, v) = (%2, %3)").arg(cam).arg(p.x(), 0, 'f', 1).arg(p.y(), 0, 'f', 1),
        5000);
  });
}

MainWindow::~MainWindow() = default;

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open_session = file->addAction(tr("&Open session…"), sessions_, &SessionManager::openSessionDialog);
  open_session->setShortcut(QKeySequence::Open);
  sessions_->attachRecentMenu(file->addMenu(tr("Open &recent")));
  QAction* save = file->addAction(tr("&Save session"), sessions_, &SessionManager::saveCurrent);
  save->setShortcut(QKeySequence::Save);
  QAction* save_as = file->addAction(tr("Save session &as…"), sessions_, &SessionManager::saveSessionDialog);
  save_as->setShortcut(QKeySequence::SaveAs);
  file->addSeparator();
  open_demo_action_ = file->addAction(tr("Open &demo scene"), this, &MainWindow::openDemoScene);
  open_demo_action_->setShortcut(QKeySequence(QStringLiteral("Ctrl+D")));
  file->addAction(tr("Open demo &road scene (objects)"), this, [this]() { openRoadDemo(); });
  QAction* images = file->addAction(tr("Open stereo &images…"), sessions_, &SessionManager::openImagesDialog);
  images->setShortcut(QKeySequence(QStringLiteral("Ctrl+I")));
  images->setStatusTip(tr("Open a left and a right image; the rig is asked for when none is open"));
  file->addAction(tr("Open re&cording…"), sessions_, &SessionManager::openRecordingDialog);
  QAction* live = file->addAction(tr("Open &live cameras…"), this, &MainWindow::openLiveSourceDialog);
  live->setShortcut(QKeySequence(QStringLiteral("Ctrl+L")));
  file->addAction(tr("S&top live cameras"), this, &MainWindow::stopLiveSource);
  record_action_ = file->addAction(tr("&Record live frames…"));
  record_action_->setCheckable(true);
  record_action_->setShortcut(QKeySequence(QStringLiteral("Ctrl+R")));
  record_action_->setStatusTip(tr("Write every live pair into a recording folder, as fslab-cli record does; "
                                  "again to stop"));
  connect(record_action_, &QAction::triggered, this, [this](bool on) {
    if (on) {
      recordDialog();
    } else {
      stopRecording();
    }
    showRecordingState();
  });
  open_last_recording_action_ = file->addAction(tr("Open the last recordin&g"), this, &MainWindow::openLastRecording);
  open_last_recording_action_->setEnabled(false);
  open_last_recording_action_->setStatusTip(tr("Stop the live source and open the recording just made"));
  file->addSeparator();
  file->addAction(tr("Open ri&g…"), sessions_, &SessionManager::openRigDialog);
  file->addAction(tr("Open land&marks…"), sessions_, &SessionManager::openLandmarksDialog);
  file->addAction(tr("Save landmar&ks…"), this, [this]() {
    const QString path = askExportPath(tr("Save landmarks"), "landmarks.json", tr("JSON files (*.json)"));
    if (!path.isEmpty()) runExport(tr("Save landmarks"), path, [&]() { writeLandmarks(path.toStdString(), workspace_.landmarks); });
  });
  file->addSeparator();
  // The export entries, from the exports table (core/tasks/exports.h).
  for (const auto& e : floorExports()) {
    QAction* action = file->addAction(exportMenuText(e.menu_text), this, [this, &e]() { exportDialog(e); });
    if (!e.shortcut.empty()) action->setShortcut(QKeySequence(QString::fromStdString(e.shortcut)));
  }
  for (const auto& e : objectsExports())
    file->addAction(exportMenuText(e.menu_text), this, [this, &e]() { exportObjectsDialog(e); });
  file->addSeparator();
  file->addAction(tr("Save &screenshot…"), this, &MainWindow::saveScreenshotDialog);
  QMenu* views = file->addMenu(tr("Save screenshot of a &view"));
  views->addAction(tr("3D scene…"), this, [this]() { saveViewDialog(tr("3D scene"), "scene-3d.png", scene_->grabFramebuffer()); });
  for (const auto& [title, widget] : {std::pair<QString, QWidget*>{tr("Left image…"), stereo_->left()},
                                      {tr("Right image…"), stereo_->right()},
                                      {tr("Heat map…"), heights_->heightMap()},
                                      {tr("Profile…"), heights_->profile()},
                                      {tr("Target area top view…"), top_view_},
                                      {tr("Rectified images and disparity…"), results_}}) {
    QWidget* w = widget;
    const QString name = QString(title).remove("…");
    views->addAction(title, this, [this, w, name]() {
      saveViewDialog(name, name.toLower().replace(' ', '-') + ".png", w->grab().toImage());
    });
  }
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* pose = menuBar()->addMenu(tr("&Pose"));
  pose->addAction(landmark_panel_->undoAction());
  pose->addAction(landmark_panel_->redoAction());
  pose->addSeparator();
  pose->addAction(landmark_panel_->solveAction());
  track_pose_action_ = pose->addAction(tr("&Track the pose on every frame"));
  track_pose_action_->setCheckable(true);
  track_pose_action_->setToolTip(tr("Refine the poses from the landmarks found in each live or recorded frame, "
                                    "starting from the last frame's (needs landmarks with markers)"));
  connect(track_pose_action_, &QAction::toggled, this, [this](bool on) {
    floor_->setTracking(on ? workspace_.landmarks : Landmarks{});
    if (on && workspace_.landmarks.landmarks.empty())
      statusBar()->showMessage(tr("Pose tracking: open landmarks first"), 8000);
    if (currentFloorParams()) floor_->request(params_panel_->params());
  });

  QMenu* objects = menuBar()->addMenu(tr("&Objects"));
  objects->addAction(tr("Add the shown frame to the &background"), this, [this]() { addObjectsBackground(); });
  objects->addAction(tr("&Measure objects on the shown frame"), this, [this]() { measureObjects(); });
  objects->addAction(tr("&Clear the background"), this, &MainWindow::clearObjectsBackground);

  QMenu* tools = menuBar()->addMenu(tr("&Tools"));
  QAction* calib = tools->addAction(tr("&Calibration…"), this, [this]() {
    calibrationPage();
    calibration_window_->show();
    calibration_window_->raise();
    calibration_window_->activateWindow();
  });
  calib->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+C")));
  calib->setStatusTip(tr("Calibrate the cameras from views of a checkerboard or ChArUco board"));
  use_calibrated_action_ = tools->addAction(tr("&Use the calibrated rig"), this, [this]() {
    if (calibrated_rig_) applyRig(*calibrated_rig_);
  });
  use_calibrated_action_->setEnabled(false);
  QAction* capture = tools->addAction(tr("Capture a calibration &view"), this, [this]() { captureCalibrationView(); });
  capture->setShortcut(QKeySequence(QStringLiteral("Ctrl+Shift+V")));
  capture->setStatusTip(tr("Save the pair shown (live cameras) as a calibration view and add it to the calibration page"));
  tools->addSeparator();
  QAction* ruler = tools->addAction(tr("3D &ruler: Ctrl+click two points in the 3D view"));
  ruler->setEnabled(false);
  tools->addAction(tr("Clear the ruler"), this, [this]() {
    ruler_start_.reset();
    ruler_text_.clear();
    scene_->setRuler(std::nullopt);
  })->setShortcut(QKeySequence(Qt::Key_Escape));
  use_calibrated_action_->setStatusTip(tr("Replace the rig by the last calibration (world = left camera: solve the pose next)"));

  QMenu* view = menuBar()->addMenu(tr("&View"));
  QAction* fit = view->addAction(tr("&Fit images to window"), stereo_, &StereoView::fitToWindow);
  fit->setShortcut(QKeySequence(Qt::Key_F));
  QAction* circles = view->addAction(tr("Show image &circles"));
  circles->setCheckable(true);
  circles->setChecked(true);
  connect(circles, &QAction::toggled, stereo_, &StereoView::setImageCirclesVisible);
  QAction* markers = view->addAction(tr("Show &landmarks"));
  markers->setCheckable(true);
  markers->setChecked(true);
  connect(markers, &QAction::toggled, stereo_, &StereoView::setMarkersVisible);
  view->addSeparator();
  view->addAction(tr("&Reset 3D view"), scene_, &SceneView3D::resetCamera);
  QAction* exaggerate = view->addAction(tr("E&xaggerate heights ×5 in 3D"));
  exaggerate->setCheckable(true);
  exaggerate->setToolTip(tr("Centimetre steps on a metre-wide floor are hard to see at true scale"));
  connect(exaggerate, &QAction::toggled, this, [this](bool on) { scene_->setHeightExaggeration(on ? 5.0 : 1.0); });
  view->addAction(scene_dock_->toggleViewAction());
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    if (dock != scene_dock_) view->addAction(dock->toggleViewAction());
  }
}

void MainWindow::createStatusBar() {
  floor_label_ = new QLabel;
  statusBar()->addWidget(floor_label_, 1);
  pixel_label_ = new QLabel;
  pixel_label_->setMinimumWidth(300);
  progress_bar_ = new QProgressBar;
  progress_bar_->setRange(0, 1000);
  progress_bar_->setMaximumWidth(240);
  progress_bar_->setTextVisible(false);
  cancel_button_ = new QToolButton;
  cancel_button_->setText(tr("Cancel"));
  record_label_ = new QLabel;
  record_label_->setObjectName("recordingState");
  record_label_->setStyleSheet("color: #c62828; font-weight: bold");
  record_label_->hide();
  statusBar()->addPermanentWidget(record_label_);
  record_timer_ = new QTimer(this);
  record_timer_->setInterval(500);
  connect(record_timer_, &QTimer::timeout, this, &MainWindow::showRecordingState);
  statusBar()->addPermanentWidget(pixel_label_);
  statusBar()->addPermanentWidget(progress_bar_);
  statusBar()->addPermanentWidget(cancel_button_);
  progress_bar_->hide();
  cancel_button_->hide();
  progress_delay_ = new QTimer(this);
  progress_delay_->setSingleShot(true);
  progress_delay_->setInterval(kProgressDelayMs);

  connect(cancel_button_, &QToolButton::clicked, jobs_, &JobController::cancel);
  connect(progress_delay_, &QTimer::timeout, this, [this]() {
    if (!jobs_->busy()) return;
    progress_bar_->show();
    cancel_button_->show();
  });
  connect(jobs_, &JobController::started, this, [this](const QString& title) {
    statusBar()->showMessage(title + "…");
    progress_bar_->setValue(0);
    progress_delay_->start();
    open_demo_action_->setEnabled(false);
  });
  connect(jobs_, &JobController::progress, this,
          [this](double f) { progress_bar_->setValue(int(f * 1000)); });
  connect(jobs_, &JobController::finished, this, [this]() {
    progress_delay_->stop();
    progress_bar_->hide();
    cancel_button_->hide();
    open_demo_action_->setEnabled(true);
  });
  connect(jobs_, &JobController::succeeded, this,
          [this](const QString& title) { statusBar()->showMessage(title + tr(": done"), 4000); });
  connect(jobs_, &JobController::cancelled, this,
          [this](const QString& title) { statusBar()->showMessage(title + tr(": cancelled"), 4000); });
  connect(jobs_, &JobController::failed, this, [this](const QString& title, const QString& msg) {
    statusBar()->showMessage(title + tr(" failed: ") + msg, 15000);
    if (interactive_) QMessageBox::warning(this, title, msg);
  });
}

void MainWindow::openBuiltinScene(const QString& name) {
  if (name == "road") {
    openRoadDemo();
    return;
  }
  const std::string scene = name.toStdString();
  jobs_->start<Workspace>(
      tr("Rendering the built-in scene \"%1\"").arg(name),
      [scene](const JobContext& ctx) { return builtinSceneWorkspace(scene, ctx.progressCallback()); },
      [this](Workspace& w) { setWorkspace(std::move(w)); });
}

void MainWindow::setWorkspace(Workspace workspace) {
  live_->stop();
  objects_follow_frames_ = false;  // the background is kept: the scene may come next
  workspace_ = std::move(workspace);
  setWindowTitle(workspace_.title.empty() ? QString("fslab")
                                          : QString::fromStdString(workspace_.title) + " — fslab");
  stereo_->left()->setImage(fullFrameView(workspace_, true));
  stereo_->right()->setImage(fullFrameView(workspace_, false));
  showOverlays();
  scene_->setRig(workspace_.rig);
  scene_->setLandmarks(workspace_.landmarks);
  scene_->setTargetArea(workspace_.target_area);
  scene_->resetCamera();
  top_view_->setRig(workspace_.rig);
  top_view_->setTargetArea(workspace_.target_area);
  results_->clear();
  heights_->clear();
  if (const auto scene = workspace_.scene) {
    heights_->setTruth([scene](double x, double z) { return scene->heightAt(x, z); });
  } else {
    heights_->setTruth({});
  }
  scene_->clearFloorHeights();
  scene_->setObjects({});
  if (workspace_.objects_params) objects_panel_->setParams(*workspace_.objects_params);
  scene_->setRuler(std::nullopt);
  ruler_start_.reset();
  ruler_text_.clear();
  floor_label_->clear();
  landmark_panel_->setWorkspace(workspace_);
  try {
    floor_->setTracking(poseTracking() ? workspace_.landmarks : Landmarks{});
    floor_->setInput(workspace_.left, workspace_.right, workspace_.rig, workspace_.fields, workspace_.swap_fields);
    if (workspace_.floor_params) {
      params_panel_->setParams(*workspace_.floor_params);
      top_view_->setTargetArea(workspace_.floor_params->target_area);
      floor_->request(params_panel_->params());
    } else if (workspace_.target_area) {
      FloorParams params = params_panel_->params();
      params.target_area = *workspace_.target_area;
      params_panel_->setParams(params);
      floor_->request(params_panel_->params());
    }
  } catch (const std::exception& e) {
    floor_label_->setText(tr("Floor heights: %1").arg(QString::fromStdString(e.what())));
  }
  const bool recording = workspace_.source.kind == SessionSource::Kind::kRecording;
  frame_bar_->setVisible(recording);
  if (recording) {
    const QSignalBlocker block(frame_spin_);
    frame_spin_->setRange(0, int(std::max<long>(0, workspace_.recording_frames - 1)));
    frame_spin_->setValue(int(workspace_.source.frame));
  }
  emit workspaceChanged();
}

void MainWindow::setPoseTracking(bool on) { track_pose_action_->setChecked(on); }
bool MainWindow::poseTracking() const { return track_pose_action_ && track_pose_action_->isChecked(); }

void MainWindow::setLandmarks(const Landmarks& landmarks) {
  workspace_.landmarks = landmarks;
  if (poseTracking()) floor_->setTracking(workspace_.landmarks);
  landmark_panel_->setWorkspace(workspace_);
  scene_->setLandmarks(workspace_.landmarks);
  showOverlays();
}

void MainWindow::setObservations(const Observations& observations) {
  workspace_.observations = observations;
  landmark_panel_->setWorkspace(workspace_);
  showOverlays();
}

void MainWindow::applyFloorParams(const FloorParams& params) {
  params_panel_->setParams(params);
  workspace_.target_area = params.target_area;
  top_view_->setTargetArea(params.target_area);
  floor_->request(params_panel_->params());
}

std::optional<FloorParams> MainWindow::currentFloorParams() const {
  if (!workspace_.target_area && !floor_->latest()) return std::nullopt;
  return params_panel_->params();
}

void MainWindow::showFrame(const cv::Mat& left, const cv::Mat& right, long index, bool fields,
                           bool swap_fields) {
  try {
    if (workspace_.rig.find("left") && workspace_.rig.find("right"))
      checkFrameMatchesRig(left, right, fields, swap_fields, workspace_.rig);
  } catch (const std::exception& e) {
    stopLiveSource();
    statusBar()->showMessage(tr("Frame %1: %2").arg(index).arg(QString::fromStdString(e.what())), 15000);
    return;
  }
  const bool first = workspace_.left.empty();
  const bool layout_changed = fields != workspace_.fields || swap_fields != workspace_.swap_fields;
  workspace_.left = left;
  workspace_.right = right;
  workspace_.fields = fields;
  workspace_.swap_fields = swap_fields;
  if (workspace_.source.kind == SessionSource::Kind::kRecording) workspace_.source.frame = index;
  stereo_->left()->setImage(fullFrameView(workspace_, true));
  stereo_->right()->setImage(fullFrameView(workspace_, false));
  if (first) stereo_->fitToWindow();
  if (workspace_.rig.cameras.empty()) return;
  try {
    if (floor_->hasInput() && !layout_changed) {
      floor_->setImages(left, right);
    } else {
      floor_->setInput(left, right, workspace_.rig, fields, swap_fields);
    }
    if (currentFloorParams()) floor_->request(params_panel_->params());
  } catch (const std::exception& e) {
    floor_label_->setText(tr("Floor heights: %1").arg(QString::fromStdString(e.what())));
  }
  if (objects_follow_frames_ && objects_->hasInput()) {
    objects_->setFrame(shownFrame(workspace_));
    objects_->request(objects_panel_->params());
  }
}

void MainWindow::openLiveSourceDialog() {
  QSettings settings;
  capture::CaptureRequest initial;
  initial.source = "synthetic:floor";
  initial.realtime = true;  // a recording opened as a live source plays as it was taken
  try {
    const QString saved = settings.value("live/request").toString();
    if (!saved.isEmpty()) initial = capture::CaptureRequest::fromJson(nlohmann::json::parse(saved.toStdString()));
  } catch (const std::exception&) {
    // A damaged setting: start from the defaults.
  }
  LiveSourceDialog dialog(initial, this);
  dialog.refresh();
  if (dialog.exec() != QDialog::Accepted) return;
  const capture::CaptureRequest request = dialog.request();
  settings.setValue("live/request", QString::fromStdString(request.toJson().dump()));
  openLiveSource(request);
}

void MainWindow::openLiveSource(const QString& spec) {
  capture::CaptureRequest request;
  request.source = spec.toStdString();
  openLiveSource(request);
}

void MainWindow::openLiveSource(const capture::CaptureRequest& request) {
  const std::string text = request.source;
  const QString spec = QString::fromStdString(text);
  if (workspace_.rig.cameras.empty() && spec.startsWith("synthetic:")) {
    // A built-in scene's own rig and landmarks: the demo needs nothing else.
    try {
      const synth::Scene scene = synth::builtinScene(text.substr(10));
      Workspace w;
      w.rig = scene.rig;
      w.landmarks = scene.landmarks();
      w.target_area = sceneTargetArea(scene);
      w.title = "live: " + text;
      setWorkspace(std::move(w));
    } catch (const std::exception&) {
      // A scene file: its rig comes with the frames' size check below.
    }
  }
  workspace_.source.kind = SessionSource::Kind::kLive;
  workspace_.source.spec = text;
  // The settings go into saved sessions (the source is in `spec`).
  workspace_.source.capture = request.toJson();
  workspace_.source.capture.erase("source");
  setWindowTitle(tr("live: %1 — fslab").arg(spec));
  live_->open(request);
  statusBar()->showMessage(tr("Opening %1…").arg(spec), 4000);
}

void MainWindow::stopLiveSource() {
  if (!live_->running()) return;
  const bool was_recording = live_->stats().recording;
  live_->stop();
  const LiveStats st = live_->stats();
  QString text = tr("Live source stopped: %1 pairs, %2 shown, %3 skipped for display, %4 dropped by the source")
                     .arg(st.pairs).arg(st.shown).arg(st.skipped).arg(st.dropped);
  if (was_recording) text += tr("; the recording ends with the frames it has queued (%1 written so far)").arg(st.recorded);
  statusBar()->showMessage(text, 10000);
  showRecordingState();
}

void MainWindow::recordDialog() {
  if (!live_->running()) {
    statusBar()->showMessage(tr("Record live frames: open live cameras first (File → Open live cameras)"), 10000);
    return;
  }
  QSettings settings;
  const QString parent = QFileDialog::getExistingDirectory(
      this, tr("Record into a new folder inside"), settings.value("record/parent", QDir::homePath()).toString());
  if (parent.isEmpty()) return;
  settings.setValue("record/parent", parent);
  const QString stamp = QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
  startRecording(QDir(parent).filePath("fslab-recording-" + stamp));
}

bool MainWindow::startRecording(const QString& dir) {
  if (!live_->running()) {
    statusBar()->showMessage(tr("Record live frames: no live source is open"), 10000);
    showRecordingState();
    return false;
  }
  // As `fslab-cli record --rig`: the rig the frames are measured with goes along.
  nlohmann::json session = {{"software_version", softwareVersion()}};
  if (!workspace_.rig.cameras.empty()) session["rig"] = rigToJson(workspace_.rig);
  const bool ok = live_->startRecording(dir.toStdString(), session);
  record_timer_->start();
  return ok;
}

void MainWindow::stopRecording() { live_->stopRecording(); }

bool MainWindow::isRecording() const { return live_->stats().recording; }

void MainWindow::openLastRecording() {
  if (last_recording_.isEmpty()) return;
  stopLiveSource();
  sessions_->openRecording(last_recording_);
}

void MainWindow::showRecordingState() {
  const LiveStats st = live_->stats();
  if (record_action_) record_action_->setChecked(st.recording || (record_timer_->isActive() && live_->running()));
  record_label_->setVisible(st.recording);
  if (st.recording) {
    // A lost camera as LossLog says it (and as fslab-cli record prints it); gaps counted.
    QString faults;
    if (st.camera_lost) faults = tr(" — ") + st.faults.back();
    else if (!st.faults.isEmpty()) faults = st.faults.size() == 1 ? tr(" — 1 gap") : tr(" — %1 gaps").arg(st.faults.size());
    record_label_->setText(tr("● REC %1 pairs").arg(st.recorded) +
                           (st.record_dropped ? tr(" (%1 dropped: disk behind)").arg(st.record_dropped) : QString()) +
                           faults);
    record_label_->setToolTip(st.faults.join("\n"));
  }
  if (!st.recording && !live_->running()) record_timer_->stop();
}

void MainWindow::createFrameToolBar() {
  frame_bar_ = addToolBar(tr("Recording"));
  frame_bar_->setObjectName("recordingToolBar");
  frame_bar_->addWidget(new QLabel(tr(" Frame ")));
  frame_spin_ = new QSpinBox;
  frame_spin_->setToolTip(tr("The recording's frame shown (frames.csv index); PgUp/PgDown step"));
  frame_bar_->addWidget(frame_spin_);
  frame_bar_->hide();
  connect(frame_spin_, qOverload<int>(&QSpinBox::valueChanged), this,
          [this](int frame) { sessions_->showRecordingFrame(frame); });
  connect(live_, &LiveSource::frameReady, this, &MainWindow::showFrame);
  connect(live_, &LiveSource::message, this, [this](const QString& m) { statusBar()->showMessage(m, 10000); });
  connect(live_, &LiveSource::failed, this, [this](const QString& m) {
    statusBar()->showMessage(tr("Live source: %1").arg(m), 15000);
    if (interactive_) QMessageBox::warning(this, tr("Live source"), m);
  });
  connect(live_, &LiveSource::ended, this, [this]() { statusBar()->showMessage(tr("Live source ended"), 10000); });
  connect(live_, &LiveSource::recordingStarted, this, [this](const QString& dir) {
    statusBar()->showMessage(tr("Recording into %1").arg(dir), 6000);
    showRecordingState();
  });
  connect(live_, &LiveSource::recordingFailed, this, [this](const QString& m) {
    record_timer_->stop();
    showRecordingState();
    statusBar()->showMessage(tr("Record live frames: %1").arg(m), 15000);
    if (interactive_) QMessageBox::warning(this, tr("Record live frames"), m);
  });
  connect(live_, &LiveSource::recordingFinished, this,
          [this](const QString& dir, long pairs, long dropped, const QString& error, const QStringList& faults,
                 bool camera_lost) {
            record_timer_->stop();
            showRecordingState();
            if (pairs > 0) {
              last_recording_ = dir;
              open_last_recording_action_->setEnabled(true);
            }
            QString text = tr("Recorded %1 pairs into %2").arg(pairs).arg(dir);
            if (dropped) text += tr(" (%1 dropped: the disk fell behind)").arg(dropped);
            if (!error.isEmpty()) text += tr("; stopped early: %1").arg(error);
            if (camera_lost) text += tr("; incomplete");
            if (!faults.isEmpty()) text += "; " + faults.join("; ");
            statusBar()->showMessage(text, 15000);
            if ((!error.isEmpty() || camera_lost) && interactive_) QMessageBox::warning(this, tr("Recording"), text);
          });
}

void MainWindow::createLandmarkDock() {
  landmark_panel_ = new LandmarkPanel(stereo_);
  auto* dock = new QDockWidget(tr("Landmarks"));
  dock->setObjectName("landmarksDock");
  dock->setWidget(landmark_panel_);
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  // A tab beside the floor parameters: the table gets the column's whole height.
  if (QDockWidget* params = findChild<QDockWidget*>("floorParamsDock")) {
    tabifyDockWidget(params, dock);
    params->raise();
  }
  connect(landmark_panel_, &LandmarkPanel::observationsChanged, this, [this]() {
    workspace_.observations.cameras = landmark_panel_->observations();
    showOverlays();
  });
  connect(landmark_panel_, &LandmarkPanel::landmarksEdited, this, [this]() {
    workspace_.landmarks = landmark_panel_->landmarks();
    if (poseTracking()) floor_->setTracking(workspace_.landmarks);
    scene_->setLandmarks(workspace_.landmarks);
    showOverlays();
  });
  connect(landmark_panel_, &LandmarkPanel::rigSolved, this,
          [this]() { applyRig(landmark_panel_->rig()); });
  connect(landmark_panel_, &LandmarkPanel::poseFailed, this, [this](const QString& message) {
    statusBar()->showMessage(tr("Pose solve failed: %1").arg(message), 10000);
  });
}

void MainWindow::applyRig(const Rig& rig) {
  workspace_.rig = rig;
  showOverlays();
  scene_->setRig(workspace_.rig);
  top_view_->setRig(workspace_.rig);
  try {
    floor_->setInput(workspace_.left, workspace_.right, workspace_.rig, workspace_.fields, workspace_.swap_fields);
    if (workspace_.target_area) floor_->request(params_panel_->params());
  } catch (const std::exception& e) {
    floor_label_->setText(tr("Floor heights: %1").arg(QString::fromStdString(e.what())));
  }
}

void MainWindow::showOverlays() {
  for (const char* name : {"left", "right"}) {
    ImageView* view = stereo_->view(name);
    const RigCamera* cam = workspace_.rig.find(name);
    if (!cam) {
      view->setImageCircle({});
      view->clearMarkers("predictions");
      view->clearMarkers("observations");
      continue;
    }
    view->setImageCircle(imageCircle(cam->model));
    std::vector<ImageMarker> predicted = predictionMarkers(*cam, workspace_.landmarks, kPredictedColor);
    auto obs = workspace_.observations.cameras.find(name);
    if (obs != workspace_.observations.cameras.end() && !obs->second.empty()) {
      // The observation carries the label; an unlabelled cross shows the prediction.
      for (ImageMarker& m : predicted) m.label.clear();
      view->setMarkers("observations", observationMarkers(obs->second, kObservedColor));
    } else {
      view->clearMarkers("observations");
    }
    view->setMarkers("predictions", std::move(predicted));
  }
  stereo_->setTitles(tr("left"), tr("right"));
}

void MainWindow::showPixel(const QString& camera, const QPointF& pixel) {
  const QImage& image = stereo_->view(camera)->image();
  const QPoint p(qRound(pixel.x()), qRound(pixel.y()));
  QString text = tr("%1  (u, v) = (%2, %3)").arg(camera).arg(pixel.x(), 0, 'f', 1).arg(pixel.y(), 0, 'f', 1);
  if (image.valid(p)) text += tr("  grey %1").arg(qGray(image.pixel(p)));
  pixel_label_->setText(text);
}

void MainWindow::createFloorDocks() {
  params_panel_ = new FloorParamsPanel;
  top_view_ = new TargetAreaView;
  results_ = new FloorResultsView;
  heights_ = new HeightsPanel;
  auto addDock = [this](QWidget* w, const QString& title, const QString& name, Qt::DockWidgetArea area) {
    auto* dock = new QDockWidget(title);
    dock->setObjectName(name);
    dock->setWidget(w);
    addDockWidget(area, dock);
    return dock;
  };
  QDockWidget* params = addDock(params_panel_, tr("Floor parameters"), "floorParamsDock", Qt::LeftDockWidgetArea);
  // Under the 3D view: both show the floor, and the top view needs height to drag in.
  QDockWidget* top = addDock(top_view_, tr("Target area (top view)"), "targetAreaDock", Qt::RightDockWidgetArea);
  splitDockWidget(scene_dock_, top, Qt::Vertical);
  QDockWidget* results = addDock(results_, tr("Rectified images and disparity"), "floorResultsDock", Qt::BottomDockWidgetArea);
  QDockWidget* heights = addDock(heights_, tr("Heights: map and profile"), "heightsDock", Qt::BottomDockWidgetArea);
  tabifyDockWidget(results, heights);
  heights->raise();
  resizeDocks({params}, {290}, Qt::Horizontal);
  resizeDocks({scene_dock_, top}, {340, 260}, Qt::Vertical);
  resizeDocks({results}, {280}, Qt::Vertical);

  connect(params_panel_, &FloorParamsPanel::paramsChanged, floor_, &FloorController::request);
  connect(params_panel_, &FloorParamsPanel::paramsChanged, this, [this](const FloorParams& p) {
    top_view_->setTargetArea(p.target_area);
  });
  connect(params_panel_, &FloorParamsPanel::invalidParams, this,
          [this](const QString& message) {
            statusBar()->clearMessage();
            floor_label_->setText(tr("Invalid parameters: %1").arg(message));
          });
  // A drag step goes through the panel, so fields, check() and the request stay one path.
  connect(top_view_, &TargetAreaView::targetAreaChanged, params_panel_, &FloorParamsPanel::setTargetArea);
  connect(floor_, &FloorController::resultReady, this, &MainWindow::showFloorComputation);
  connect(floor_, &FloorController::failed, this, [this](const QString& message) {
    statusBar()->clearMessage();
    floor_label_->setText(tr("Floor heights failed: %1").arg(message));
  });
}

void MainWindow::showFloorComputation() {
  const auto& c = floor_->latest();
  if (!c) return;
  results_->showComputation(c);
  heights_->showComputation(c);
  scene_->setFloorHeights(c->result.grid ? *c->result.grid : HeightGrid{}, c->result.samples);
  statusBar()->clearMessage();  // a temporary message would hide the floor line
  QString line = FloorController::statusLine(*c);
  if (c->tracked_rig) {
    // The poses this frame was measured with: shown everywhere, and saved with a session.
    workspace_.rig = *c->tracked_rig;
    scene_->setRig(workspace_.rig);
    top_view_->setRig(workspace_.rig);
    landmark_panel_->setRig(workspace_.rig);
    showOverlays();
    line += c->pose_error.empty() ? tr(" · pose tracked, rms %1 px").arg(c->pose_rms_px, 0, 'f', 2)
                                  : tr(" · pose kept: %1").arg(QString::fromStdString(c->pose_error));
  }
  floor_label_->setText(line);
  // A frame with warnings: the line in amber, the warnings as its tooltip (and listed in
  // the heights panel).
  floor_label_->setStyleSheet(c->warnings.empty() ? QString() : QString(kWarningStyle));
  floor_label_->setToolTip(warningsText(c->warnings));
  const TargetArea& area = c->params.target_area;
  scene_->setTargetArea(area);
  for (const char* name : {"left", "right"}) {
    std::vector<ImageOutline> outlines;
    if (const RigCamera* cam = workspace_.rig.find(name)) {
      for (QPolygonF& piece : targetAreaOutline(*cam, area)) outlines.push_back({std::move(piece), kTargetAreaColor, false});
    }
    stereo_->view(name)->setOutlines("target_area", std::move(outlines));
  }
}

CalibrationPage* MainWindow::calibrationPage() {
  if (!calibration_page_) {
    calibration_page_ = new CalibrationPage;
    auto* window = new QMainWindow(this);
    window->setWindowTitle(tr("Calibration — fslab"));
    window->setCentralWidget(calibration_page_);
    window->resize(1300, 800);
    calibration_window_ = window;
    connect(calibration_page_, &CalibrationPage::calibrated, this, [this](const Rig& rig) {
      calibrated_rig_ = rig;
      use_calibrated_action_->setEnabled(true);
      statusBar()->showMessage(tr("Calibration done: Tools → Use the calibrated rig to measure with it"), 10000);
    });
    connect(calibration_page_, &CalibrationPage::rigSaved, this,
            [this](const QString& path) { statusBar()->showMessage(tr("Saved the calibrated rig %1").arg(path), 10000); });
  }
  return calibration_page_;
}

bool MainWindow::captureCalibrationView() {
  if (workspace_.left.empty() || workspace_.right.empty()) {
    statusBar()->showMessage(tr("Capture a calibration view: no stereo pair is shown (open live cameras first)"), 10000);
    return false;
  }
  if (capture_folder_.isEmpty()) {
    const QString stamp = QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss");
    capture_folder_ = QDir(QDir::tempPath()).filePath("fslab-calibration-" + stamp);
  }
  if (!QDir().mkpath(capture_folder_)) {
    statusBar()->showMessage(tr("Capture a calibration view: cannot create %1").arg(capture_folder_), 10000);
    return false;
  }
  const QString n = QString("%1").arg(captured_views_, 3, 10, QChar('0'));
  const QString left = QDir(capture_folder_).filePath("left-" + n + ".png");
  const QString right = QDir(capture_folder_).filePath("right-" + n + ".png");
  try {
    // A mixed source's fields are saved at the full frame's size, as they are shown: the
    // rig describes its cameras at that size (calibrate_ros_test: fields calibrate as
    // full images do).
    writePngAtomic(left.toStdString(), fullFrameView(workspace_, true));
    writePngAtomic(right.toStdString(), fullFrameView(workspace_, false));
  } catch (const std::exception& e) {
    statusBar()->showMessage(tr("Capture a calibration view: %1").arg(QString::fromStdString(e.what())), 10000);
    return false;
  }
  ++captured_views_;
  CalibrationPage* page = calibrationPage();
  page->setImages(page->leftImages() << left, page->rightImages() << right);
  statusBar()->showMessage(tr("Calibration view %1 saved in %2").arg(captured_views_).arg(capture_folder_), 6000);
  return true;
}

QString MainWindow::floorStatus() const { return floor_label_->text(); }

bool MainWindow::busy() const {
  return jobs_->busy() || floor_->busy() || floor_->hasPending() || objects_->busy() || objects_->hasPending();
}

bool MainWindow::raiseDock(const QString& name) {
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    if (dock->objectName() == name + "Dock") {
      dock->show();
      dock->raise();
      return true;
    }
  }
  return false;
}

QString MainWindow::askExportPath(const QString& title, const QString& name, const QString& filter) {
  QSettings settings;
  const QString dir = settings.value("export/folder").toString();
  const QString path = QFileDialog::getSaveFileName(this, title, dir.isEmpty() ? name : dir + "/" + name, filter);
  if (!path.isEmpty()) settings.setValue("export/folder", QFileInfo(path).absolutePath());
  return path;
}

void MainWindow::runExport(const QString& title, const QString& path, const std::function<void()>& write) {
  try {
    write();
    statusBar()->showMessage(tr("Saved %1").arg(path), 4000);
  } catch (const std::exception& e) {
    statusBar()->showMessage(title + ": " + QString::fromStdString(e.what()), 15000);
    if (interactive_) QMessageBox::warning(this, title, QString::fromStdString(e.what()));
  }
}

QString MainWindow::exportMenuText(const std::string& menu_text) {
  return tr("Export %1…").arg(QString::fromStdString(menu_text));
}

void MainWindow::exportDialog(const ExportSpec<FloorExportSource>& spec) {
  const QString title = tr("Export %1").arg(QString::fromStdString(spec.title));
  const auto c = floor_->latest();
  if (!c) {
    QMessageBox::information(this, title, tr("No floor heights yet: open a scene first."));
    return;
  }
  const QString path =
      askExportPath(title, QString::fromStdString(spec.file_name), QString::fromStdString(spec.filter));
  if (!path.isEmpty()) runExport(title, path, [&]() { exportFloor(spec, *c, path.toStdString()); });
}

void MainWindow::exportObjectsDialog(const ExportSpec<ObjectsExportSource>& spec) {
  const QString title = tr("Export %1").arg(QString::fromStdString(spec.title));
  const auto c = objects_->latest();
  if (!c) {
    QMessageBox::information(this, title, tr("No objects measured yet: open the road demo (File menu), or measure the "
                                               "shown frame (Objects menu)."));
    return;
  }
  const QString path =
      askExportPath(title, QString::fromStdString(spec.file_name), QString::fromStdString(spec.filter));
  if (!path.isEmpty()) runExport(title, path, [&]() { exportObjects(spec, *c, path.toStdString()); });
}

void MainWindow::createObjectsDock() {
  objects_ = new ObjectsController(this);
  objects_panel_ = new ObjectsPanel;
  connectObjects(objects_, objects_panel_);
  objects_dock_ = new QDockWidget(tr("Objects"));
  objects_dock_->setObjectName("objectsDock");
  // The parameter form is taller than a bottom dock: it scrolls rather than growing the window.
  auto* scroll = new QScrollArea;
  scroll->setWidget(objects_panel_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  objects_dock_->setWidget(scroll);
  addDockWidget(Qt::BottomDockWidgetArea, objects_dock_);
  if (QDockWidget* heights = findChild<QDockWidget*>("heightsDock")) {
    tabifyDockWidget(heights, objects_dock_);
    heights->raise();
  }
  connect(objects_panel_, &ObjectsPanel::paramsChanged, this,
          [this](const ObjectsParams& p) { workspace_.objects_params = p; });
  connect(objects_, &ObjectsController::resultReady, this, [this](std::shared_ptr<const ObjectsComputation> c) {
    const bool first = scene_->shownObjects() == 0;
    scene_->setObjects(c->result.objects);
    if (first) scene_->resetCamera();  // frame the objects
    statusBar()->showMessage(tr("Objects: %1 found").arg(c->result.objects.size()), 5000);
  });
  connect(objects_panel_, &ObjectsPanel::objectSelected, this, [this](int id) {
    if (const auto& c = objects_->latest()) scene_->setObjects(c->result.objects, id);
  });
}

int MainWindow::addObjectsBackground() {
  if (workspace_.left.empty() || workspace_.right.empty()) {
    statusBar()->showMessage(tr("Objects background: no frame is shown"), 8000);
    return 0;
  }
  objects_background_.push_back(shownFrame(workspace_));
  statusBar()->showMessage(tr("Objects background: %1 frame(s) of the empty scene; now show the scene and "
                              "Objects → Measure").arg(objects_background_.size()), 8000);
  return objectsBackgroundFrames();
}

bool MainWindow::measureObjects() {
  if (workspace_.left.empty() || workspace_.right.empty() || workspace_.rig.cameras.empty()) {
    statusBar()->showMessage(tr("Measure objects: open a frame and its rig first"), 8000);
    return false;
  }
  if (objects_background_.empty()) {
    statusBar()->showMessage(tr("Measure objects: add one or more frames of the empty scene to the background first "
                                "(Objects → Add the shown frame to the background)"), 10000);
    return false;
  }
  ObjectsInput input;
  input.rig = workspace_.rig;
  input.background = objects_background_;
  input.frame = shownFrame(workspace_);
  input.swap_fields = workspace_.swap_fields;
  objects_panel_->setTruths({});
  objects_->setInput(std::move(input));
  objects_->request(objects_panel_->params());
  objects_follow_frames_ = true;
  objects_dock_->raise();
  return true;
}

void MainWindow::clearObjectsBackground() {
  objects_background_.clear();
  objects_follow_frames_ = false;
  statusBar()->showMessage(tr("Objects background cleared"), 5000);
}

void MainWindow::openRoadDemo(bool keep_workspace) {
  if (workspace_.objects_params) objects_panel_->setParams(*workspace_.objects_params);
  const bool started = loadObjectsDemo(jobs_, objects_, objects_panel_->params(), [this, keep_workspace](const ObjectsDemo& demo) {
    objects_panel_->setTruths(demo.truths);
    if (!keep_workspace) {
      Workspace w;
      w.title = "demo: road";
      w.left = demo.input.frame.left;
      w.right = demo.input.frame.right;
      w.rig = demo.input.rig;
      w.source.kind = SessionSource::Kind::kBuiltin;
      w.source.scene = "road";
      w.scene = std::make_shared<const synth::Scene>(synth::builtinScene("road"));
      w.objects_params = objects_panel_->params();
      setWorkspace(std::move(w));
    }
    objects_dock_->raise();
  });
  if (!started) statusBar()->showMessage(tr("Busy: wait for \"%1\" or cancel it").arg(jobs_->currentTitle()), 8000);
}

QImage MainWindow::grabScreenshot() { return grabWithGl(this); }

void MainWindow::saveScreenshot(const QString& path) {
  saveImageAtomic(grabScreenshot(), path.toStdString());
}

void MainWindow::saveViewDialog(const QString& what, const QString& name, const QImage& image) {
  const QString path = askExportPath(tr("Save screenshot of %1").arg(what), name, tr("PNG images (*.png)"));
  if (!path.isEmpty()) runExport(tr("Save screenshot"), path, [&]() { saveImageAtomic(image, path.toStdString()); });
}

void MainWindow::saveScreenshotDialog() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Save screenshot"), "fslab.png",
                                                    tr("PNG images (*.png)"));
  if (path.isEmpty()) return;
  try {
    saveScreenshot(path);
    statusBar()->showMessage(tr("Saved %1").arg(path), 4000);
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Save screenshot"), QString::fromStdString(e.what()));
  }
}

void MainWindow::restoreSettings() {
  QSettings settings;
  restoreGeometry(settings.value("mainWindow/geometry").toByteArray());
  restoreState(settings.value("mainWindow/state").toByteArray());
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls()) {
    if (url.isLocalFile()) paths << url.toLocalFile();
  }
  if (paths.isEmpty()) return;
  event->acceptProposedAction();
  sessions_->openFiles(paths);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (save_settings_) {
    QSettings settings;
    settings.setValue("mainWindow/geometry", saveGeometry());
    settings.setValue("mainWindow/state", saveState());
  }
  live_->stop();
  jobs_->cancel();
  event->accept();
}

}  // namespace fslab::ui
