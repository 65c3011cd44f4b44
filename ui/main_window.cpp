#include "ui/main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QSettings>
#include <QStatusBar>

#include "core/floor/floor_output.h"
#include "core/io/image_io.h"
#include "core/io/landmarks.h"
#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/synth/scene.h"
#include "core/util/error.h"
#include "ui/calibration/calibration_page.h"
#include "ui/capture/live_source.h"
#include "ui/capture/live_source_dialog.h"
#include "ui/common/export_dialogs.h"
#include "ui/common/help_dialogs.h"
#include "ui/common/job_controller.h"
#include "ui/common/job_status.h"
#include "ui/common/message_log.h"
#include "ui/common/screenshot.h"
#include "ui/common/warnings_label.h"
#include "ui/floor/floor_controller.h"
#include "ui/floor/floor_export.h"
#include "ui/floor/floor_params_panel.h"
#include "ui/floor/floor_results_view.h"
#include "ui/floor/heights_panel.h"
#include "ui/objects/objects_controller.h"
#include "ui/objects/objects_export.h"
#include "ui/objects/objects_panel.h"
#include "ui/pose/landmark_panel.h"
#include "ui/session/frame_bar.h"
#include "ui/session/session_manager.h"
#include "ui/views/height_map_view.h"
#include "ui/views/image_view.h"
#include "ui/views/overlays.h"
#include "ui/views/profile_view.h"
#include "ui/views/scene_view_3d.h"
#include "ui/views/stereo_view.h"
#include "ui/views/target_area_view.h"

namespace fslab::ui {

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      stereo_(new StereoView),
      scene_(new SceneView3D),
      scene_dock_(new QDockWidget(tr("3D scene"))),
      jobs_(new JobController(this)),
      messages_(new MessageLog(statusBar(), this)),
      ctx_{this, stereo_, scene_, scene_dock_, jobs_, &workspace_, &interactive_, messages_} {
  setWindowTitle("fslab[*]");
  setAcceptDrops(true);
  setCentralWidget(stereo_);
  scene_dock_->setObjectName("sceneDock");
  scene_dock_->setWidget(scene_);
  addDockWidget(Qt::RightDockWidgetArea, scene_dock_);
  auto show_workspace = [this](Workspace w) { setWorkspace(std::move(w)); };
  floor_ = new FloorFeature(ctx_);
  pose_ = new PoseFeature(ctx_);
  objects_ = new ObjectsFeature(ctx_, show_workspace);
  capture_ = new CaptureFeature(ctx_, show_workspace);
  calibration_ = new CalibrationFeature(ctx_);
  ruler_ = new RulerTool(ctx_);
  sessions_ = new SessionManager(this, this);
  // The message log: a tab beside the heights (View → Messages, Ctrl+M, brings it to the front).
  messages_dock_ = ctx_.addDock(new MessageLogView(messages_), tr("Messages"), "messagesDock", Qt::BottomDockWidgetArea);
  if (QDockWidget* heights = findChild<QDockWidget*>("heightsDock")) {
    tabifyDockWidget(heights, messages_dock_);
    heights->raise();  // the heights stay in front
  }
  QAction* show_messages = new QAction(tr("&Messages"), this);
  show_messages->setShortcut(QKeySequence(QStringLiteral("Ctrl+M")));
  show_messages->setToolTip(tr("Every status message and warning with its time"));
  connect(show_messages, &QAction::triggered, this, [this]() { raiseDock("messages"); });
  messages_action_ = show_messages;
  createMenus();
  frame_bar_ = new FrameBar(this);
  addToolBar(frame_bar_);
  createStatusBar();
  connectFeatures();
  resize(1600, 900);
  resizeDocks({scene_dock_}, {520}, Qt::Horizontal);
}

MainWindow::~MainWindow() = default;

void MainWindow::connectFeatures() {
  connect(stereo_, &StereoView::pixelHovered, this, &MainWindow::showPixel);
  connect(stereo_, &StereoView::pixelClicked, this, [this](const QString& cam, const QPointF& p) {
    showStatus(tr("clicked %1 (u, v) = (%2, %3)").arg(cam).arg(p.x(), 0, 'f', 1).arg(p.y(), 0, 'f', 1), 5000);
  });
  // Pose tracking: the floor measures each frame with poses refined from the landmarks.
  connect(pose_, &PoseFeature::trackingToggled, this, [this](bool on) {
    floor_->setTracking(on ? workspace_.landmarks : Landmarks{});
    floor_->requestAgain();
  });
  connect(pose_, &PoseFeature::landmarksEdited, this, [this]() {
    if (poseTracking()) floor_->setTracking(workspace_.landmarks);
  });
  connect(floor_, &FloorFeature::rigTracked, this, [this]() {
    pose_->panel()->setRig(workspace_.rig);
    pose_->showOverlays();
  });
  connect(pose_, &PoseFeature::rigSolved, this, &MainWindow::applyRig);
  connect(calibration_, &CalibrationFeature::useRig, this, &MainWindow::applyRig);
  connect(capture_->live(), &LiveSource::frameReady, this,
          [this](const cv::Mat& l, const cv::Mat& r, long i, bool f, bool s) { showFrame(l, r, i, f, s); });
  connect(capture_, &CaptureFeature::openRecording, sessions_, &SessionManager::openRecording);
  connect(frame_bar_, &FrameBar::frameChosen, this, [this](int frame) { sessions_->showRecordingFrame(frame); });
  connect(heightsPanel()->profile(), &ProfileView::exportRequested, this, &MainWindow::exportProfileDialog);
  // Unsaved changes: each edit compares what a save would write with what was saved.
  connect(sessions_, &SessionManager::modifiedChanged, this, &QWidget::setWindowModified);
  auto check = [this]() { sessions_->checkModified(); };
  connect(floor_->paramsPanel(), &FloorParamsPanel::paramsChanged, this, check);
  connect(floor_, &FloorFeature::rigTracked, this, check);
  connect(pose_, &PoseFeature::landmarksEdited, this, check);
  connect(pose_->panel(), &LandmarkPanel::observationsChanged, this, check);
  connect(objects_->panel(), &ObjectsPanel::paramsChanged, this, check);
}

void MainWindow::createMenus() {
  addFileMenu();
  pose_->addMenuEntries(menuBar()->addMenu(tr("&Pose")));
  objects_->addMenuEntries(menuBar()->addMenu(tr("&Objects")));
  QMenu* tools = menuBar()->addMenu(tr("&Tools"));
  calibration_->addToolsEntries(tools);
  tools->addSeparator();
  ruler_->addToolsEntries(tools);
  addViewMenu();
  addHelpMenu();
  // Qt menus hide their entries' tooltips unless told: the explanations above are shown.
  for (QMenu* menu : menuBar()->findChildren<QMenu*>()) menu->setToolTipsVisible(true);
}

void MainWindow::addFileMenu() {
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
  capture_->addFileEntries(file);
  file->addSeparator();
  file->addAction(tr("Open ri&g…"), sessions_, &SessionManager::openRigDialog);
  file->addAction(tr("Open land&marks…"), sessions_, &SessionManager::openLandmarksDialog);
  file->addAction(tr("Save landmar&ks…"), this, [this]() {
    const QString path = askExportPath(this, tr("Save landmarks"), "landmarks.json", tr("JSON files (*.json)"));
    if (!path.isEmpty()) runExport(messages_, interactive_ ? this : nullptr, tr("Save landmarks"), path, [&]() { writeLandmarks(path.toStdString(), workspace_.landmarks); });
  });
  file->addSeparator();
  // The export entries, from the exports table (core/tasks/exports.h).
  for (const auto& e : floorExports()) {
    QAction* action = file->addAction(exportMenuText(e.menu_text), this, [this, &e]() { exportDialog(e); });
    if (!e.shortcut.empty()) action->setShortcut(QKeySequence(QString::fromStdString(e.shortcut)));
    if (!e.tooltip.empty()) action->setToolTip(QString::fromStdString(e.tooltip));
  }
  for (const auto& e : objectsExports())
    file->addAction(exportMenuText(e.menu_text), this, [this, &e]() { exportObjectsDialog(e); });
  // The views' exports (the profile's CSV): what a view shows, not a frame's result.
  for (const auto& e : viewExports()) {
    QAction* action = file->addAction(exportMenuText(e.menu_text), this, [this, &e]() { exportViewDialog(e); });
    if (!e.tooltip.empty()) action->setToolTip(QString::fromStdString(e.tooltip));
  }
  file->addSeparator();
  file->addAction(tr("Save &screenshot…"), this, &MainWindow::saveScreenshotDialog);
  QMenu* views = file->addMenu(tr("Save screenshot of a &view"));
  views->addAction(tr("3D scene…"), this, [this]() { saveViewDialog(tr("3D scene"), "scene-3d.png", scene_->grabFramebuffer()); });
  for (const auto& [title, widget] : {std::pair<QString, QWidget*>{tr("Left image…"), stereo_->left()},
                                      {tr("Right image…"), stereo_->right()},
                                      {tr("Heat map…"), heightsPanel()->heightMap()},
                                      {tr("Profile…"), heightsPanel()->profile()},
                                      {tr("Target area top view…"), targetAreaView()},
                                      {tr("Rectified images and disparity…"), floorResultsView()}}) {
    QWidget* w = widget;
    const QString name = QString(title).remove("…");
    views->addAction(title, this, [this, w, name]() {
      saveViewDialog(name, name.toLower().replace(' ', '-') + ".png", w->grab().toImage());
    });
  }
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);
}

void MainWindow::addViewMenu() {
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
  view->addAction(messages_action_);
  view->addSeparator();
  view->addAction(scene_dock_->toggleViewAction());
  for (QDockWidget* dock : findChildren<QDockWidget*>()) {
    if (dock != scene_dock_) view->addAction(dock->toggleViewAction());
  }
}

void MainWindow::addHelpMenu() {
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  QAction* guide = help->addAction(tr("&User guide"), this, [this]() { showUserGuide(); });
  guide->setShortcut(QKeySequence::HelpContents);
  guide->setToolTip(tr("docs/user-guide.md as installed (share/doc/fslab/docs), or from the source tree"));
  help->addAction(tr("&Keyboard shortcuts"), this, [this]() { showShortcuts(); });
  help->addSeparator();
  QAction* about = help->addAction(tr("&About fslab"), this, [this]() { showAbout(); });
  about->setMenuRole(QAction::AboutRole);
}

HelpDialog* MainWindow::showAbout() { return showAboutDialog(this); }

HelpDialog* MainWindow::showUserGuide() {
  return ui::showUserGuide(this, userGuideCandidates(), messages_, interactive_ ? this : nullptr);
}

HelpDialog* MainWindow::showShortcuts() { return showShortcutsDialog(this, menuBar()); }

void MainWindow::createStatusBar() {
  statusBar()->addWidget(floor_->statusLabel(), 1);
  statusBar()->addPermanentWidget(capture_->recordLabel());
  pixel_label_ = new QLabel;
  pixel_label_->setMinimumWidth(300);
  statusBar()->addPermanentWidget(pixel_label_);
  new JobStatus(jobs_, statusBar(), messages_, &interactive_, this);
  // One scene at a time: the demo entry waits for the running job.
  connect(jobs_, &JobController::started, this, [this]() { open_demo_action_->setEnabled(false); });
  connect(jobs_, &JobController::finished, this, [this]() { open_demo_action_->setEnabled(true); });
}

void MainWindow::showStatus(const QString& text, int timeout_ms) { messages_->showStatus(text, timeout_ms); }

void MainWindow::showWarning(const QString& title, const QString& text) {
  messages_->warning(title, text, interactive_ ? this : nullptr);
}

void MainWindow::applyFloorParams(const FloorParams& params) {
  floor_->applyParams(params);
  sessions_->checkModified();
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
  capture_->live()->stop();
  workspace_ = std::move(workspace);
  // "[*]": Qt shows "*" there while the window is modified (unsaved session changes).
  setWindowTitle(workspace_.title.empty() ? QString("fslab[*]")
                                          : QString::fromStdString(workspace_.title) + "[*] — fslab");
  stereo_->left()->setImage(fullFrameView(workspace_, true));
  stereo_->right()->setImage(fullFrameView(workspace_, false));
  pose_->showOverlays();
  scene_->setRig(workspace_.rig);
  scene_->setLandmarks(workspace_.landmarks);
  scene_->setTargetArea(workspace_.target_area);
  scene_->resetCamera();
  objects_->showWorkspace();
  ruler_->clear();
  pose_->panel()->setWorkspace(workspace_);
  floor_->showWorkspace(poseTracking() ? workspace_.landmarks : Landmarks{});
  frame_bar_->showRecording(workspace_.source.kind == SessionSource::Kind::kRecording, workspace_.recording_frames,
                            workspace_.source.frame, workspace_.source_warnings);
  sessions_->markUnmodified();  // what is shown is what was opened
  emit workspaceChanged();
}

void MainWindow::setLandmarks(const Landmarks& landmarks) {
  workspace_.landmarks = landmarks;
  if (poseTracking()) floor_->setTracking(workspace_.landmarks);
  pose_->panel()->setWorkspace(workspace_);
  scene_->setLandmarks(workspace_.landmarks);
  pose_->showOverlays();
  sessions_->checkModified();
}

void MainWindow::setObservations(const Observations& observations) {
  workspace_.observations = observations;
  pose_->panel()->setWorkspace(workspace_);
  pose_->showOverlays();
  sessions_->checkModified();
}

void MainWindow::applyRig(const Rig& rig) {
  workspace_.rig = rig;
  pose_->showOverlays();
  scene_->setRig(workspace_.rig);
  floor_->showRig();
  sessions_->checkModified();
}

void MainWindow::showFrame(const cv::Mat& left, const cv::Mat& right, long index, bool fields, bool swap_fields) {
  try {
    if (workspace_.rig.find("left") && workspace_.rig.find("right"))
      checkFrameMatchesRig(left, right, fields, swap_fields, workspace_.rig);
  } catch (const std::exception& e) {
    stopLiveSource();
    showStatus(tr("Frame %1: %2").arg(index).arg(QString::fromStdString(e.what())), 15000);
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
  sessions_->checkModified();  // a recording's frame is part of the session
  if (workspace_.rig.cameras.empty()) return;
  floor_->showFrame(layout_changed);
  objects_->showFrame();
}

void MainWindow::showPixel(const QString& camera, const QPointF& pixel) {
  const QImage& image = stereo_->view(camera)->image();
  const QPoint p(qRound(pixel.x()), qRound(pixel.y()));
  QString text = tr("%1  (u, v) = (%2, %3)").arg(camera).arg(pixel.x(), 0, 'f', 1).arg(pixel.y(), 0, 'f', 1);
  if (image.valid(p)) text += tr("  grey %1").arg(qGray(image.pixel(p)));
  pixel_label_->setText(text);
}

QString MainWindow::floorStatus() const { return floor_->statusLabel()->text(); }

bool MainWindow::busy() const {
  return jobs_->busy() || floor()->busy() || floor()->hasPending() || objects()->busy() || objects()->hasPending();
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

QString MainWindow::exportMenuText(const std::string& menu_text) {
  return tr("Export %1…").arg(QString::fromStdString(menu_text));
}

void MainWindow::exportDialog(const ExportSpec<FloorExportSource>& spec) {
  const QString title = tr("Export %1").arg(QString::fromStdString(spec.title));
  const auto c = floor()->latest();
  if (!c) {
    // A box only when a person is there (not under tests or --screenshot); always logged.
    messages_->warning(title, tr("No floor heights yet: open a scene first."), interactive_ ? this : nullptr);
    return;
  }
  const QString path =
      askExportPath(this, title, QString::fromStdString(spec.file_name), QString::fromStdString(spec.filter));
  if (!path.isEmpty())
    runExport(messages_, interactive_ ? this : nullptr, title, path, [&]() { exportFloor(spec, *c, path.toStdString()); });
}

void MainWindow::exportObjectsDialog(const ExportSpec<ObjectsExportSource>& spec) {
  const QString title = tr("Export %1").arg(QString::fromStdString(spec.title));
  const auto c = objects()->latest();
  if (!c) {
    messages_->warning(title,
                       tr("No objects measured yet: open the road demo (File menu), or measure the shown frame "
                          "(Objects menu)."),
                       interactive_ ? this : nullptr);
    return;
  }
  const QString path =
      askExportPath(this, title, QString::fromStdString(spec.file_name), QString::fromStdString(spec.filter));
  if (!path.isEmpty())
    runExport(messages_, interactive_ ? this : nullptr, title, path, [&]() { exportObjects(spec, *c, path.toStdString()); });
}

void MainWindow::exportView(const ExportSpec<ProfileExportSource>& spec, const QString& path) const {
  const ProfileView* view = heightsPanel()->profile();
  if (!view->section()) throw InputError(path.toStdString() + ": no profile: drag a section on the height map");
  const std::vector<NamedProfile> profiles = view->profiles();
  spec.writeAt(ProfileExportSource{profiles, view->section()->first, view->section()->second}, path.toStdString());
}

void MainWindow::exportProfile(const QString& path) const { exportView(exportSpec(viewExports(), "profile"), path); }

void MainWindow::exportViewDialog(const ExportSpec<ProfileExportSource>& spec) {
  const QString title = tr("Export %1").arg(QString::fromStdString(spec.title));
  if (heightsPanel()->profile()->series().empty()) {
    showStatus(tr("%1: no profile shown: open a scene and drag a section on the height map").arg(title), 8000);
    return;
  }
  const QString path =
      askExportPath(this, title, QString::fromStdString(spec.file_name), QString::fromStdString(spec.filter));
  if (!path.isEmpty())
    runExport(messages_, interactive_ ? this : nullptr, title, path, [&]() { exportView(spec, path); });
}

void MainWindow::exportProfileDialog() { exportViewDialog(exportSpec(viewExports(), "profile")); }

QImage MainWindow::grabScreenshot() { return grabWithGl(this); }

void MainWindow::saveScreenshot(const QString& path) { saveImageAtomic(grabScreenshot(), path.toStdString()); }

void MainWindow::saveViewDialog(const QString& what, const QString& name, const QImage& image) {
  const QString path = askExportPath(this, tr("Save screenshot of %1").arg(what), name, tr("PNG images (*.png)"));
  if (!path.isEmpty())
    runExport(messages_, interactive_ ? this : nullptr, tr("Save screenshot"), path,
              [&]() { saveImageAtomic(image, path.toStdString()); });
}

void MainWindow::saveScreenshotDialog() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Save screenshot"), "fslab.png", tr("PNG images (*.png)"));
  if (path.isEmpty()) return;
  runExport(messages_, interactive_ ? this : nullptr, tr("Save screenshot"), path, [&]() { saveScreenshot(path); });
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

bool MainWindow::hasUnsavedChanges() const { return sessions_->modified(); }

bool MainWindow::confirmClose() {
  if (!interactive_ || !sessions_->modified()) return true;
  QMessageBox box(QMessageBox::Warning, tr("Unsaved changes"),
                  tr("The session has changes that are not saved (parameters, target area, landmarks, picks or "
                     "rig). Save them before closing?"),
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
  box.setObjectName("unsavedChangesBox");
  if (!sessions_->currentPath().isEmpty()) box.setInformativeText(tr("Save writes %1.").arg(sessions_->currentPath()));
  box.setDefaultButton(QMessageBox::Save);
  switch (box.exec()) {
    case QMessageBox::Save: return sessions_->saveCurrent();  // false: the save dialog cancelled or failed
    case QMessageBox::Discard: return true;
    default: return false;
  }
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!confirmClose()) {
    event->ignore();
    return;
  }
  if (save_settings_) {
    QSettings settings;
    settings.setValue("mainWindow/geometry", saveGeometry());
    settings.setValue("mainWindow/state", saveState());
  }
  capture_->live()->stop();
  jobs_->cancel();
  event->accept();
}

}  // namespace fslab::ui
