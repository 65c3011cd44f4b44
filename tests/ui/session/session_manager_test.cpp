// Unsaved changes in the real window (SessionManager::modified, the title's "*"): a scene
// just opened is unmodified; each kind of edit a session keeps (floor parameters, the
// target area dragged, landmarks, a pick, the rig, the objects parameters) makes it
// modified and undoing the edit makes it unmodified again; a save or reopening makes it
// unmodified. Closing a modified window asks Save / Discard / Cancel when interactive
// (each button does what it says), and never in the tests' non-interactive mode.
#include <QAbstractButton>
#include <QApplication>
#include <QCloseEvent>
#include <QMessageBox>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTimer>
#include <gtest/gtest.h>

#include "core/session/session.h"
#include "tests/ui/gui_window.h"
#include "ui/floor/floor_params_panel.h"
#include "ui/objects/objects_panel.h"
#include "ui/pose/landmark_panel.h"
#include "ui/session/session_manager.h"
#include "ui/views/target_area_view.h"

namespace fslab::ui {
namespace {

using testing::demoWindow;
using testing::kTimeoutMs;
using testing::settle;

// Clicks `which` on the unsaved-changes box as soon as it is shown; whether it was.
std::shared_ptr<bool> answerUnsavedBox(QMessageBox::StandardButton which) {
  auto asked = std::make_shared<bool>(false);
  auto poll = std::make_shared<std::function<void()>>();
  *poll = [asked, which, poll]() {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (box && box->objectName() == "unsavedChangesBox") {
      *asked = true;
      box->button(which)->click();
      return;
    }
    QTimer::singleShot(20, *poll);
  };
  QTimer::singleShot(0, *poll);
  return asked;
}

TEST(UnsavedChanges, EachEditMarksTheSessionAndUndoingItClearsTheMark) {
  auto w = demoWindow();
  SessionManager* s = w->sessions();
  QSignalSpy changed(s, &SessionManager::modifiedChanged);
  EXPECT_FALSE(s->modified());
  EXPECT_FALSE(w->isWindowModified());
  EXPECT_TRUE(w->windowTitle().contains("[*]")) << w->windowTitle().toStdString();

  // Floor parameters (as a parameters file or the panel would set them), then back.
  const FloorParams original = *w->currentFloorParams();
  FloorParams other = original;
  other.max_height = original.max_height + 0.05;
  w->applyFloorParams(other);
  EXPECT_TRUE(s->modified());
  EXPECT_TRUE(w->isWindowModified());
  w->applyFloorParams(original);
  EXPECT_FALSE(s->modified());
  EXPECT_FALSE(w->isWindowModified());
  EXPECT_EQ(changed.count(), 2);

  // The target area dragged in the top view.
  TargetArea moved = original.target_area;
  moved.center.x() += 0.1;
  emit w->targetAreaView()->targetAreaChanged(moved);
  EXPECT_TRUE(s->modified());
  emit w->targetAreaView()->targetAreaChanged(original.target_area);
  EXPECT_FALSE(s->modified());

  // Landmarks, a pick's observations, the rig.
  const Landmarks landmarks = w->workspace().landmarks;
  ASSERT_FALSE(landmarks.landmarks.empty());
  Landmarks fewer = landmarks;
  fewer.landmarks.erase(fewer.landmarks.begin());
  w->setLandmarks(fewer);
  EXPECT_TRUE(s->modified());
  w->setLandmarks(landmarks);
  EXPECT_FALSE(s->modified());

  const Observations observations = w->workspace().observations;
  Observations picked = observations;
  picked.cameras["left"][landmarks.landmarks.front().id] = Eigen::Vector2d(100.5, 200.25);
  w->setObservations(picked);
  EXPECT_TRUE(s->modified());
  w->setObservations(observations);
  EXPECT_FALSE(s->modified());

  const Rig rig = w->workspace().rig;
  Rig shifted = rig;
  ASSERT_TRUE(shifted.cameras.front().pose);
  shifted.cameras.front().pose->position.y() += 0.01;
  w->applyRig(shifted);
  EXPECT_TRUE(s->modified());
  w->applyRig(rig);
  settle(w.get());
  EXPECT_FALSE(s->modified());

  // The objects parameters (edited in the objects panel).
  ObjectsParams op = w->objectsPanel()->params();
  op.background_cell *= 2;
  emit w->objectsPanel()->paramsChanged(op);
  EXPECT_TRUE(s->modified());
}

TEST(UnsavedChanges, SavingAndReopeningClearTheMark) {
  QTemporaryDir dir;
  const QString path = dir.filePath("a.fslab.json");
  auto w = demoWindow();
  FloorParams p = *w->currentFloorParams();
  p.max_height += 0.05;
  w->applyFloorParams(p);
  ASSERT_TRUE(w->hasUnsavedChanges());
  ASSERT_TRUE(w->sessions()->saveSession(path));
  EXPECT_FALSE(w->hasUnsavedChanges());
  EXPECT_FALSE(w->isWindowModified());
  // Another change, then the saved session opened again: what is shown is what was saved.
  p.max_height += 0.05;
  w->applyFloorParams(p);
  ASSERT_TRUE(w->hasUnsavedChanges());
  QSignalSpy loaded(w.get(), &MainWindow::workspaceChanged);
  w->sessions()->openSession(path);
  ASSERT_TRUE(loaded.wait(kTimeoutMs));
  settle(w.get());
  EXPECT_FALSE(w->hasUnsavedChanges());
  EXPECT_DOUBLE_EQ(w->currentFloorParams()->max_height, p.max_height - 0.05);
}

TEST(UnsavedChanges, ClosingAsksSaveDiscardCancelOnlyWhenInteractive) {
  QTemporaryDir dir;
  const QString path = dir.filePath("b.fslab.json");
  auto w = demoWindow();
  ASSERT_TRUE(w->sessions()->saveSession(path));
  FloorParams p = *w->currentFloorParams();
  p.max_height += 0.05;
  w->applyFloorParams(p);
  ASSERT_TRUE(w->hasUnsavedChanges());

  // Interactive: Cancel keeps the window open and the changes.
  w->setInteractive(true);
  auto asked = answerUnsavedBox(QMessageBox::Cancel);
  EXPECT_FALSE(w->close());
  EXPECT_TRUE(*asked);
  EXPECT_TRUE(w->isVisible());
  EXPECT_TRUE(w->hasUnsavedChanges());
  // Save writes the session it came from, then closes.
  asked = answerUnsavedBox(QMessageBox::Save);
  EXPECT_TRUE(w->close());
  EXPECT_TRUE(*asked);
  EXPECT_FALSE(w->isVisible());
  EXPECT_FALSE(w->hasUnsavedChanges());
  EXPECT_DOUBLE_EQ(readSession(path.toStdString()).floor->max_height, p.max_height);

  // Discard closes and writes nothing.
  w->show();
  p.max_height += 0.05;
  w->applyFloorParams(p);
  asked = answerUnsavedBox(QMessageBox::Discard);
  EXPECT_TRUE(w->close());
  EXPECT_TRUE(*asked);
  EXPECT_DOUBLE_EQ(readSession(path.toStdString()).floor->max_height, p.max_height - 0.05);

  // Not interactive (tests, --screenshot): closes without asking.
  w->show();
  w->setInteractive(false);
  ASSERT_TRUE(w->hasUnsavedChanges());
  asked = answerUnsavedBox(QMessageBox::Cancel);
  EXPECT_TRUE(w->close());
  QTest::qWait(60);
  EXPECT_FALSE(*asked);
}

}  // namespace
}  // namespace fslab::ui
