// The GUI's objects (Yamaguchi's chapter) driven through the real controller and panel: the road demo
// is rendered and measured on worker threads while the event loop keeps running, the
// objects match the truth as the core accuracy test demands (objects_pipeline_test.cpp:
// every object found and nothing else, height within 5 cm), the table shows them, the
// exports are byte-identical to `fslab-cli objects` on the same files, quick edits are
// coalesced latest-wins, and bad parameters or input show a message instead of a crash.
#include <algorithm>
#include <cmath>

#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QProcess>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/rig.h"
#include "core/objects/objects_output.h"
#include "ui/common/job_controller.h"
#include "ui/objects/objects_controller.h"
#include "ui/objects/objects_export.h"
#include "ui/objects/objects_panel.h"

namespace fslab::ui {
namespace {

constexpr int kTimeoutMs = 120000;

QByteArray readAll(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return f.readAll();
}

std::shared_ptr<const ObjectsComputation> settle(ObjectsController* c) {
  EXPECT_TRUE(QTest::qWaitFor([c]() { return !c->busy() && !c->hasPending(); }, kTimeoutMs));
  return c->latest();
}

// The true object nearest to a measured one (within 0.5 m, as the core test), or null.
const ObjectTruth* nearestTruth(const ObjectModel& o, const std::vector<ObjectTruth>& truths) {
  const ObjectTruth* best = nullptr;
  double best_d = 0.5;
  for (const ObjectTruth& t : truths) {
    const double d = std::hypot(o.x - t.x, o.z - t.z);
    if (d < best_d) best_d = d, best = &t;
  }
  return best;
}

class ObjectsGuiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    jobs = new JobController;
    controller = new ObjectsController;
    panel = new ObjectsPanel;
    panel->resize(1400, 640);
    panel->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(panel));
    connectObjects(controller, panel);
    QSignalSpy ready(controller, &ObjectsController::resultReady);
    ASSERT_TRUE(loadObjectsDemo(jobs, controller, panel->params(), [](const ObjectsDemo& demo) {
      truths = demo.truths;
      panel->setTruths(demo.truths);
    }));
    ASSERT_TRUE(QTest::qWaitFor([&ready]() { return ready.size() > 0; }, kTimeoutMs));
    first = settle(controller);
  }
  static void TearDownTestSuite() {
    delete panel;
    delete controller;
    delete jobs;
    first.reset();
  }
  static JobController* jobs;
  static ObjectsController* controller;
  static ObjectsPanel* panel;
  static std::vector<ObjectTruth> truths;
  static std::shared_ptr<const ObjectsComputation> first;
};

JobController* ObjectsGuiTest::jobs = nullptr;
ObjectsController* ObjectsGuiTest::controller = nullptr;
ObjectsPanel* ObjectsGuiTest::panel = nullptr;
std::vector<ObjectTruth> ObjectsGuiTest::truths;
std::shared_ptr<const ObjectsComputation> ObjectsGuiTest::first;

TEST_F(ObjectsGuiTest, TheDemoFindsEveryObjectAtItsTrueHeight) {
  ASSERT_TRUE(first);
  ASSERT_EQ(truths.size(), 6u);
  ASSERT_EQ(first->result.objects.size(), truths.size()) << "every object found and nothing else";
  std::vector<const ObjectTruth*> matched;
  for (const ObjectModel& o : first->result.objects) {
    const ObjectTruth* t = nearestTruth(o, truths);
    ASSERT_TRUE(t) << "object " << o.id << " at (" << o.x << ", " << o.z << ") is no true object";
    EXPECT_EQ(std::count(matched.begin(), matched.end(), t), 0) << t->label << " found twice";
    matched.push_back(t);
    EXPECT_NEAR(o.height, t->height, 0.05) << t->label;  // objects_pipeline_test: +-5 cm
  }
  EXPECT_TRUE(panel->statusText().startsWith("6 objects · rectified ")) << panel->statusText().toStdString();
  EXPECT_TRUE(panel->statusText().contains(", match ")) << panel->statusText().toStdString();
}

TEST_F(ObjectsGuiTest, TheTableHasOneRowPerObjectWithItsNumbers) {
  ASSERT_TRUE(first);
  const QTableWidget* t = panel->table();
  ASSERT_EQ(t->rowCount(), int(first->result.objects.size()));
  auto text = [t](int row, int col) { return t->item(row, col) ? t->item(row, col)->text() : QString(); };
  for (int row = 0; row < t->rowCount(); ++row) {
    const ObjectModel& o = first->result.objects[row];
    EXPECT_EQ(text(row, 0), QString::number(o.id));
    EXPECT_EQ(text(row, 1), QString::number(o.x, 'f', 3));
    EXPECT_EQ(text(row, 2), QString::number(o.z, 'f', 3));
    EXPECT_EQ(text(row, 3), QString::number(o.height, 'f', 3));
    EXPECT_EQ(text(row, 4), QString::number(o.major, 'f', 3));
    EXPECT_EQ(text(row, 5), QString::number(o.minor, 'f', 3));
    EXPECT_EQ(text(row, 6), QString::number(o.angle_deg, 'f', 1));
    EXPECT_EQ(text(row, 7), QString::number(o.points));
    const ObjectTruth* truth = nearestTruth(o, truths);
    ASSERT_TRUE(truth);
    EXPECT_EQ(text(row, 8), QString::number(o.volume, 'f', 3));
    EXPECT_EQ(text(row, 9), QString::fromStdString(truth->label));
    EXPECT_EQ(text(row, 10), QString::number(truth->height, 'f', 3));
    EXPECT_EQ(text(row, 11), QString::number((o.height - truth->height) * 100.0, 'f', 1));
  }
  // Selecting a row names its object; selecting from outside selects the row.
  QSignalSpy selected(panel, &ObjectsPanel::objectSelected);
  panel->table()->selectRow(2);
  ASSERT_GE(selected.size(), 1);
  EXPECT_EQ(selected.last().at(0).toInt(), first->result.objects[2].id);
  panel->selectObject(first->result.objects[4].id);
  EXPECT_EQ(selected.last().at(0).toInt(), first->result.objects[4].id);
  EXPECT_EQ(panel->table()->currentRow(), 4);
  panel->table()->clearSelection();
  EXPECT_EQ(selected.last().at(0).toInt(), 0);

  // The panel as the user sees it, for a look (saved beside the test binary).
  panel->grab().save(QString(FSLAB_BINARY_DIR) + "/objects_panel.png");
}

TEST_F(ObjectsGuiTest, ExportsEqualTheCliOutputByteForByte) {
  ASSERT_TRUE(first);
  QTemporaryDir dir;
  const std::string d = dir.path().toStdString();
  const ObjectsInput& in = *controller->input();
  writeRig(d + "/rig.json", in.rig);
  // PNG is lossless: the CLI reads the same pixels.
  ASSERT_TRUE(cv::imwrite(d + "/left.png", in.frame.left));
  ASSERT_TRUE(cv::imwrite(d + "/right.png", in.frame.right));
  ASSERT_TRUE(cv::imwrite(d + "/bg_left.png", in.background.at(0).left));
  ASSERT_TRUE(cv::imwrite(d + "/bg_right.png", in.background.at(0).right));
  writeObjectsParams(d + "/objects.json", first->params);
  exportObjects("objects", *first, d + "/gui_objects.csv");
  exportObjects("cloud", *first, d + "/gui_points.ply");

  QProcess cli;
  cli.start(FSLAB_CLI, {"objects", "--rig", dir.filePath("rig.json"), "--left", dir.filePath("left.png"), "--right",
                        dir.filePath("right.png"), "--background-left", dir.filePath("bg_left.png"),
                        "--background-right", dir.filePath("bg_right.png"), "--params", dir.filePath("objects.json"),
                        "--out", dir.filePath("cli_objects.csv"), "--points-out", dir.filePath("cli_points.ply")});
  ASSERT_TRUE(cli.waitForFinished(kTimeoutMs));
  ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
  for (const char* name : {"objects.csv", "points.ply"}) {
    const QByteArray gui = readAll(dir.filePath(QString("gui_") + name));
    ASSERT_FALSE(gui.isEmpty()) << name;
    EXPECT_TRUE(gui == readAll(dir.filePath(QString("cli_") + name))) << name;
  }
  EXPECT_EQ(readAll(dir.filePath("gui_objects.csv")).count('\n'), 1 + int(first->result.objects.size()));
}

TEST_F(ObjectsGuiTest, QuickEditsAreCoalescedAndTheLastOneWins) {
  settle(controller);
  const int runs = controller->completedRuns(), dropped = controller->droppedRequests();
  int ticks = 0;
  QTimer timer;
  QObject::connect(&timer, &QTimer::timeout, [&ticks]() { ++ticks; });
  timer.start(1);
  QSignalSpy ready(controller, &ObjectsController::resultReady);
  QDoubleSpinBox* min_height = panel->doubleField("min_height");
  QSpinBox* min_points = panel->intField("min_points");
  ASSERT_TRUE(min_height && min_points);
  // Four edits in a row: the first runs, the middle two are stale when it is done.
  min_height->setValue(0.30);
  min_height->setValue(0.35);
  min_points->setValue(400);
  min_height->setValue(0.40);
  EXPECT_TRUE(controller->busy());
  const auto last = settle(controller);
  timer.stop();
  EXPECT_GT(ticks, 0);  // the GUI thread kept turning while the worker computed
  EXPECT_EQ(controller->completedRuns(), runs + 2);
  EXPECT_EQ(controller->droppedRequests(), dropped + 2);
  EXPECT_EQ(ready.size(), 2);
  ASSERT_TRUE(last);
  EXPECT_DOUBLE_EQ(last->params.min_height, 0.40);
  EXPECT_EQ(last->params.min_points, 400);
  // The result is the core's for those parameters, and the table shows it.
  const ObjectsInput& in = *controller->input();
  ObjectsPipeline pipeline(in.rig, last->params);
  pipeline.setBackground(in.background);
  EXPECT_EQ(objectsCsv(pipeline.process(in.frame).objects), objectsCsv(last->result.objects));
  EXPECT_EQ(panel->table()->rowCount(), int(last->result.objects.size()));
  // Back to the defaults for the other tests.
  panel->setParams(ObjectsParams{});
  controller->request(panel->params());
  settle(controller);
}

TEST_F(ObjectsGuiTest, ANewFrameReusesTheBackground) {
  const auto before = settle(controller);
  ASSERT_TRUE(before);
  controller->setFrame(controller->input()->frame);
  controller->request(panel->params());
  const auto after = settle(controller);
  ASSERT_TRUE(after);
  EXPECT_NE(after, before);
  EXPECT_EQ(after->background_ms, 0.0);  // maps and background kept
  EXPECT_EQ(objectsCsv(after->result.objects), objectsCsv(before->result.objects));
}

TEST_F(ObjectsGuiTest, InvalidParametersShowAMessageAndComputeNothing) {
  settle(controller);
  const int runs = controller->completedRuns();
  QSpinBox* patch = panel->intField("patch_size");
  ASSERT_TRUE(patch);
  patch->setValue(8);
  EXPECT_TRUE(panel->errorText().contains("patch_size")) << panel->errorText().toStdString();
  EXPECT_TRUE(panel->statusText().contains("patch_size"));
  EXPECT_FALSE(controller->busy());
  panel->doubleField("corr_thresh")->setValue(1.5);  // zncc: a correlation is at most 1
  EXPECT_TRUE(panel->errorText().contains("patch_size")) << panel->errorText().toStdString();
  patch->setValue(9);
  EXPECT_TRUE(panel->errorText().contains("corr_thresh")) << panel->errorText().toStdString();
  QTest::qWait(50);
  EXPECT_FALSE(controller->busy());
  EXPECT_EQ(controller->completedRuns(), runs);
  panel->doubleField("corr_thresh")->setValue(0.6);
  EXPECT_TRUE(panel->errorText().isEmpty());
  settle(controller);
  EXPECT_EQ(controller->completedRuns(), runs + 1);
  EXPECT_TRUE(panel->statusText().startsWith("6 objects")) << panel->statusText().toStdString();
}

TEST_F(ObjectsGuiTest, BadInputOrParametersFromElsewhereFailWithAMessage) {
  // A second controller and panel, so the demo's stay as they are.
  ObjectsController other;
  ObjectsPanel shown;
  connectObjects(&other, &shown);
  ObjectsInput in = *controller->input();
  cv::resize(in.frame.right, in.frame.right, {480, 480});
  other.setInput(in);
  QSignalSpy failed(&other, &ObjectsController::failed);
  other.request(ObjectsParams{});
  settle(&other);
  ASSERT_EQ(failed.size(), 1);
  EXPECT_TRUE(failed.front().at(0).toString().contains("right image is 480x480")) << failed.front().at(0).toString().toStdString();
  EXPECT_EQ(shown.statusText(), failed.front().at(0).toString());
  EXPECT_FALSE(other.latest());
  // Parameters that bypass the panel's check: the pipeline refuses them by key.
  ObjectsParams bad;
  bad.max_disparity = 0;
  other.setInput(*controller->input());
  other.request(bad);
  settle(&other);
  ASSERT_EQ(failed.size(), 2);
  EXPECT_TRUE(failed.back().at(0).toString().contains("max_disparity")) << failed.back().at(0).toString().toStdString();
}

TEST_F(ObjectsGuiTest, CancelStopsTheRunAndDropsThePending) {
  ObjectsController other;
  other.setInput(*controller->input());
  QSignalSpy cancelled(&other, &ObjectsController::cancelled);
  QSignalSpy ready(&other, &ObjectsController::resultReady);
  other.request(ObjectsParams{});
  ObjectsParams p;
  p.min_height = 0.3;
  other.request(p);
  other.cancel();
  EXPECT_FALSE(other.hasPending());
  settle(&other);
  EXPECT_EQ(cancelled.size(), 1);
  EXPECT_EQ(ready.size(), 0);
  EXPECT_FALSE(other.latest());
}

}  // namespace
}  // namespace fslab::ui
