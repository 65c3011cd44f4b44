// fslab: the Qt application.
//
//   fslab [--demo] [--screenshot FILE.png] [--size WxH] [--timeout S]
//
// --demo opens the built-in synthetic scene "floor" (core/synth). --screenshot saves the
// whole window, 3D view included, once it is shown and the scene (with --demo) has loaded
// and drawn, then exits: 0 when the PNG was written, 1 on failure or after --timeout
// seconds, 2 for bad arguments. Screenshots use a fixed window size (--size, default
// 1600x900) and neither read nor write the saved window layout, so they are repeatable.
#include <cstdio>

#include <QApplication>
#include <QCommandLineParser>
#include <QRegularExpression>
#include <QTimer>
#include <QWindow>

#include "ui/app_setup.h"
#include "ui/job_controller.h"
#include "ui/main_window.h"

namespace {

void fail(const QString& message, int code) {
  std::fprintf(stderr, "fslab: %s\n", qPrintable(message));
  QCoreApplication::exit(code);
}

// Saves the screenshot as soon as the window is exposed and no job is running (so the
// status bar shows the finished state); the 3D view renders when its framebuffer is
// grabbed, so the picture is complete.
void saveWhenExposed(fslab::ui::MainWindow* window, const QString& path) {
  if (!window->windowHandle() || !window->windowHandle()->isExposed() || window->jobs()->busy()) {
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

}  // namespace

int main(int argc, char** argv) {
  fslab::ui::prepareApplication();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("fslab");
  QApplication::setApplicationName("fslab");
  QApplication::setApplicationVersion(FSLAB_VERSION);

  QCommandLineParser parser;
  parser.setApplicationDescription("fslab — fisheye stereo floor heights and 3D measurement");
  parser.addHelpOption();
  parser.addVersionOption();
  const QCommandLineOption demo("demo", "Open the built-in synthetic scene \"floor\".");
  const QCommandLineOption screenshot("screenshot", "Save the window as FILE.png and exit.",
                                      "FILE.png");
  const QCommandLineOption size("size", "Window size for --screenshot (default 1600x900).", "WxH",
                                "1600x900");
  const QCommandLineOption timeout("timeout", "Give up --screenshot after S seconds (default 60).",
                                   "S", "60");
  parser.addOptions({demo, screenshot, size, timeout});
  parser.process(app);

  fslab::ui::MainWindow window;
  const bool shoot = parser.isSet(screenshot);
  if (shoot) {
    const auto m = QRegularExpression("^(\\d+)x(\\d+)$").match(parser.value(size));
    bool ok = false;
    const double seconds = parser.value(timeout).toDouble(&ok);
    if (!m.hasMatch() || m.captured(1).toInt() < 200 || m.captured(2).toInt() < 200) {
      std::fprintf(stderr, "fslab: --size: expected WxH with both >= 200, got \"%s\"\n",
                   qPrintable(parser.value(size)));
      return 2;
    }
    if (!ok || !(seconds > 0)) {
      std::fprintf(stderr, "fslab: --timeout: expected seconds > 0, got \"%s\"\n",
                   qPrintable(parser.value(timeout)));
      return 2;
    }
    window.setSaveSettingsOnClose(false);
    window.resize(m.captured(1).toInt(), m.captured(2).toInt());
    QTimer::singleShot(int(seconds * 1000), &window, [seconds]() {
      fail(QString("--screenshot: timed out after %1 s").arg(seconds), 1);
    });
  } else {
    window.restoreSettings();
  }
  window.show();

  const QString shot_path = parser.value(screenshot);
  if (parser.isSet(demo)) {
    if (shoot) {
      QObject::connect(&window, &fslab::ui::MainWindow::workspaceChanged, &window,
                       [&window, shot_path]() {
                         QTimer::singleShot(0, &window, [&window, shot_path]() {
                           saveWhenExposed(&window, shot_path);
                         });
                       });
      QObject::connect(window.jobs(), &fslab::ui::JobController::failed, &window,
                       [](const QString&, const QString& message) { fail(message, 1); });
    }
    window.openDemoScene();
  } else if (shoot) {
    QTimer::singleShot(0, &window, [&window, shot_path]() { saveWhenExposed(&window, shot_path); });
  }
  return app.exec();
}
