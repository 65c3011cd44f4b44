#include "ui/session/session_manager.h"

#include <algorithm>

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QSettings>

#include "core/calib/interop.h"
#include "core/capture/source_spec.h"
#include "core/io/image_io.h"
#include "core/io/json_reader.h"
#include "core/io/landmarks.h"
#include "core/io/recording.h"
#include "core/io/report.h"
#include "core/util/error.h"
#include "core/tasks/workspace.h"
#include "ui/common/job_controller.h"
#include "ui/floor/floor_params_panel.h"
#include "ui/main_window.h"
#include "ui/session/session_host.h"

namespace fslab::ui {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxRecent = 10;
const char* kRecentKey = "session/recent";
const char* kSessionFilter = "fslab sessions (*.fslab.json *.json);;All files (*)";
const char* kImageFilter = "Images (*.png *.pgm *.ppm *.tif *.tiff *.bmp *.jpg *.jpeg);;All files (*)";
const char* kJsonFilter = "JSON files (*.json);;All files (*)";
// Rig files and the calibration files of other tools (core/calib/interop.h).
const char* kRigFilter =
    "Rigs and calibration files (*.json *.yaml *.yml *.xml *.cameramodel *.txt);;All files (*)";

fs::path toPath(const QString& s) { return fs::path(s.toStdString()); }

}  // namespace

SessionManager::SessionManager(SessionHost* host, QObject* parent) : QObject(parent), host_(host) {}

std::string SessionManager::snapshot() const {
  try {
    return sessionToJson(sessionOf(host_->workspace(), host_->currentFloorParams()), fs::path()).dump();
  } catch (const std::exception&) {
    return {};  // nothing a save could write either
  }
}

void SessionManager::setModified(bool on) {
  if (on == modified_) return;
  modified_ = on;
  emit modifiedChanged(on);
}

void SessionManager::markUnmodified() {
  saved_ = snapshot();
  setModified(false);
}

void SessionManager::checkModified() { setModified(snapshot() != saved_); }

SessionManager::FileKind SessionManager::classify(const QString& path) {
  const QFileInfo info(path);
  if (info.isDir()) {
    // A recording folder or a EuRoC dataset, read alike (core/io/recording.h).
    return recordingLayout(toPath(path)) ? FileKind::kRecording : FileKind::kUnknown;
  }
  const QString suffix = info.suffix().toLower();
  if (suffix == "json") {
    try {
      const nlohmann::json j = parseJsonFile(toPath(path));
      const std::string format = j.is_object() && j.contains("format") && j["format"].is_string()
                                     ? j["format"].get<std::string>() : "";
      if (format == kSessionFormat) return FileKind::kSession;
      if (format == "fslab.rig.v1") return FileKind::kRig;
      if (format == "fslab.landmarks.v1") return FileKind::kLandmarks;
      if (format == "fslab.observations.v1") return FileKind::kObservations;
      if (format == "fslab.floor.v1") return FileKind::kFloorParams;
      // Else a basalt calibration (read below) or nothing fslab reads.
      if (detectInputFormat(toPath(path)) != CalibFileFormat::kBasalt) return FileKind::kUnknown;
    } catch (const std::exception&) {
      return FileKind::kUnknown;
    }
  }
  static const QStringList kImageSuffixes{"png", "pgm", "ppm", "pnm", "tif", "tiff", "bmp", "jpg", "jpeg"};
  if (kImageSuffixes.contains(suffix)) return FileKind::kImage;
  // Other tools' calibration files, by content (a .txt only when it reads as COLMAP's or
  // OCamCalib's).
  try {
    if (suffix == "txt") {
      readCalibrationFile(toPath(path), detectInputFormat(toPath(path)));
      return FileKind::kRig;
    }
    if (canRead(detectInputFormat(toPath(path)))) return FileKind::kRig;
  } catch (const std::exception&) {
  }
  return FileKind::kUnknown;
}

bool SessionManager::startLoad(const QString& title, std::function<Workspace(const JobContext&)> work,
                               std::function<void(Workspace&)> done) {
  // Failures reach the window's jobs()->failed handler, which names the problem.
  if (host_->jobs()->start<Workspace>(title, std::move(work), std::move(done))) return true;
  showError(title, tr("busy with \"%1\": wait for it or cancel it").arg(host_->jobs()->currentTitle()));
  return false;
}

void SessionManager::showError(const QString& title, const QString& message) {
  emit error(title + ": " + message);
  host_->showWarning(title, message);
}

QString SessionManager::lastFolder(const char* key) const {
  return QSettings().value(QString("folders/") + key).toString();
}

void SessionManager::rememberFolder(const char* key, const QString& path) {
  QSettings().setValue(QString("folders/") + key, QFileInfo(path).absolutePath());
}

QStringList SessionManager::recentSessions() const {
  return QSettings().value(kRecentKey).toStringList();
}

void SessionManager::addRecent(const QString& path) {
  const QString abs = QFileInfo(path).absoluteFilePath();
  QStringList recent = recentSessions();
  recent.removeAll(abs);
  recent.prepend(abs);
  while (recent.size() > kMaxRecent) recent.removeLast();
  QSettings().setValue(kRecentKey, recent);
  rebuildRecentMenu();
  emit recentChanged();
}

void SessionManager::attachRecentMenu(QMenu* menu) {
  recent_menu_ = menu;
  rebuildRecentMenu();
}

void SessionManager::rebuildRecentMenu() {
  if (!recent_menu_) return;
  recent_menu_->clear();
  const QStringList recent = recentSessions();
  for (int i = 0; i < recent.size(); ++i) {
    const QString path = recent[i];
    QAction* a = recent_menu_->addAction(QString("&%1 %2").arg((i + 1) % 10).arg(QFileInfo(path).fileName()),
                                         this, [this, path]() { openSession(path); });
    a->setToolTip(path);
    a->setStatusTip(path);
  }
  recent_menu_->setEnabled(!recent.isEmpty());
  if (!recent.isEmpty()) {
    recent_menu_->addSeparator();
    recent_menu_->addAction(tr("Clear list"), this, [this]() {
      QSettings().remove(kRecentKey);
      rebuildRecentMenu();
      emit recentChanged();
    });
  }
}

void SessionManager::openSession(const QString& path) {
  Session session;
  try {
    session = readSession(toPath(path));
  } catch (const std::exception& e) {
    showError(tr("Open session"), QString::fromStdString(e.what()));
    return;
  }
  const QString abs = QFileInfo(path).absoluteFilePath();
  startLoad(
      tr("Opening session %1").arg(QFileInfo(path).fileName()),
      [session](const JobContext& ctx) { return sessionWorkspace(session, ctx.progressCallback()); },
      [this, abs](Workspace& w) {
        if (w.title.empty() || w.source.kind != SessionSource::Kind::kBuiltin) {
          w.title = QFileInfo(abs).fileName().toStdString();
        }
        const bool live = w.source.kind == SessionSource::Kind::kLive;
        const bool road = w.source.kind == SessionSource::Kind::kBuiltin && w.source.scene == "road";
        const std::string spec = w.source.spec;
        const nlohmann::json capture = w.source.capture;
        host_->setWorkspace(std::move(w));
        current_path_ = abs;
        addRecent(abs);
        if (live) {
          try {
            CaptureRequest request =
                capture.is_object() ? CaptureRequest::fromJson(capture) : CaptureRequest{};
            request.source = spec;
            host_->openLiveSource(request);  // a setting it cannot use: failed(), named
          } catch (const std::exception& e) {
            emit error(tr("%1: source.capture: %2").arg(abs, QString::fromStdString(e.what())));
          }
        }
        // The road scene's objects need its empty background too: measured again.
        if (road) host_->openRoadDemo(true);
      });
}

bool SessionManager::saveSession(const QString& path) {
  try {
    writeSession(toPath(path), sessionOf(host_->workspace(), host_->currentFloorParams()));
  } catch (const std::exception& e) {
    showError(tr("Save session"), QString::fromStdString(e.what()));
    return false;
  }
  current_path_ = QFileInfo(path).absoluteFilePath();
  addRecent(current_path_);
  markUnmodified();
  host_->showStatus(tr("Saved %1").arg(path), 4000);
  emit sessionSaved(current_path_);
  return true;
}

void SessionManager::openSessionDialog() {
  const QString path = QFileDialog::getOpenFileName(host_->dialogParent(), tr("Open session"), lastFolder("session"),
                                                    tr(kSessionFilter));
  if (path.isEmpty()) return;
  rememberFolder("session", path);
  openSession(path);
}

bool SessionManager::saveSessionDialog() {
  QString start = current_path_;
  if (start.isEmpty()) start = QDir(lastFolder("session")).filePath("session.fslab.json");
  const QString path = QFileDialog::getSaveFileName(host_->dialogParent(), tr("Save session"), start, tr(kSessionFilter));
  if (path.isEmpty()) return false;
  rememberFolder("session", path);
  return saveSession(path);
}

bool SessionManager::saveCurrent() {
  return current_path_.isEmpty() ? saveSessionDialog() : saveSession(current_path_);
}

void SessionManager::openImagesDialog() {
  const QStringList paths = QFileDialog::getOpenFileNames(
      host_->dialogParent(), tr("Open a stereo pair: select the left and the right image"), lastFolder("images"),
      tr(kImageFilter));
  if (paths.isEmpty()) return;
  rememberFolder("images", paths.front());
  if (paths.size() != 2) {
    showError(tr("Open images"), tr("select two images, the left and the right one (got %1)").arg(paths.size()));
    return;
  }
  QString rig;
  if (host_->workspace().rig.cameras.empty()) {
    rig = QFileDialog::getOpenFileName(host_->dialogParent(), tr("The rig of these images"), lastFolder("rig"), tr(kRigFilter));
    if (rig.isEmpty()) return;
    rememberFolder("rig", rig);
  }
  openFiles(rig.isEmpty() ? paths : QStringList{paths[0], paths[1], rig});
}

Rig SessionManager::loadRig(const QStringList& paths) {
  std::vector<fs::path> files;
  for (const QString& p : paths) files.push_back(toPath(p));
  std::vector<Warning> warnings;
  Rig rig = readDetectedFiles(files, &warnings);
  // Masks are kept by absolute path: a session saved elsewhere still finds them.
  resolveMaskPaths(rig, files[0].parent_path());
  QStringList lines;
  for (const Warning& w : warnings) lines << QString::fromStdString(warningLine(w));
  if (!lines.isEmpty()) host_->showStatus(tr("Open rig: ") + lines.join("; "), 30000);
  return rig;
}

void SessionManager::openImages(const QString& left, const QString& right, const QStringList& rig_paths) {
  Rig rig;
  Landmarks landmarks = host_->workspace().landmarks;
  try {
    rig = rig_paths.isEmpty() ? host_->workspace().rig : loadRig(rig_paths);
    rig.left();  // a stereo rig, or a message naming what is missing
    rig.right();
  } catch (const std::exception& e) {
    showError(tr("Open images"), rig_paths.isEmpty() ? tr("open a rig file first (%1)").arg(e.what())
                                                    : QString::fromStdString(e.what()));
    return;
  }
  const fs::path l = toPath(left), r = toPath(right);
  startLoad(
      tr("Opening %1 and %2").arg(QFileInfo(left).fileName(), QFileInfo(right).fileName()),
      [l, r, rig, landmarks](const JobContext&) { return imagesWorkspace(l, r, rig, landmarks); },
      [this](Workspace& w) {
        current_path_.clear();
        host_->setWorkspace(std::move(w));
      });
}

void SessionManager::openRecordingDialog() {
  const QString dir = QFileDialog::getExistingDirectory(host_->dialogParent(), tr("Open a recording folder"), lastFolder("recording"));
  if (dir.isEmpty()) return;
  QSettings().setValue("folders/recording", dir);
  openRecording(dir);
}

void SessionManager::openRecording(const QString& dir) {
  std::optional<Rig> rig;
  if (!host_->workspace().rig.cameras.empty()) rig = host_->workspace().rig;
  const Landmarks landmarks = host_->workspace().landmarks;
  const fs::path d = toPath(dir);
  // The recording's own rig first; the window's rig when it has none.
  startLoad(
      tr("Opening recording %1").arg(QFileInfo(dir).fileName()),
      [d, rig, landmarks](const JobContext&) {
        try {
          return recordingWorkspace(d, 0, std::nullopt, landmarks);
        } catch (const InputError&) {
          if (!rig) throw;
          return recordingWorkspace(d, 0, rig, landmarks);
        }
      },
      [this](Workspace& w) {
        current_path_.clear();
        host_->setWorkspace(std::move(w));
      });
}

void SessionManager::showRecordingFrame(long frame) {
  const Workspace& now = host_->workspace();
  if (now.source.kind != SessionSource::Kind::kRecording) return;
  try {
    Workspace w = recordingWorkspace(now.source.recording, frame, now.rig, now.landmarks);
    host_->showFrame(w.left, w.right, frame, w.fields, w.swap_fields);
  } catch (const std::exception& e) {
    showError(tr("Recording"), QString::fromStdString(e.what()));
  }
}

void SessionManager::openRigDialog() {
  // Two files: a ROS camera_info pair (left, right).
  const QStringList paths =
      QFileDialog::getOpenFileNames(host_->dialogParent(), tr("Open rig"), lastFolder("rig"), tr(kRigFilter));
  if (paths.isEmpty()) return;
  rememberFolder("rig", paths.front());
  applyRig(paths);
}

void SessionManager::openLandmarksDialog() {
  const QString path = QFileDialog::getOpenFileName(host_->dialogParent(), tr("Open landmarks"), lastFolder("landmarks"), tr(kJsonFilter));
  if (path.isEmpty()) return;
  rememberFolder("landmarks", path);
  applyLandmarks(path);
}

void SessionManager::applyRig(const QStringList& paths) {
  try {
    const Rig rig = loadRig(paths);
    const Workspace& w = host_->workspace();
    if (!w.left.empty()) checkFrameMatchesRig(w.left, w.right, w.fields, w.swap_fields, rig);
    host_->applyRig(rig);
  } catch (const std::exception& e) {
    showError(tr("Open rig"), QString::fromStdString(e.what()));
  }
}

void SessionManager::applyLandmarks(const QString& path) {
  try {
    host_->setLandmarks(readLandmarks(toPath(path)));
  } catch (const std::exception& e) {
    showError(tr("Open landmarks"), QString::fromStdString(e.what()));
  }
}

void SessionManager::applyObservations(const QString& path) {
  try {
    host_->setObservations(readObservations(toPath(path)));
  } catch (const std::exception& e) {
    showError(tr("Open observations"), QString::fromStdString(e.what()));
  }
}

void SessionManager::applyFloorParams(const QString& path) {
  try {
    host_->applyFloorParams(readFloorParams(toPath(path)));
  } catch (const std::exception& e) {
    showError(tr("Open floor parameters"), QString::fromStdString(e.what()));
  }
}

void SessionManager::openFiles(const QStringList& paths) {
  QStringList images, rigs;
  for (const QString& path : paths) {
    switch (classify(path)) {
      case FileKind::kSession: openSession(path); return;
      case FileKind::kRecording: openRecording(path); return;
      case FileKind::kRig: rigs << path; break;
      case FileKind::kLandmarks: applyLandmarks(path); break;
      case FileKind::kObservations: applyObservations(path); break;
      case FileKind::kFloorParams: applyFloorParams(path); break;
      case FileKind::kImage: images << path; break;
      case FileKind::kUnknown:
        showError(tr("Open"), tr("%1: not a session, rig, landmarks, observations or floor parameters "
                                 "file, an image or a recording folder").arg(path));
        break;
    }
  }
  if (images.size() == 2) {
    // "right" in the second name or neither: keep the order; "right" in the first: swap.
    const bool swap = QFileInfo(images[0]).fileName().contains("right", Qt::CaseInsensitive) &&
                      !QFileInfo(images[1]).fileName().contains("right", Qt::CaseInsensitive);
    if (swap) std::swap(images[0], images[1]);
    openImages(images[0], images[1], rigs);
  } else if (!images.isEmpty()) {
    showError(tr("Open images"), tr("drop two images, the left and the right one (got %1)").arg(images.size()));
  } else if (!rigs.isEmpty()) {
    applyRig(rigs);
  }
}

}  // namespace fslab::ui
