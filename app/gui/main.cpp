// fslab: the Qt application.
//
//   fslab [--demo | --scene NAME | --session FILE] [--dock NAME] [--screenshot FILE.png] [--size WxH] [--timeout S]
//         [--export-heights FILE.csv] [--export-grid FILE.csv] [--export-rectified-left FILE.png]
//         [--export-rectified-right FILE.png] [--export-disparity FILE.png] [FILE...]
//
// --demo opens the built-in synthetic scene "floor" (core/synth); --session a session
// file (fslab.session.v1, docs/sessions.md). FILE... are opened as if dropped on the
// window (a session, a rig, landmarks, two images, a recording folder). --screenshot saves the
// whole window, 3D view included, once it is shown and the scene (with --demo) has loaded
// and drawn, then exits: 0 when the PNG was written, 1 on failure or after --timeout
// seconds, 2 for bad arguments. Screenshots use a fixed window size (--size, default
// 1600x900) and neither read nor write the saved window layout, so they are repeatable.
// The --export-* options (with --demo or --session), one per row of the floor exports table
// (core/tasks/exports.h), compute the floor heights once with the default parameters over
// the scene's target area, write the files exactly as `fslab-cli floor` does (--out,
// --grid-out, --rectified-left/right, --disparity) and exit: 0 when written, 1 on failure.
// --help and --version need no display; without one anything else exits 1 with a message.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <QApplication>
#include <QCommandLineParser>
#include <QIcon>
#include <QRegularExpression>
#include <QTimer>
#include <QWindow>

#include "core/capture/detached_jobs.h"
#include "core/io/report.h"
#include "ui/common/app_setup.h"
#include "ui/floor/floor_controller.h"
#include "ui/floor/floor_export.h"
#include "ui/common/job_controller.h"
#include "ui/main_window.h"
#include "ui/session/session_manager.h"

namespace {

void fail(const QString& message, int code) {
  std::fprintf(stderr, "fslab: %s\n", qPrintable(message));
  QCoreApplication::exit(code);
}

// Saves the screenshot as soon as the window is exposed and no job or floor computation
// is running or pending (so the status bar and the floor views show the finished state);
// the 3D view renders when its framebuffer is grabbed, so the picture is complete.
void saveWhenExposed(fslab::ui::MainWindow* window, const QString& path) {
  if (!window->windowHandle() || !window->windowHandle()->isExposed() || window->busy()) {
    QTimer::singleShot(50, window, [window, path]() { saveWhenExposed(window, path); });
    return;
  }
  try {
    window->saveScreenshot(path);
    std::fprintf(stderr, "fslab: saved %s (%dx%d)\n", qPrintable(path), window->width(),
                 window->height());
    QCoreApplication::exit(0);
  } catch (const std::exception& e) {
    fail(QString::fromStdString(e.what()), 1);
  }
}

// The floor exports asked for: each row's id with its path.
using Exports = std::vector<std::pair<std::string, QString>>;

// Writes the requested files from the first floor result, then exits.
// `frame`: of the points' and the raster's coordinates (--z-up).
void exportWhenComputed(fslab::ui::MainWindow* window, const Exports& ex, fslab::OutputFrame frame) {
  fslab::ui::FloorController* floor = window->floor();
  QObject::connect(floor, &fslab::ui::FloorController::resultReady, window,
                   [ex, frame](std::shared_ptr<const fslab::ui::FloorComputation> c) {
                     try {
                       for (const auto& [id, path] : ex) fslab::ui::exportFloor(id, *c, path.toStdString(), frame);
                       std::fprintf(stderr, "fslab: %s\n", qPrintable(fslab::ui::FloorController::statusLine(*c)));
                       QCoreApplication::exit(0);
                     } catch (const std::exception& e) {
                       fail(QString::fromStdString(e.what()), 1);
                     }
                   });
  QObject::connect(floor, &fslab::ui::FloorController::failed, window,
                   [](const QString& message) { fail(message, 1); });
}

// QGuiApplication takes "-session ID" / "--session ID" for X11 session management out
// of argv before any parser sees it: ours is taken out first.
std::optional<QString> takeSessionArgument(int& argc, char** argv) {
  std::optional<QString> value;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--session" || arg == "-session") && i + 1 < argc) {
      value = QString::fromLocal8Bit(argv[++i]);
    } else if (arg.rfind("--session=", 0) == 0) {
      value = QString::fromLocal8Bit(argv[i] + 10);
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  argv[argc] = nullptr;
  return value;
}

// The command line, for the application and for --help / --version without a display.
struct Options {
  QCommandLineOption demo{"demo", "Open the built-in synthetic scene \"floor\"."};
  QCommandLineOption screenshot{"screenshot", "Save the window as FILE.png and exit.", "FILE.png"};
  QCommandLineOption size{"size", "Window size for --screenshot (default 1600x900).", "WxH", "1600x900"};
  QCommandLineOption timeout{"timeout", "Give up --screenshot after S seconds (default 60).", "S", "60"};
  QCommandLineOption session{"session", "Open the session FILE (fslab.session.v1).", "FILE"};
  QCommandLineOption scene{"scene", "Open the built-in scene NAME (floor, road); implies --demo.", "NAME"};
  QCommandLineOption z_up{"z-up", "With --export-points / --export-raster: write them in ROS's z-up frame "
                                  "(x = Z, y = X, z = Y) instead of fslab's +Y up."};
  QCommandLineOption dock{"dock", "Raise the dock NAME first (floorParams, landmarks, heights, floorResults, objects, messages).",
                          "NAME"};

  // --export-ID FILE.EXT for each floor export (core/tasks/exports.h), in the table's order.
  std::vector<QCommandLineOption> exports = [] {
    std::vector<QCommandLineOption> list;
    for (const auto& e : fslab::floorExports()) {
      const std::string ext = std::filesystem::path(e.file_name).extension().string();
      list.emplace_back(QString::fromStdString(e.appOption()),
                        QString::fromStdString("With --demo: write the " + e.title + " and exit."),
                        QString::fromStdString("FILE" + ext));
    }
    return list;
  }();

  // The floor exports asked for, in the table's order.
  Exports exportsAsked(const QCommandLineParser& parser) const {
    Exports asked;
    for (std::size_t i = 0; i < exports.size(); ++i) {
      const QString path = parser.value(exports[i]);
      if (!path.isEmpty()) asked.emplace_back(fslab::floorExports()[i].id, path);
    }
    return asked;
  }

  void addTo(QCommandLineParser& parser) const {
    parser.setApplicationDescription("fslab — fisheye stereo floor heights and 3D measurement");
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addOptions({demo, session, scene, dock, screenshot, size, timeout});
    for (const QCommandLineOption& e : exports) parser.addOption(e);
    parser.addOption(z_up);
    parser.addPositionalArgument("files", "Files to open, as if dropped on the window.", "[FILE...]");
  }
};

void setApplicationInfo() {
  QCoreApplication::setOrganizationName("fslab");
  QCoreApplication::setApplicationName("fslab");
  QCoreApplication::setApplicationVersion(fslab::softwareVersion());
}

bool asksForHelpOrVersion(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help" || a == "--help-all" || a == "-?" || a == "-v" || a == "--version") return true;
  }
  return false;
}

// Qt aborts (SIGABRT) when it finds no display; a user over ssh gets a message instead.
// QT_QPA_PLATFORM set: the user chose a platform (offscreen, vnc, ...), Qt reports on it.
std::optional<std::string> missingDisplay() {
  auto set = [](const char* name) {
    const char* v = std::getenv(name);
    return v && *v;
  };
  if (set("QT_QPA_PLATFORM") || set("DISPLAY") || set("WAYLAND_DISPLAY")) return std::nullopt;
  return "no display: neither DISPLAY nor WAYLAND_DISPLAY is set. Run fslab on a desktop, under xvfb-run for "
         "--screenshot or --export-*, or use fslab-cli for batch work";
}

}  // namespace

int main(int argc, char** argv) {
  fslab::ui::prepareApplication();
  const std::optional<QString> session_file = takeSessionArgument(argc, argv);
  if (asksForHelpOrVersion(argc, argv)) {  // no display needed
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], "-v") == 0 || std::strcmp(argv[i], "--version") == 0) {
        std::printf("%s\n", fslab::versionText("fslab").c_str());
        return 0;
      }
    }
    QCoreApplication app(argc, argv);
    setApplicationInfo();
    const Options o;
    QCommandLineParser parser;
    o.addTo(parser);
    parser.process(app);  // prints and exits
    return 0;
  }
  if (const auto why = missingDisplay()) {
    std::fprintf(stderr, "fslab: %s\n", why->c_str());
    return 1;
  }
  QApplication app(argc, argv);
  setApplicationInfo();
  QApplication::setDesktopFileName("io.github.fslab.Fslab");  // resources/*.desktop
  QApplication::setWindowIcon(QIcon(":/icons/fslab-256.png"));  // resources/fslab.qrc

  const Options o;
  QCommandLineParser parser;
  o.addTo(parser);
  parser.process(app);
  if ((parser.isSet(o.demo) || parser.isSet(o.scene)) && session_file) {
    std::fprintf(stderr, "fslab: --demo/--scene and --session exclude each other\n");
    return 2;
  }

  fslab::ui::MainWindow window;
  const bool shoot = parser.isSet(o.screenshot);
  const bool load = parser.isSet(o.demo) || parser.isSet(o.scene) || session_file.has_value();
  if (parser.isSet(o.dock) && !window.raiseDock(parser.value(o.dock))) {
    std::fprintf(stderr, "fslab: --dock: unknown dock \"%s\"\n", qPrintable(parser.value(o.dock)));
    return 2;
  }
  // Opens what the command line names; the window shows it when the job is done.
  auto open = [&]() {
    if (session_file) {
      window.sessions()->openSession(*session_file);
    } else if (parser.isSet(o.scene)) {
      window.openBuiltinScene(parser.value(o.scene));
    } else if (parser.isSet(o.demo)) {
      window.openDemoScene();
    } else if (!parser.positionalArguments().isEmpty()) {
      window.sessions()->openFiles(parser.positionalArguments());
    }
  };
  const Exports exports = o.exportsAsked(parser);
  const bool framed = std::any_of(exports.begin(), exports.end(),
                                  [](const auto& e) { return e.first == "points" || e.first == "raster"; });
  if (parser.isSet(o.z_up) && !framed) {
    std::fprintf(stderr, "fslab: --z-up changes the frame of --export-points and --export-raster only: give one\n");
    return 2;
  }
  if (!exports.empty()) {
    if (!load || shoot) {
      std::fprintf(stderr, "fslab: --export-* need --demo or --session and exclude --screenshot\n");
      return 2;
    }
    window.setSaveSettingsOnClose(false);
    window.setInteractive(false);
    QObject::connect(window.jobs(), &fslab::ui::JobController::failed, &window,
                     [](const QString&, const QString& message) { fail(message, 1); });
    exportWhenComputed(&window, exports,
                       parser.isSet(o.z_up) ? fslab::OutputFrame::kRosZUp : fslab::OutputFrame::kFslab);
    QObject::connect(window.sessions(), &fslab::ui::SessionManager::error, &window,
                     [](const QString& message) { fail(message, 1); });
    QTimer::singleShot(0, &window, open);  // in the event loop: a failure can exit
    return app.exec();
  }
  if (shoot) {
    const auto m = QRegularExpression("^(\\d+)x(\\d+)$").match(parser.value(o.size));
    bool ok = false;
    const double seconds = parser.value(o.timeout).toDouble(&ok);
    if (!m.hasMatch() || m.captured(1).toInt() < 200 || m.captured(2).toInt() < 200) {
      std::fprintf(stderr, "fslab: --size: expected WxH with both >= 200, got \"%s\"\n",
                   qPrintable(parser.value(o.size)));
      return 2;
    }
    if (!ok || !(seconds > 0)) {
      std::fprintf(stderr, "fslab: --timeout: expected seconds > 0, got \"%s\"\n",
                   qPrintable(parser.value(o.timeout)));
      return 2;
    }
    window.setSaveSettingsOnClose(false);
    window.setInteractive(false);
    window.resize(m.captured(1).toInt(), m.captured(2).toInt());
    QTimer::singleShot(int(seconds * 1000), &window, [seconds]() {
      fail(QString("--screenshot: timed out after %1 s").arg(seconds), 1);
    });
  } else {
    window.restoreSettings();
  }
  window.show();

  const QString shot_path = parser.value(o.screenshot);
  if (load) {
    if (shoot) {
      QObject::connect(&window, &fslab::ui::MainWindow::workspaceChanged, &window,
                       [&window, shot_path]() {
                         QTimer::singleShot(0, &window, [&window, shot_path]() {
                           saveWhenExposed(&window, shot_path);
                         });
                       });
      QObject::connect(window.jobs(), &fslab::ui::JobController::failed, &window,
                       [](const QString&, const QString& message) { fail(message, 1); });
      QObject::connect(window.sessions(), &fslab::ui::SessionManager::error, &window,
                       [](const QString& message) { fail(message, 1); });
    }
    QTimer::singleShot(0, &window, open);  // in the event loop: a failure can exit
  } else {
    if (shoot) QTimer::singleShot(0, &window, [&window, shot_path]() { saveWhenExposed(&window, shot_path); });
    QTimer::singleShot(0, &window, open);  // in the event loop: a failure can exit
  }
  const int rc = app.exec();
  // A recording still writing its queue, cameras still being released: finished before
  // the process exits, so that no frame taken is lost and no library call outlives main.
  window.stopLiveSource();
  fslab::waitForBackgroundJobs(std::chrono::seconds(20));
  return rc;
}
