// Sessions and sources in the real window: a demo session with moved target area and a
// corrected pick is saved and reopened in a fresh window with everything equal (the
// heights too); a corrupt or wrong-format session file gives a message naming it and
// leaves the window as it was; dropped files (two images and a rig) open as a pair,
// an image of the wrong size is refused; a recording opens with its own rig and steps
// through frames; a recording replayed as a live source feeds the floor heights.
#include <algorithm>
#include <cmath>
#include <fstream>

#include <QApplication>
#include <QDropEvent>
#include <QMimeData>
#include <QSignalSpy>
#include <QLabel>
#include <QSpinBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QUrl>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/support/mixed_recording.h"
#include "tests/ui/gui_window.h"
#include "core/calib/interop.h"
#include "core/io/euroc.h"
#include "core/io/floor_params.h"
#include "core/io/json_reader.h"
#include "core/io/mixed_frame.h"
#include "core/io/recording.h"
#include "core/io/rig.h"
#include "core/session/session.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "ui/floor/floor_controller.h"
#include "ui/floor/floor_params_panel.h"
#include "ui/common/job_controller.h"
#include "ui/pose/landmark_panel.h"
#include "ui/capture/live_source.h"
#include "ui/objects/objects_controller.h"
#include "ui/main_window.h"
#include "core/tasks/workspace.h"
#include "ui/calibration/calibration_page.h"
#include "ui/session/session_manager.h"

namespace fslab::ui {
namespace {

namespace fs = std::filesystem;
using testing::kTimeoutMs;
using testing::newWindow;
using testing::settle;

// Opens `paths` as a drop on the window.
void drop(MainWindow* w, const QStringList& paths) {
  auto* mime = new QMimeData;
  QList<QUrl> urls;
  for (const QString& p : paths) urls << QUrl::fromLocalFile(p);
  mime->setUrls(urls);
  const QPoint at(w->width() / 2, w->height() / 2);
  QDragEnterEvent enter(at, Qt::CopyAction, mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(w, &enter);
  ASSERT_TRUE(enter.isAccepted());
  QDropEvent event(at, Qt::CopyAction, mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(w, &event);
  delete mime;
}

class SessionGuiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir = new QTemporaryDir;
    const Scene scene = builtinScene("floor");
    const RenderedScene rendered = renderScene(scene, nullptr);
    scene_dir = fs::path(dir->path().toStdString()) / "scene";
    writeRenderedScene(scene_dir, scene, rendered);
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  static QString path(const fs::path& p) { return QString::fromStdString(p.string()); }
  static QTemporaryDir* dir;
  static fs::path scene_dir;
};
QTemporaryDir* SessionGuiTest::dir = nullptr;
fs::path SessionGuiTest::scene_dir;

TEST_F(SessionGuiTest, SavedSessionReopensWithEverythingEqual) {
  auto a = newWindow();
  QSignalSpy loaded(a.get(), &MainWindow::workspaceChanged);
  a->openDemoScene();
  ASSERT_TRUE(loaded.wait(kTimeoutMs));
  settle(a.get());
  // The user moves the target area, changes a parameter and corrects one pick.
  FloorParams params = a->floorParamsPanel()->params();
  params.target_area.center.x() = -0.3;
  params.target_area.direction_deg = 10.0;
  params.patch_size = 25;
  a->applyFloorParams(params);
  a->landmarkPanel()->setObservation("left", "L3", Eigen::Vector2d(700.25, 900.5));
  const auto before = settle(a.get());
  ASSERT_TRUE(before);
  ASSERT_EQ(before->params.patch_size, 25);

  const QString file = QDir(dir->path()).filePath("demo.fslab.json");
  ASSERT_TRUE(a->sessions()->saveSession(file));
  EXPECT_EQ(a->sessions()->recentSessions().value(0), QFileInfo(file).absoluteFilePath());
  const Session saved = readSession(file.toStdString());
  EXPECT_EQ(saved.source.kind, SessionSource::Kind::kBuiltin);
  ASSERT_TRUE(saved.floor.has_value());
  EXPECT_EQ(saved.floor->target_area.center.x(), -0.3);
  EXPECT_EQ(saved.observations.cameras.at("left").at("L3"), Eigen::Vector2d(700.25, 900.5));

  auto b = newWindow();
  QSignalSpy reopened(b.get(), &MainWindow::workspaceChanged);
  b->sessions()->openSession(file);
  ASSERT_TRUE(reopened.wait(kTimeoutMs));
  const auto after = settle(b.get());
  ASSERT_TRUE(after);
  EXPECT_EQ(floorParamsToJson(after->params), floorParamsToJson(before->params));
  // Poses and models equal; the rendered masks come back rendered again.
  auto withoutMaskPaths = [](Rig rig) {
    for (RigCamera& cam : rig.cameras) cam.mask_path.clear();
    return rigToJson(rig);
  };
  EXPECT_EQ(withoutMaskPaths(b->workspace().rig), withoutMaskPaths(a->workspace().rig));
  ASSERT_FALSE(b->workspace().rig.left().mask.empty());
  EXPECT_EQ(cv::countNonZero(b->workspace().rig.left().mask != a->workspace().rig.left().mask), 0);
  EXPECT_EQ(landmarksToJson(b->workspace().landmarks), landmarksToJson(a->workspace().landmarks));
  EXPECT_EQ(observationsToJson(b->workspace().observations), observationsToJson(a->workspace().observations));
  EXPECT_EQ(b->landmarkPanel()->observations().at("left").at("L3"), Eigen::Vector2d(700.25, 900.5));
  // The same images, rig and parameters measure the same heights.
  ASSERT_EQ(after->result.samples.size(), before->result.samples.size());
  for (size_t i = 0; i < after->result.samples.size(); i += 7) {
    EXPECT_EQ(after->result.samples[i].point, before->result.samples[i].point);
  }
  EXPECT_EQ(b->sessions()->currentPath(), QFileInfo(file).absoluteFilePath());
}

TEST_F(SessionGuiTest, CorruptSessionGivesAMessageAndKeepsTheWindow) {
  auto w = newWindow();
  drop(w.get(), {path(scene_dir / "left.png"), path(scene_dir / "right.png"), path(scene_dir / "rig.json")});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  settle(w.get());
  const std::string title = w->workspace().title;

  QSignalSpy errors(w->sessions(), &SessionManager::error);
  const QString truncated = QDir(dir->path()).filePath("truncated.fslab.json");
  std::ofstream(truncated.toStdString()) << R"({"format": "fslab.session.v1", "source": {"kind": "buil)";
  w->sessions()->openSession(truncated);
  ASSERT_EQ(errors.count(), 1);
  EXPECT_TRUE(errors[0][0].toString().contains("truncated.fslab.json"));
  EXPECT_TRUE(errors[0][0].toString().contains("not valid JSON"));

  const QString png = QDir(dir->path()).filePath("image.fslab.json");
  fs::copy_file(scene_dir / "left.png", png.toStdString());
  w->sessions()->openSession(png);
  ASSERT_EQ(errors.count(), 2);
  EXPECT_TRUE(errors[1][0].toString().contains("image.fslab.json"));

  const QString rig_as_session = path(scene_dir / "rig.json");
  w->sessions()->openSession(rig_as_session);
  ASSERT_EQ(errors.count(), 3);
  EXPECT_TRUE(errors[2][0].toString().contains("format: expected 'fslab.session.v1'"));

  // A session whose images are gone: the load job fails with the missing file's name.
  Session s;
  s.source.kind = SessionSource::Kind::kImages;
  s.source.left = scene_dir / "gone-left.png";
  s.source.right = scene_dir / "right.png";
  s.rig = readRig(scene_dir / "rig.json");
  resolveMaskPaths(*s.rig, scene_dir);
  const QString gone = QDir(dir->path()).filePath("gone.fslab.json");
  writeSession(gone.toStdString(), s);
  QSignalSpy failed(w->jobs(), &JobController::failed);
  w->sessions()->openSession(gone);
  ASSERT_TRUE(failed.wait(kTimeoutMs));
  EXPECT_TRUE(failed[0][1].toString().contains("gone-left.png"));

  EXPECT_EQ(w->workspace().title, title);
  EXPECT_FALSE(w->workspace().left.empty());
  EXPECT_EQ(w->workspace().source.kind, SessionSource::Kind::kImages);
}

TEST_F(SessionGuiTest, DroppedFilesOpenAPairAndWrongSizesAreRefused) {
  auto w = newWindow();
  // Dropped in the "wrong" order: the one named right is the right image.
  drop(w.get(), {path(scene_dir / "right.png"), path(scene_dir / "rig.json"), path(scene_dir / "left.png")});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  EXPECT_EQ(w->workspace().source.kind, SessionSource::Kind::kImages);
  EXPECT_EQ(w->workspace().source.left.filename(), "left.png");
  const cv::Mat left = cv::imread((scene_dir / "left.png").string(), cv::IMREAD_GRAYSCALE);
  EXPECT_EQ(cv::norm(w->workspace().left, left, cv::NORM_INF), 0.0);

  // Landmarks dropped alone replace the landmarks.
  drop(w.get(), {path(scene_dir / "landmarks.json")});
  EXPECT_EQ(w->workspace().landmarks.landmarks.size(), readLandmarks(scene_dir / "landmarks.json").landmarks.size());

  // A half-size image with this rig: the message names the file and both sizes.
  cv::Mat small;
  cv::resize(left, small, cv::Size(), 0.5, 0.5);
  const fs::path small_path = fs::path(dir->path().toStdString()) / "small-left.png";
  cv::imwrite(small_path.string(), small);
  QSignalSpy failed(w->jobs(), &JobController::failed);
  drop(w.get(), {path(small_path), path(scene_dir / "right.png")});
  ASSERT_TRUE(failed.wait(kTimeoutMs));
  EXPECT_TRUE(failed[0][1].toString().contains("small-left.png is 768x768 px"));
  EXPECT_EQ(w->workspace().source.left.filename(), "left.png");

  QSignalSpy errors(w->sessions(), &SessionManager::error);
  const fs::path text = fs::path(dir->path().toStdString()) / "notes.txt";
  std::ofstream(text) << "hello";
  drop(w.get(), {path(text)});
  ASSERT_EQ(errors.count(), 1);
  EXPECT_TRUE(errors[0][0].toString().contains("notes.txt"));
}

// Other tools' calibration files open as the rig (core/calib/interop.h): the ROS fisheye
// calibrator's pair, with its plumb_bob warning in the status bar, and a Kalibr camchain.
TEST_F(SessionGuiTest, CalibrationFilesOfOtherToolsOpenAsTheRig) {
  auto w = newWindow();
  const fs::path ros = fs::path(FSLAB_TEST_DATA_DIR) / "calib" / "ros_image_pipeline_pr439_fisheye_stereo";
  drop(w.get(), {path(ros / "left.yaml"), path(ros / "right.yaml")});
  ASSERT_EQ(w->workspace().rig.cameras.size(), 2u);
  EXPECT_EQ(w->workspace().rig.right().model.type, ModelType::kKannalaBrandt);
  EXPECT_EQ(w->workspace().rig.right().model.fx, 290.519306);
  EXPECT_NEAR(w->workspace().rig.right().pose->position.norm(), 11.405056 / 97.442957, 1e-15);
  const QString status = w->statusBar()->currentMessage();
  EXPECT_TRUE(status.contains("ros_plumb_bob_fisheye")) << status.toStdString();
  EXPECT_TRUE(status.contains("right.yaml")) << status.toStdString();
  drop(w.get(), {path(fs::path(FSLAB_TEST_DATA_DIR) / "kalibr" / "camchain-imucam-pinhole-equidistant.yaml")});
  EXPECT_EQ(w->workspace().rig.left().model.type, ModelType::kKannalaBrandt);
  EXPECT_NE(w->workspace().rig.right().model.fx, 290.519306);
  // A text file that is no OCamCalib calibration stays an unknown file.
  EXPECT_EQ(SessionManager::classify(path(fs::path(FSLAB_TEST_DATA_DIR) / "kalibr" / "PROVENANCE.md")),
            SessionManager::FileKind::kUnknown);
  EXPECT_EQ(SessionManager::classify(path(ros / "ost.txt")), SessionManager::FileKind::kUnknown);
  EXPECT_EQ(SessionManager::classify(path(ros / "left.yaml")), SessionManager::FileKind::kRig);
  // COLMAP's cameras.txt, a basalt calibration and ORB-SLAM3 settings are rigs too.
  const fs::path dir = fs::path(FSLAB_BINARY_DIR) / "tmp" / "session_gui_test_calib";
  fs::create_directories(dir);
  const Rig rig = w->workspace().rig;
  for (auto [name, format] : {std::pair{"cameras.txt", CalibFileFormat::kColmap},
                              {"calib.json", CalibFileFormat::kBasalt}, {"orb.yaml", CalibFileFormat::kOrbSlam3}}) {
    writeCalibrationFile(dir / name, rig, format);
    EXPECT_EQ(SessionManager::classify(path(dir / name)), SessionManager::FileKind::kRig) << name;
  }
  drop(w.get(), {path(dir / "calib.json")});
  EXPECT_EQ(w->workspace().rig.right().model.fx, rig.right().model.fx);
}

// The median |measured - true| height of a result's matched samples (m); infinite with
// fewer than 100 of them.
double medianHeightError(const FloorResult& r, const Scene& scene) {
  std::vector<double> errors;
  for (const FloorSample& s : r.samples) {
    if (s.valid) errors.push_back(std::abs(s.point.y() - scene.heightAt(s.point.x(), s.point.z())));
  }
  if (errors.size() < 100) return INFINITY;
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  return errors[errors.size() / 2];
}

// A stereo recording of three frames: the scene's pair, flipped, and the pair again.
fs::path writeRecording(const fs::path& scene_dir, const fs::path& dir) {
  fs::create_directories(dir / "left");
  fs::create_directories(dir / "right");
  const cv::Mat l = cv::imread((scene_dir / "left.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat r = cv::imread((scene_dir / "right.png").string(), cv::IMREAD_GRAYSCALE);
  std::ofstream csv(dir / "frames.csv");
  csv << "index,t_left_ns,t_right_ns,left,right\n";
  for (int i = 0; i < 3; ++i) {
    cv::Mat li = l, ri = r;
    if (i == 1) {  // into new images: l and r stay the pair for frame 2
      li = cv::Mat();
      ri = cv::Mat();
      cv::flip(l, li, 1);
      cv::flip(r, ri, 1);
    }
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    cv::imwrite((dir / "left" / name).string(), li);
    cv::imwrite((dir / "right" / name).string(), ri);
    const long t = 1'700'000'000'000'000'000L + i * 100'000'000L;
    csv << i << "," << t << "," << t << ",left/" << name << ",right/" << name << "\n";
  }
  nlohmann::json session{{"source", "synthetic:floor"}, {"timestamps", "synthetic"},
                         {"rig", parseJsonFile(scene_dir / "rig.json")}};
  // The rig's mask paths are relative to the scene folder: copy the masks along.
  for (const auto& e : fs::directory_iterator(scene_dir)) {
    if (e.path().filename().string().find("mask") != std::string::npos) fs::copy_file(e.path(), dir / e.path().filename());
  }
  std::ofstream(dir / "session.json") << session.dump(2);
  return dir;
}

TEST_F(SessionGuiTest, RecordingOpensWithItsRigAndStepsThroughFrames) {
  const fs::path rec = writeRecording(scene_dir, fs::path(dir->path().toStdString()) / "rec");
  auto w = newWindow();
  drop(w.get(), {path(rec)});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  EXPECT_EQ(w->workspace().source.kind, SessionSource::Kind::kRecording);
  EXPECT_EQ(w->workspace().recording_frames, 3);
  ASSERT_EQ(w->workspace().rig.cameras.size(), 2u);
  QSpinBox* frame = nullptr;
  for (QSpinBox* s : w->findChildren<QSpinBox*>()) {
    if (s->maximum() == 2 && s->toolTip().contains("frame")) frame = s;
  }
  ASSERT_NE(frame, nullptr);
  const cv::Mat first = w->workspace().left.clone();
  frame->setValue(1);
  cv::Mat flipped;
  cv::flip(first, flipped, 1);
  EXPECT_EQ(cv::norm(w->workspace().left, flipped, cv::NORM_INF), 0.0);
  EXPECT_EQ(w->workspace().source.frame, 1);

  // The session remembers the frame.
  const QString file = QDir(dir->path()).filePath("rec.fslab.json");
  ASSERT_TRUE(w->sessions()->saveSession(file));
  EXPECT_EQ(readSession(file.toStdString()).source.frame, 1);
  EXPECT_EQ(parseJsonFile(file.toStdString())["source"]["path"], "rec");
}

// A EuRoC folder (Kalibr's, basalt's layout, here the recording above converted) opens as a
// recording with the window's rig, its frames and times as the recording's.
TEST_F(SessionGuiTest, EurocFolderOpensAsARecordingWithTheWindowsRig) {
  const fs::path root = fs::path(dir->path().toStdString());
  const Recording rec = readRecording(writeRecording(scene_dir, root / "rec-for-euroc"));
  fs::create_directories(root / "euroc");
  writeEuroc(rec, std::nullopt, root / "euroc");
  EXPECT_EQ(SessionManager::classify(path(root / "euroc")), SessionManager::FileKind::kRecording);
  auto w = newWindow();
  drop(w.get(), {path(scene_dir / "rig.json")});
  ASSERT_EQ(w->workspace().rig.cameras.size(), 2u);
  drop(w.get(), {path(root / "euroc")});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->workspace().source.kind == SessionSource::Kind::kRecording; },
                              kTimeoutMs));
  EXPECT_EQ(w->workspace().recording_frames, 3);
  EXPECT_EQ(cv::norm(w->workspace().left, cv::imread(rec.frames[0].left.string(), cv::IMREAD_GRAYSCALE),
                     cv::NORM_INF),
            0.0);
}

// A recording that says something of itself (here a clock set back between frames 1 and
// 2, and a right camera lost for good) shows it in amber on the recording's bar, as
// `fslab-cli floor --recording` prints it.
TEST_F(SessionGuiTest, RecordingShowsItsOwnWarnings) {
  const fs::path rec = writeRecording(scene_dir, fs::path(dir->path().toStdString()) / "stepped-rec");
  {
    std::ofstream csv(rec / "frames.csv");
    csv << "index,t_left_ns,t_right_ns,left,right\n";
    const long t[] = {2'000'000'000L, 2'100'000'000L, 1'000'000'000L};
    for (int i = 0; i < 3; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", i);
      csv << i << "," << t[i] << "," << t[i] << ",left/" << name << ",right/" << name << "\n";
    }
    nlohmann::json session = parseJsonFile(rec / "session.json");
    session["capture_stats"] = {
        {"outcome", "camera_lost"},
        {"gaps", {{{"camera", "right"}, {"lost_at", "2026-12-18T12:00:02.150Z"}, {"lost_after_s", 0.15},
                   {"pairs_before", 3}}}}};
    std::ofstream(rec / "session.json") << session.dump(2);
  }
  const std::vector<Warning> expected = recordingWarnings(readRecording(rec));
  ASSERT_EQ(expected.size(), 3u);  // camera_lost; clock_step in t_left_ns and in t_right_ns

  auto w = newWindow();
  drop(w.get(), {path(rec)});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  ASSERT_EQ(w->workspace().source_warnings.size(), expected.size());
  auto* label = w->findChild<QLabel*>("recordingWarnings");
  ASSERT_NE(label, nullptr);
  // A toolbar lays its widgets out (and shows them) on its next event.
  EXPECT_TRUE(QTest::qWaitFor([&]() { return label->isVisible(); }, 5000));
  for (const Warning& e : expected) {
    EXPECT_TRUE(label->text().contains(QString::fromStdString(e.code))) << label->text().toStdString();
    EXPECT_TRUE(label->toolTip().contains(QString::fromStdString(e.message))) << e.message;
  }

  // A clean recording hides it again.
  const fs::path clean = writeRecording(scene_dir, fs::path(dir->path().toStdString()) / "clean-rec");
  drop(w.get(), {path(clean)});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->workspace().source.recording.filename() == "clean-rec"; }, kTimeoutMs));
  EXPECT_TRUE(w->workspace().source_warnings.empty());
  EXPECT_TRUE(QTest::qWaitFor([&]() { return !label->isVisible(); }, 5000));
}

TEST_F(SessionGuiTest, LiveSourceFeedsTheFloorHeights) {
  const fs::path rec = writeRecording(scene_dir, fs::path(dir->path().toStdString()) / "live-rec");
  auto w = newWindow();
  drop(w.get(), {path(scene_dir / "left.png"), path(scene_dir / "right.png"), path(scene_dir / "rig.json")});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  FloorParams params = w->floorParamsPanel()->params();
  params.target_area = sceneTargetArea(builtinScene("floor"));
  w->applyFloorParams(params);
  settle(w.get());
  const int runs = w->floor()->completedRuns();

  QSignalSpy frames(w->live(), &LiveSource::frameReady);
  QSignalSpy ended(w->live(), &LiveSource::ended);
  w->openLiveSource(QString("recording:%1").arg(path(rec)));
  ASSERT_TRUE(ended.wait(kTimeoutMs));
  EXPECT_GE(frames.count(), 1);
  const auto c = settle(w.get());
  EXPECT_GT(w->floor()->completedRuns(), runs);
  // The last frame is the scene's pair again: its heights are the scene's.
  ASSERT_TRUE(c);
  EXPECT_GT(c->result.valid_fraction, 0.7);
  EXPECT_LT(medianHeightError(c->result, builtinScene("floor")), 0.002);
  const LiveStats st = w->live()->stats();
  EXPECT_EQ(st.pairs, 3);
  EXPECT_EQ(st.shown + st.skipped, st.pairs);
  EXPECT_EQ(w->workspace().source.kind, SessionSource::Kind::kLive);
}

// A recording of one camera's mixed frames (left camera in the odd rows: recorded with
// --swap-fields), two frames of the scene's pair, with the rig in session.json.
fs::path writeMixedRecording(const fs::path& scene_dir, const fs::path& dir) {
  const fs::path stereo = writeRecording(scene_dir, dir.string() + "-stereo");
  for (const auto& e : fs::directory_iterator(stereo)) {
    if (e.is_regular_file() && e.path().filename().string().find("mask") != std::string::npos) {
      fs::create_directories(dir);
      fs::copy_file(e.path(), dir / e.path().filename());
    }
  }
  return fslab::testing::writeMixedRecording(dir, cv::imread((scene_dir / "left.png").string(), cv::IMREAD_GRAYSCALE),
                                             cv::imread((scene_dir / "right.png").string(), cv::IMREAD_GRAYSCALE),
                                             /*swap_fields=*/true, 2, parseJsonFile(stereo / "session.json"));
}

// Yamaguchi's one-channel capture in the app: a mixed recording opens as two fields shown
// at full size, and the floor heights come from the fields (true heights of the scene).
TEST_F(SessionGuiTest, MixedRecordingShowsBothViewsAndMeasuresTheFloor) {
  const fs::path rec = writeMixedRecording(scene_dir, fs::path(dir->path().toStdString()) / "mixed-rec");
  auto w = newWindow();
  drop(w.get(), {path(rec)});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  const Workspace& ws = w->workspace();
  ASSERT_TRUE(ws.fields);
  EXPECT_TRUE(ws.swap_fields);
  ASSERT_EQ(ws.rig.cameras.size(), 2u);
  EXPECT_EQ(ws.left.rows, ws.rig.left().height / 2);
  // The view is the full frame: the left camera's own rows come back where they were.
  const cv::Mat l = cv::imread((scene_dir / "left.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat view = fullFrameView(ws, true);
  ASSERT_EQ(view.size(), l.size());
  for (int v = 1; v < l.rows; v += 2) ASSERT_EQ(cv::norm(view.row(v), l.row(v), cv::NORM_INF), 0.0) << v;

  const Scene scene = builtinScene("floor");
  FloorParams params = w->floorParamsPanel()->params();
  params.target_area = sceneTargetArea(scene);
  w->applyFloorParams(params);
  const auto c = settle(w.get());
  ASSERT_TRUE(c);
  EXPECT_GT(c->result.valid_fraction, 0.5);
  EXPECT_LT(medianHeightError(c->result, scene), 0.003);

  // Replayed as a live source: the frames arrive as fields and are measured.
  const int runs = w->floor()->completedRuns();
  QSignalSpy frames(w->live(), &LiveSource::frameReady);
  QSignalSpy ended(w->live(), &LiveSource::ended);
  QSignalSpy failed(w->live(), &LiveSource::failed);
  w->openLiveSource(QString("recording:%1").arg(path(rec)));
  ASSERT_TRUE(ended.wait(kTimeoutMs));
  ASSERT_GE(frames.count(), 1);
  EXPECT_TRUE(frames[0][3].toBool());  // fields
  EXPECT_TRUE(frames[0][4].toBool());  // swapped, as recorded
  EXPECT_EQ(failed.count(), 0);
  settle(w.get());
  EXPECT_GT(w->floor()->completedRuns(), runs);
  EXPECT_TRUE(w->workspace().fields);
}

// Pose → Track the pose on every frame: the live frames' landmarks pull a rig whose
// poses are 3 cm off back to the scene's true poses, across a frame without landmarks (as `fslab-cli floor --recording`
// with landmarks does), and the heights are measured with them.
TEST_F(SessionGuiTest, LiveFramesTrackThePoseFromLandmarks) {
  // The pair, the pair flipped (no landmark is found: the last poses are kept), the pair.
  const fs::path rec = writeRecording(scene_dir, fs::path(dir->path().toStdString()) / "track-rec");
  const Rig truth = readRig(scene_dir / "rig.json");
  Rig off = truth;
  for (RigCamera& cam : off.cameras) cam.pose->position += Eigen::Vector3d(0.02, -0.015, 0.02);
  const fs::path off_rig = fs::path(dir->path().toStdString()) / "rig-off.json";
  writeRig(off_rig, off);
  for (const auto& e : fs::directory_iterator(scene_dir)) {  // the masks the rig names
    if (e.path().filename().string().find("mask") != std::string::npos)
      fs::copy_file(e.path(), off_rig.parent_path() / e.path().filename(), fs::copy_options::overwrite_existing);
  }

  auto w = newWindow();
  drop(w.get(), {path(scene_dir / "left.png"), path(scene_dir / "right.png"), path(off_rig)});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  drop(w.get(), {path(scene_dir / "landmarks.json")});
  ASSERT_FALSE(w->workspace().landmarks.landmarks.empty());
  FloorParams params = w->floorParamsPanel()->params();
  params.target_area = sceneTargetArea(builtinScene("floor"));
  w->applyFloorParams(params);
  settle(w.get());
  w->setPoseTracking(true);
  ASSERT_TRUE(w->floor()->tracking());

  QSignalSpy ended(w->live(), &LiveSource::ended);
  w->openLiveSource(QString("recording:%1").arg(path(rec)));
  ASSERT_TRUE(ended.wait(kTimeoutMs));
  const auto c = settle(w.get());
  ASSERT_TRUE(c && c->tracked_rig);
  EXPECT_TRUE(c->pose_error.empty()) << c->pose_error;
  EXPECT_LT(c->pose_rms_px, 1.0);
  for (const char* name : {"left", "right"}) {
    const double err = (w->workspace().rig.find(name)->pose->position - truth.find(name)->pose->position).norm();
    EXPECT_LT(err, 0.003) << name << " camera is " << err * 1000 << " mm from its true position";
  }
  EXPECT_TRUE(w->floorStatus().contains("pose tracked")) << w->floorStatus().toStdString();

  // Off again: the poses stay where tracking left them, and nothing more is refined.
  w->setPoseTracking(false);
  EXPECT_FALSE(w->floor()->tracking());
}

// The window's latest objects: each true object found (within 0.5 m) at its true height
// within height_tol, and nothing else.
void expectTrueObjects(MainWindow* w, const std::vector<ObjectTruth>& truths, double height_tol) {
  const auto c = w->objects()->latest();
  ASSERT_TRUE(c) << "no objects result";
  ASSERT_EQ(c->result.objects.size(), truths.size()) << "every object found and nothing else";
  for (const ObjectModel& o : c->result.objects) {
    const ObjectTruth* best = nullptr;
    for (const ObjectTruth& t : truths)
      if (!best || std::hypot(o.x - t.x, o.z - t.z) < std::hypot(o.x - best->x, o.z - best->z)) best = &t;
    ASSERT_LT(std::hypot(o.x - best->x, o.z - best->z), 0.5) << "object " << o.id << " is no true object";
    EXPECT_NEAR(o.height, best->height, height_tol) << best->label;
  }
}

// Objects on the user's own images (Objects menu), as `fslab-cli objects` does: the road
// scene's empty frame opened and added to the background, then the scene with its
// objects opened and measured: every true object found at its true height (+-5 cm, the
// core test's bound), nothing else.
TEST_F(SessionGuiTest, ObjectsAreMeasuredOnOpenedImagesAgainstTheirBackground) {
  const ObjectsDemo demo = renderObjectsDemo();
  const fs::path d = fs::path(dir->path().toStdString()) / "road";
  fs::create_directories(d);
  writeRig(d / "rig.json", demo.input.rig);
  ASSERT_TRUE(cv::imwrite((d / "bg-left.png").string(), demo.input.background.at(0).left));
  ASSERT_TRUE(cv::imwrite((d / "bg-right.png").string(), demo.input.background.at(0).right));
  ASSERT_TRUE(cv::imwrite((d / "left.png").string(), demo.input.frame.left));
  ASSERT_TRUE(cv::imwrite((d / "right.png").string(), demo.input.frame.right));

  auto w = newWindow();
  EXPECT_FALSE(w->measureObjects());  // nothing shown yet
  drop(w.get(), {path(d / "bg-left.png"), path(d / "bg-right.png"), path(d / "rig.json")});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  EXPECT_FALSE(w->measureObjects());  // no background yet: a message, no computation
  EXPECT_FALSE(w->objects()->hasInput());
  EXPECT_EQ(w->addObjectsBackground(), 1);
  drop(w.get(), {path(d / "left.png"), path(d / "right.png")});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->workspace().title.rfind("left.png", 0) == 0; },
                              kTimeoutMs));
  EXPECT_EQ(w->objectsBackgroundFrames(), 1);  // kept across the opened images
  ASSERT_TRUE(w->measureObjects());
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->objects()->busy() && !w->objects()->hasPending(); }, kTimeoutMs));
  expectTrueObjects(w.get(), demo.truths, 0.05);
  w->clearObjectsBackground();
  EXPECT_EQ(w->objectsBackgroundFrames(), 0);
}

// Objects from one camera's mixed frames (Yamaguchi's one-channel capture): a mixed
// recording of the empty road becomes the background, a mixed recording of the road with
// its objects is measured from its fields — every true object found, at its true height
// within the core test's bound for mixed frames (8 cm).
TEST_F(SessionGuiTest, ObjectsAreMeasuredFromMixedRecordings) {
  const ObjectsDemo demo = renderObjectsDemo();
  const fs::path d = fs::path(dir->path().toStdString()) / "road-mixed";
  fs::create_directories(d);
  writeRig(d / "rig.json", demo.input.rig);
  const nlohmann::json session{{"source", "synthetic:road"}, {"timestamps", "synthetic"},
                               {"rig", parseJsonFile(d / "rig.json")}};
  const fs::path bg = fslab::testing::writeMixedRecording(d / "bg", demo.input.background.at(0).left,
                                                          demo.input.background.at(0).right, true, 1, session);
  const fs::path scene = fslab::testing::writeMixedRecording(d / "scene", demo.input.frame.left,
                                                             demo.input.frame.right, true, 1, session);
  auto w = newWindow();
  drop(w.get(), {path(bg)});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  ASSERT_TRUE(w->workspace().fields);
  EXPECT_EQ(w->addObjectsBackground(), 1);
  drop(w.get(), {path(scene)});
  ASSERT_TRUE(QTest::qWaitFor(
      [&]() { return w->workspace().source.recording.string().find("road-mixed/scene") != std::string::npos; },
      kTimeoutMs));
  ASSERT_TRUE(w->workspace().fields);
  ASSERT_TRUE(w->measureObjects());
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->objects()->busy() && !w->objects()->hasPending(); }, kTimeoutMs));
  expectTrueObjects(w.get(), demo.truths, 0.08);
}

// Calibration views captured from live frames: each pair shown when the user captures it
// is saved and listed in the calibration page.
TEST_F(SessionGuiTest, LiveFramesAreCapturedAsCalibrationViews) {
  auto empty = newWindow();
  EXPECT_FALSE(empty->captureCalibrationView());

  const fs::path rec = writeRecording(scene_dir, fs::path(dir->path().toStdString()) / "calib-rec");
  auto w = newWindow();
  drop(w.get(), {path(scene_dir / "left.png"), path(scene_dir / "right.png"), path(scene_dir / "rig.json")});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  std::vector<cv::Mat> captured;
  QObject::connect(w->live(), &LiveSource::frameReady, w.get(), [&](const cv::Mat& left, const cv::Mat&, long, bool, bool) {
    ASSERT_TRUE(w->captureCalibrationView());
    captured.push_back(left.clone());
  });
  QSignalSpy ended(w->live(), &LiveSource::ended);
  w->openLiveSource(QString("recording:%1").arg(path(rec)));
  ASSERT_TRUE(ended.wait(kTimeoutMs));
  ASSERT_FALSE(captured.empty());
  const QStringList lefts = w->calibrationPage()->leftImages();
  ASSERT_EQ(lefts.size(), int(captured.size()));
  EXPECT_EQ(w->calibrationPage()->rightImages().size(), lefts.size());
  for (int i = 0; i < lefts.size(); ++i) {
    EXPECT_TRUE(lefts[i].startsWith(w->calibrationCaptureFolder()));
    const cv::Mat saved = cv::imread(lefts[i].toStdString(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(saved.empty());
    EXPECT_EQ(cv::norm(saved, captured[size_t(i)], cv::NORM_INF), 0.0);
  }
  QDir(w->calibrationCaptureFolder()).removeRecursively();
}

// A mixed source's calibration views: each camera's field saved at the full frame's size
// (the size its rig describes), its own rows exactly where the camera took them.
TEST_F(SessionGuiTest, MixedFramesAreCapturedAsFullSizeCalibrationViews) {
  const fs::path rec = writeMixedRecording(scene_dir, fs::path(dir->path().toStdString()) / "calib-mixed");
  auto w = newWindow();
  drop(w.get(), {path(rec)});
  ASSERT_TRUE(QTest::qWaitFor([&]() { return !w->workspace().left.empty(); }, kTimeoutMs));
  ASSERT_TRUE(w->workspace().fields);
  ASSERT_TRUE(w->captureCalibrationView());
  const QStringList lefts = w->calibrationPage()->leftImages(), rights = w->calibrationPage()->rightImages();
  ASSERT_EQ(lefts.size(), 1);
  ASSERT_EQ(rights.size(), 1);
  const cv::Mat l = cv::imread((scene_dir / "left.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat r = cv::imread((scene_dir / "right.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat saved_l = cv::imread(lefts[0].toStdString(), cv::IMREAD_GRAYSCALE);
  const cv::Mat saved_r = cv::imread(rights[0].toStdString(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(saved_l.size(), l.size());
  ASSERT_EQ(saved_r.size(), r.size());
  // Recorded with swapped fields: the left camera's rows are the odd ones.
  for (int v = 1; v < l.rows; v += 2) ASSERT_EQ(cv::norm(saved_l.row(v), l.row(v), cv::NORM_INF), 0.0) << v;
  for (int v = 0; v < r.rows; v += 2) ASSERT_EQ(cv::norm(saved_r.row(v), r.row(v), cv::NORM_INF), 0.0) << v;
  // The rows between are interpolated: close to the camera's own, not a copy of the other's.
  EXPECT_LT(cv::norm(saved_l, l, cv::NORM_L1) / l.total(), 8.0);
  QDir(w->calibrationCaptureFolder()).removeRecursively();
}

}  // namespace
}  // namespace fslab::ui
