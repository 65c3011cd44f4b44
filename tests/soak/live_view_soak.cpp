// fslab-soak-live: the app's live view with recording on, for soak.py (docs/performance.md,
// "Soak"). Opens a session whose source is live (a synthetic scene at its own rate) in the
// real main window — the live view, the floor heights on every frame shown (latest wins),
// File → Record live frames — until the source has delivered --pairs pairs, then stops
// the recording and the source and checks what was written.
//
//   fslab-soak-live --session FILE --record DIR --pairs N
//
// Prints "pid P" first and "pairs N" to stderr every 100 pairs (soak.py samples the process's memory, file
// descriptors and threads at those lines). Exit 0 when the recording holds every pair the
// writer took, the pairs since recording started are recorded or counted as dropped by the
// writer, and the floor heights were computed; 1 otherwise; 2 for bad arguments.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <QApplication>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include "core/capture/detached_jobs.h"
#include "core/io/recording.h"
#include "ui/common/app_setup.h"
#include "ui/floor/floor_controller.h"
#include "ui/capture/live_source.h"
#include "ui/main_window.h"
#include "ui/session/session_manager.h"

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "fslab-soak-live: %s\n", message.c_str());
  return 1;
}

int run(const QString& session, const QString& record_dir, long pairs) {
  using fslab::ui::LiveSource;
  using fslab::ui::MainWindow;
  MainWindow w;
  w.setSaveSettingsOnClose(false);
  w.setInteractive(false);
  w.resize(1280, 800);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return fail("the window was not shown");
  QObject::connect(w.sessions(), &fslab::ui::SessionManager::error, [](const QString& m) {
    std::fprintf(stderr, "fslab-soak-live: %s\n", qPrintable(m));
  });
  QObject::connect(w.live(), &LiveSource::failed, [](const QString& m) {
    std::fprintf(stderr, "fslab-soak-live: live source: %s\n", qPrintable(m));
  });
  w.sessions()->openSession(session);
  if (!QTest::qWaitFor([&] { return w.live()->running(); }, 60000)) return fail("the live source did not open");
  if (!w.startRecording(record_dir)) return fail("the recording did not start");
  QElapsedTimer clock;
  clock.start();
  long next_report = 0;
  const auto done = [&] {
    const fslab::ui::LiveStats st = w.live()->stats();
    if (st.pairs >= next_report) {
      std::fprintf(stderr, "pairs %ld shown %ld recorded %ld floor_runs %d\n", st.pairs, st.shown, st.recorded,
                   w.floor()->completedRuns());
      next_report = (st.pairs / 100 + 1) * 100;
    }
    return st.pairs >= pairs || !w.live()->running();
  };
  // A live session runs for minutes: no limit but the source's own end.
  while (!done()) QTest::qWait(20);
  if (!w.live()->running()) return fail("the live source ended early");
  const double seconds = clock.elapsed() / 1000.0;

  QSignalSpy finished(w.live(), &LiveSource::recordingFinished);
  w.stopRecording();
  if (!finished.wait(120000)) return fail("the recording did not finish");
  const long recorded = finished.at(0).at(1).toLongLong(), dropped = finished.at(0).at(2).toLongLong();
  const QString error = finished.at(0).at(3).toString();
  const fslab::ui::LiveStats st = w.live()->stats();
  w.stopLiveSource();
  if (!QTest::qWaitFor([&] { return !w.busy(); }, 120000)) return fail("the floor computation did not settle");
  fslab::waitForBackgroundJobs(std::chrono::seconds(20));

  const fslab::Recording rec = fslab::readRecording(record_dir.toStdString());
  std::fprintf(stderr,
               "fslab-soak-live: %ld pairs in %.1f s, %ld shown, %ld skipped for display, %ld dropped by the "
               "source; recorded %ld (%ld dropped by the writer), %zu rows; floor: %d runs, %d requests "
               "replaced by newer ones\n",
               st.pairs, seconds, st.shown, st.skipped, st.dropped, recorded, dropped, rec.frames.size(),
               w.floor()->completedRuns(), w.floor()->droppedRequests());
  if (!error.isEmpty()) return fail("recording error: " + error.toStdString());
  if (long(rec.frames.size()) != recorded) return fail("frames.csv does not hold every recorded pair");
  // Pairs the writer could not take (disk or CPU behind) are counted, not failures; the
  // pairs before the writer opened (the first few) are not recorded.
  if (recorded + dropped < pairs * 9 / 10) return fail("pairs were neither recorded nor counted as dropped");
  if (w.floor()->completedRuns() < 10 || !w.floor()->latest()) return fail("the floor heights were not computed");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::fprintf(stderr, "pid %d\n", static_cast<int>(getpid()));  // under xvfb-run: the process to watch
  QString session, record_dir;
  long pairs = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--session") session = argv[i + 1];
    else if (key == "--record") record_dir = argv[i + 1];
    else if (key == "--pairs") pairs = std::atol(argv[i + 1]);
    else {
      pairs = 0;  // an unknown option: the usage
      break;
    }
  }
  if (session.isEmpty() || record_dir.isEmpty() || pairs <= 0) {
    std::fprintf(stderr, "usage: fslab-soak-live --session FILE --record DIR --pairs N\n");
    return 2;
  }
  // The saved window layout is neither read nor changed.
  QTemporaryDir config;
  qputenv("XDG_CONFIG_HOME", config.path().toLocal8Bit());
  fslab::ui::prepareApplication();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("fslab-soak");
  QApplication::setApplicationName("fslab-soak");
  return run(session, record_dir, pairs);
}
