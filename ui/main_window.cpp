#include "ui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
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

#include "core/util/error.h"
#include "ui/floor_controller.h"
#include "ui/floor_export.h"
#include "ui/floor_params_panel.h"
#include "ui/floor_results_view.h"
#include "ui/image_view.h"
#include "ui/job_controller.h"
#include "ui/landmark_panel.h"
#include "ui/overlays.h"
#include "ui/scene_view_3d.h"
#include "ui/screenshot.h"
#include "ui/stereo_view.h"
#include "ui/target_area_view.h"

namespace fslab::ui {
namespace {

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
      floor_(new FloorController(this)) {
  setWindowTitle("fslab");
  setCentralWidget(stereo_);
  scene_dock_->setObjectName("sceneDock");
  scene_dock_->setWidget(scene_);
  addDockWidget(Qt::RightDockWidgetArea, scene_dock_);
  createFloorDocks();
  createLandmarkDock();
  createMenus();
  createStatusBar();
  resize(1600, 900);
  resizeDocks({scene_dock_}, {520}, Qt::Horizontal);

  connect(stereo_, &StereoView::pixelHovered, this, &MainWindow::showPixel);
  connect(stereo_, &StereoView::pixelClicked, this, [this](const QString& cam, const QPointF& p) {
    statusBar()->showMessage(
        tr("clicked %1 (u, v) = (%2, %3)").arg(cam).arg(p.x(), 0, 'f', 1).arg(p.y(), 0, 'f', 1),
        5000);
  });
}

MainWindow::~MainWindow() = default;

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  open_demo_action_ = file->addAction(tr("Open &demo scene"), this, &MainWindow::openDemoScene);
  open_demo_action_->setShortcut(QKeySequence(QStringLiteral("Ctrl+D")));
  file->addSeparator();
  QAction* export_heights = file->addAction(tr("Export &heights CSV…"), this, [this]() {
    exportDialog(tr("Export heights CSV"), "heights.csv", tr("CSV files (*.csv)"), &exportHeightsCsv);
  });
  export_heights->setShortcut(QKeySequence(QStringLiteral("Ctrl+E")));
  file->addAction(tr("Export &grid CSV…"), this, [this]() {
    exportDialog(tr("Export grid CSV"), "grid.csv", tr("CSV files (*.csv)"), &exportGridCsv);
  });
  file->addAction(tr("Export &disparity PNG…"), this, [this]() {
    exportDialog(tr("Export disparity PNG"), "disparity.png", tr("PNG images (*.png)"), &exportDisparityPng);
  });
  file->addSeparator();
  file->addAction(tr("Save &screenshot…"), this, &MainWindow::saveScreenshotDialog);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* pose = menuBar()->addMenu(tr("&Pose"));
  pose->addAction(landmark_panel_->undoAction());
  pose->addAction(landmark_panel_->redoAction());
  pose->addSeparator();
  pose->addAction(landmark_panel_->solveAction());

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
  });
}

void MainWindow::openBuiltinScene(const QString& name) {
  const std::string scene = name.toStdString();
  jobs_->start<Workspace>(
      tr("Rendering the built-in scene \"%1\"").arg(name),
      [scene](const JobContext& ctx) { return builtinSceneWorkspace(scene, ctx.progressCallback()); },
      [this](Workspace& w) { setWorkspace(std::move(w)); });
}

void MainWindow::setWorkspace(Workspace workspace) {
  workspace_ = std::move(workspace);
  setWindowTitle(workspace_.title.empty() ? QString("fslab")
                                          : QString::fromStdString(workspace_.title) + " — fslab");
  stereo_->left()->setImage(workspace_.left);
  stereo_->right()->setImage(workspace_.right);
  showOverlays();
  scene_->setRig(workspace_.rig);
  scene_->setLandmarks(workspace_.landmarks);
  scene_->setTargetArea(workspace_.target_area);
  scene_->resetCamera();
  top_view_->setRig(workspace_.rig);
  top_view_->setTargetArea(workspace_.target_area);
  results_->clear();
  floor_label_->clear();
  landmark_panel_->setWorkspace(workspace_);
  try {
    floor_->setInput(workspace_.left, workspace_.right, workspace_.rig);
    if (workspace_.target_area) {
      FloorParams params = params_panel_->params();
      params.target_area = *workspace_.target_area;
      params_panel_->setParams(params);
      floor_->request(params_panel_->params());
    }
  } catch (const std::exception& e) {
    floor_label_->setText(tr("Floor heights: %1").arg(QString::fromStdString(e.what())));
  }
  emit workspaceChanged();
}

void MainWindow::createLandmarkDock() {
  landmark_panel_ = new LandmarkPanel(stereo_);
  auto* dock = new QDockWidget(tr("Landmarks"));
  dock->setObjectName("landmarksDock");
  dock->setWidget(landmark_panel_);
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  connect(landmark_panel_, &LandmarkPanel::observationsChanged, this, [this]() {
    workspace_.observations.cameras = landmark_panel_->observations();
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
    floor_->setInput(workspace_.left, workspace_.right, workspace_.rig);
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
  statusBar()->clearMessage();  // a temporary message would hide the floor line
  floor_label_->setText(FloorController::statusLine(*c));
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

QString MainWindow::floorStatus() const { return floor_label_->text(); }

bool MainWindow::busy() const { return jobs_->busy() || floor_->busy() || floor_->hasPending(); }

void MainWindow::exportDialog(const QString& title, const QString& name, const QString& filter,
                              void (*write)(const FloorComputation&, const std::filesystem::path&)) {
  const auto c = floor_->latest();
  if (!c) {
    QMessageBox::information(this, title, tr("No floor heights yet: open a scene first."));
    return;
  }
  QSettings settings;
  const QString dir = settings.value("export/folder").toString();
  const QString path = QFileDialog::getSaveFileName(this, title, dir.isEmpty() ? name : dir + "/" + name, filter);
  if (path.isEmpty()) return;
  settings.setValue("export/folder", QFileInfo(path).absolutePath());
  try {
    write(*c, path.toStdString());
    statusBar()->showMessage(tr("Saved %1").arg(path), 4000);
  } catch (const std::exception& e) {
    QMessageBox::warning(this, title, QString::fromStdString(e.what()));
  }
}

QImage MainWindow::grabScreenshot() { return grabWithGl(this); }

void MainWindow::saveScreenshot(const QString& path) {
  saveImageAtomic(grabScreenshot(), path.toStdString());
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

void MainWindow::closeEvent(QCloseEvent* event) {
  if (save_settings_) {
    QSettings settings;
    settings.setValue("mainWindow/geometry", saveGeometry());
    settings.setValue("mainWindow/state", saveState());
  }
  jobs_->cancel();
  event->accept();
}

}  // namespace fslab::ui
