// Test helpers shared by the GUI tests: a main window that shows no message boxes and
// leaves the saved layout alone, opened on the demo scene, and waiting for the floor
// computation to settle.
#pragma once

#include <memory>

#include <QSignalSpy>
#include <QTest>
#include <gtest/gtest.h>

#include "core/util/parallel.h"  // FSLAB_TSAN
#include "ui/floor/floor_controller.h"
#include "ui/common/job_controller.h"
#include "ui/main_window.h"

namespace fslab::testing {

// What a GUI test waits for at most. Under ThreadSanitizer everything runs ~10x slower
// (a rendered synthetic frame takes a minute), so the wait grows with it.
#ifdef FSLAB_TSAN
inline constexpr int kTimeoutMs = 1200000;
#else
inline constexpr int kTimeoutMs = 300000;
#endif

// Shown and exposed, at 1600x900 unless told otherwise.
inline std::unique_ptr<ui::MainWindow> newWindow(int width = 1600, int height = 900) {
  auto w = std::make_unique<ui::MainWindow>();
  w->setSaveSettingsOnClose(false);
  w->setInteractive(false);
  w->resize(width, height);
  w->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(w.get()));
  return w;
}

// Waits until no job and no floor computation is running or pending; the latest result.
inline std::shared_ptr<const ui::FloorComputation> settle(ui::MainWindow* w) {
  EXPECT_TRUE(QTest::qWaitFor(
      [w]() { return !w->jobs()->busy() && !w->floor()->busy() && !w->floor()->hasPending(); }, kTimeoutMs));
  return w->floor()->latest();
}

// A window on the built-in "floor" scene with its first heights computed.
inline std::unique_ptr<ui::MainWindow> demoWindow() {
  auto w = newWindow();
  QSignalSpy loaded(w.get(), &ui::MainWindow::workspaceChanged);
  w->openDemoScene();
  EXPECT_TRUE(loaded.wait(kTimeoutMs));
  settle(w.get());
  return w;
}

}  // namespace fslab::testing
