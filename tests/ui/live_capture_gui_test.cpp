// Live capture in the app: the Open live cameras dialog (cameras found, the SOURCE they
// make, the settings `fslab-cli record` takes, bad settings refused by name) and File →
// Record live frames, which writes every pair of the live source — checked frame by frame
// against the source's own images and timestamps — and keeps what it wrote when the source
// ends, when the user stops it, and when it cannot start.
#include <fstream>
#include <random>

#include <QComboBox>
#include <QLabel>
#include <QStatusBar>
#include <QPushButton>
#include <QDialogButtonBox>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/capture/detached_jobs.h"
#include "core/capture/camera_source.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "core/io/rig.h"
#include "core/synth/scene.h"
#include "tests/core/capture/fake_camera.h"
#include "tests/ui/gui_window.h"
#include "ui/capture/live_source.h"
#include "ui/capture/live_source_dialog.h"
#include "ui/main_window.h"
#include "ui/session/session_manager.h"

namespace fslab::ui {
namespace {

namespace fs = std::filesystem;
using testing::kTimeoutMs;
using testing::newWindow;

// The built-in floor scene at one sample per pixel (a third of the default's rendering
// time), for the tests that wait for recorded frames: they check the recording, not the
// picture, and the synthetic source renders its first frames at the renderer's pace.
QString quickFloorSource(const QTemporaryDir& tmp) {
  Scene scene = builtinScene("floor");
  scene.supersample = 1;
  const std::string path = tmp.filePath("floor-supersample-1.json").toStdString();
  std::ofstream(path) << sceneToJson(scene).dump();
  return QString::fromStdString("synthetic:" + path);
}

const std::vector<FoundCamera> kCameras = {
    {FoundCamera::Backend::Aravis, "Aravis-Fake-GV01", "Aravis-Fake-GV01 (Aravis Fake, GigEVision 127.0.0.1)"},
    {FoundCamera::Backend::Aravis, "Aravis-Fake-GV02", "Aravis-Fake-GV02 (Aravis Fake, GigEVision 127.0.0.2)"},
    {FoundCamera::Backend::V4l2, "/dev/video0", "/dev/video0 (vivid, vivid)", "GREY: 640x480, 1280x720"}};

TEST(LiveSourceDialog, CamerasMakeTheSourceAndSettingsReachTheRequest) {
  CaptureRequest initial;
  initial.source = "synthetic:floor";
  LiveSourceDialog d(initial);
  d.setCameras(kCameras);
  auto* mode = d.findChild<QComboBox*>("mode");  // stereo / mixed / other
  ASSERT_TRUE(mode);
  EXPECT_EQ(mode->currentIndex(), 2);  // a synthetic scene is an "other" source
  EXPECT_EQ(d.request().source, "synthetic:floor");
  EXPECT_TRUE(d.problem().isEmpty()) << d.problem().toStdString();

  EXPECT_EQ(sourceForCameras(kCameras[0], &kCameras[1]), "aravis:Aravis-Fake-GV01,Aravis-Fake-GV02");
  EXPECT_EQ(sourceForCameras(kCameras[2], nullptr), "v4l2-mixed:/dev/video0");
  EXPECT_EQ(sourceForCameras(kCameras[0], &kCameras[2]), "");  // two backends do not pair

  // Every setting in, the same request out (as the app remembers it between runs).
  CaptureRequest r;
  r.source = "aravis:Aravis-Fake-GV02,Aravis-Fake-GV01";  // the lists follow the text
  r.width = 1280, r.height = 1024, r.x = 16, r.y = 8, r.fps = 30, r.pixel_format = "Mono8";
  r.exposure_us = 8000, r.gain = 2.5, r.packet_size = 8192, r.trigger = "software", r.tolerance_ms = 4;
  r.realtime = true;
  d.setRequest(r);
  EXPECT_EQ(mode->currentIndex(), 0);
  EXPECT_EQ(d.request().toJson(), r.toJson());
  auto* left_list = d.findChild<QComboBox*>("leftCamera");
  ASSERT_TRUE(left_list);
  EXPECT_EQ(left_list->currentData().toString(), "Aravis-Fake-GV02");
  EXPECT_EQ(left_list->itemData(2, Qt::ToolTipRole).toString(), "GREY: 640x480, 1280x720");  // V4L2 sizes
  EXPECT_TRUE(d.problem().isEmpty()) << d.problem().toStdString();

  // A SOURCE that names the same camera twice is refused by name; Open is disabled.
  d.setRequest([&] {
    CaptureRequest bad = r;
    bad.source = "aravis:Aravis-Fake-GV01,Aravis-Fake-GV01";
    return bad;
  }());
  EXPECT_TRUE(d.problem().contains("the same")) << d.problem().toStdString();
  auto* buttons = d.findChild<QDialogButtonBox*>();
  ASSERT_TRUE(buttons);
  EXPECT_FALSE(buttons->button(QDialogButtonBox::Open)->isEnabled());
  d.setRequest(r);
  EXPECT_TRUE(buttons->button(QDialogButtonBox::Open)->isEnabled());
  // For a person to look at (the working folder: the build's test folder under ctest).
  r.source = "aravis:Aravis-Fake-GV01,Aravis-Fake-GV02";
  r.trigger = "free";
  d.setRequest(r);
  d.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&d));
  EXPECT_TRUE(d.grab().save("live_source_dialog.png"));
}

// Real discovery on this machine (whatever it finds, often nothing): the button waits while
// the worker lists, and the lists then hold exactly what was found. The peer test checks
// discovery against real GigE cameras.
TEST(LiveSourceDialog, FindingCamerasFillsTheLists) {
  LiveSourceDialog d(CaptureRequest{});
  auto* find = d.findChild<QPushButton*>("findCameras");
  auto* left_list = d.findChild<QComboBox*>("leftCamera");
  ASSERT_TRUE(find && left_list);
  QSignalSpy listed(&d, &LiveSourceDialog::camerasListed);
  d.refresh();
  EXPECT_FALSE(find->isEnabled()) << "a second search while one runs";
  ASSERT_TRUE(listed.wait(60000));
  EXPECT_TRUE(find->isEnabled());
  const auto& found = d.cameras();
  ASSERT_EQ(left_list->count(), std::max<int>(1, int(found.size())));
  for (std::size_t i = 0; i < found.size(); ++i)
    EXPECT_EQ(left_list->itemData(int(i)).toString(), found[i].id);
  if (found.empty()) { EXPECT_EQ(left_list->itemText(0), "no camera found"); }
}

// A recording folder of `n` distinct small pairs 50 ms apart.
fs::path writeSourceRecording(const fs::path& dir, int n) {
  fs::create_directories(dir / "left");
  fs::create_directories(dir / "right");
  std::ofstream csv(dir / "frames.csv");
  csv << "index,t_left_ns,t_right_ns,left,right\n";
  std::mt19937 rng(7);
  for (int i = 0; i < n; ++i) {
    cv::Mat l(96, 128, CV_8UC1), r(96, 128, CV_8UC1);
    cv::randu(l, 0, 256);
    cv::randu(r, 0, 256);
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    cv::imwrite((dir / "left" / name).string(), l);
    cv::imwrite((dir / "right" / name).string(), r);
    const long long t = 1'700'000'000'000'000'000LL + i * 50'000'000LL;
    csv << i << "," << t << "," << t + 1000 << ",left/" << name << ",right/" << name << "\n";
  }
  std::ofstream(dir / "session.json") << R"({"source": "synthetic:floor", "timestamps": "synthetic"})";
  return dir;
}

// Recording from a source that ends by itself: every frame written is the source's own
// frame (same index, timestamps and pixels), the indices are contiguous up to the last
// frame, and the recording is finished (session.json complete) when the source ends.
TEST(RecordLiveFrames, EveryPairOfTheSourceIsWrittenAsItCame) {
  QTemporaryDir tmp;
  const fs::path src = writeSourceRecording(fs::path(tmp.path().toStdString()) / "src", 30);
  const fs::path out = fs::path(tmp.path().toStdString()) / "rec";
  auto w = newWindow();
  EXPECT_FALSE(w->startRecording(QString::fromStdString(out.string())));  // no live source yet

  CaptureRequest req;
  req.source = "recording:" + src.string();
  req.realtime = true;  // at its own timing: 1.5 s
  QSignalSpy finished(w->live(), &LiveSource::recordingFinished);
  QSignalSpy ended(w->live(), &LiveSource::ended);
  w->openLiveSource(req);
  ASSERT_TRUE(w->startRecording(QString::fromStdString(out.string())));
  ASSERT_TRUE(ended.wait(kTimeoutMs));
  ASSERT_EQ(finished.count(), 1);
  const long pairs = finished.at(0).at(1).toLongLong();
  EXPECT_EQ(finished.at(0).at(2).toLongLong(), 0) << "dropped by the writer";
  EXPECT_EQ(finished.at(0).at(3).toString(), "");
  EXPECT_FALSE(w->isRecording());

  const Recording source = readRecording(src), rec = readRecording(out);
  ASSERT_EQ(long(rec.frames.size()), pairs);
  ASSERT_GE(pairs, 20) << "the recording started late";
  EXPECT_EQ(rec.frames.back().index, 29);
  for (std::size_t k = 0; k < rec.frames.size(); ++k) {
    const RecordingFrame& f = rec.frames[k];
    if (k > 0) { EXPECT_EQ(f.index, rec.frames[k - 1].index + 1) << "a frame is missing"; }
    const RecordingFrame& s = source.frames.at(std::size_t(f.index));
    EXPECT_EQ(f.t_left_ns, s.t_left_ns);
    EXPECT_EQ(f.t_right_ns, s.t_right_ns);
    EXPECT_EQ(cv::norm(readImage(f.left), readImage(s.left), cv::NORM_INF), 0.0) << f.left;
    EXPECT_EQ(cv::norm(readImage(f.right), readImage(s.right), cv::NORM_INF), 0.0) << f.right;
  }
  EXPECT_TRUE(rec.session.contains("software_version"));
  EXPECT_TRUE(rec.session.contains("end_time")) << "the recording was not finished";
  EXPECT_EQ(rec.session["capture_stats"]["ended_because"], "the source ended");
}

// Stopped by the user while an endless source runs: the rig in use goes along, the
// recording is finished and readable, the record action and label go off.
TEST(RecordLiveFrames, StoppedByTheUserKeepsEveryFrameAndTheRig) {
  QTemporaryDir tmp;
  const fs::path out = fs::path(tmp.path().toStdString()) / "rec";
  auto w = newWindow();
  CaptureRequest req;
  req.source = "synthetic:floor";  // the built-in scene: its rig goes along (checked below)
  req.fps = 20;
  w->openLiveSource(req);
  ASSERT_TRUE(w->startRecording(QString::fromStdString(out.string())));
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->live()->stats().recorded >= 5; }, kTimeoutMs));
  EXPECT_TRUE(w->isRecording());
  QSignalSpy finished(w->live(), &LiveSource::recordingFinished);
  w->stopRecording();
  ASSERT_TRUE(finished.wait(kTimeoutMs));
  EXPECT_FALSE(w->isRecording());
  EXPECT_TRUE(w->live()->running()) << "stopping the recording leaves the source running";
  const long pairs = finished.at(0).at(1).toLongLong();
  const Recording rec = readRecording(out);
  EXPECT_EQ(long(rec.frames.size()), pairs);
  EXPECT_GE(pairs, 5);
  for (const RecordingFrame& f : rec.frames) {
    const cv::Mat l = readImage(f.left);
    EXPECT_EQ(l.cols, w->workspace().rig.left().width);
    EXPECT_EQ(l.rows, w->workspace().rig.left().height);
  }
  ASSERT_TRUE(rec.session.contains("rig"));
  EXPECT_EQ(rigFromJson(rec.session["rig"]).left().model.fx, w->workspace().rig.left().model.fx);
  EXPECT_EQ(rec.session["capture_stats"]["ended_because"], "stopped by the user");

  // File → Open the last recording: the source stops, the recording opens with its rig.
  EXPECT_EQ(w->lastRecording().toStdString(), out.string());
  w->openLastRecording();
  EXPECT_FALSE(w->live()->running());
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->workspace().source.kind == SessionSource::Kind::kRecording; },
                              kTimeoutMs));
  EXPECT_EQ(w->workspace().recording_frames, pairs);
  EXPECT_EQ(w->workspace().rig.left().model.fx, rigFromJson(rec.session["rig"]).left().model.fx);
}

// A camera lost while recording (in-memory cameras whose faults the test scripts, 50 fps):
// the status bar names it while it is away, and the summary at the end says the
// recording is incomplete with the same words as session.json's capture_stats. A
// recording started while the camera is still away begins with it lost; when it comes
// back, the gap is in the summary and the recording goes on.
TEST(RecordLiveFrames, ALostCameraIsNamedInTheStatusBarAndTheSummary) {
  using testing::fakeCamera;
  QTemporaryDir tmp;
  const fs::path out1 = fs::path(tmp.path().toStdString()) / "lost", out2 = fs::path(tmp.path().toStdString()) / "gap";
  auto l = std::make_shared<testing::Script>(), r = std::make_shared<testing::Script>();
  CameraSourceOptions opt;
  opt.lost_after = std::chrono::milliseconds(600);  // a loaded machine may stall a stream for 300 ms
  opt.reconnect_every = std::chrono::milliseconds(100);
  auto w = newWindow();
  w->live()->openWith([=] { return makeStereoCameraSource(fakeCamera("fake-L", l), fakeCamera("fake-R", r), opt); });
  auto* label = w->findChild<QLabel*>("recordingState");
  ASSERT_TRUE(label);
  QSignalSpy finished(w->live(), &LiveSource::recordingFinished);

  ASSERT_TRUE(w->startRecording(QString::fromStdString(out1.string())));
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->live()->stats().recorded >= 10; }, kTimeoutMs));
  r->present = false;
  r->sending = false;
  ASSERT_TRUE(QTest::qWaitFor([&]() { return label->text().contains("not back yet"); }, kTimeoutMs))
      << label->text().toStdString();
  const QString live_text = label->text();
  EXPECT_TRUE(w->live()->stats().camera_lost);
  EXPECT_TRUE(w->grab().save("record_camera_lost.png"));  // for a person to look at
  w->stopRecording();
  ASSERT_TRUE(finished.wait(kTimeoutMs));
  EXPECT_TRUE(finished.at(0).at(5).toBool()) << "camera_lost";
  const QStringList faults = finished.at(0).at(4).toStringList();
  ASSERT_EQ(faults.size(), 1);
  const QString summary = w->statusBar()->currentMessage();
  EXPECT_TRUE(summary.contains("incomplete")) << summary.toStdString();
  EXPECT_TRUE(summary.contains("did not come back")) << summary.toStdString();

  const Recording rec1 = readRecording(out1);
  const auto& gap1 = rec1.session["capture_stats"]["gaps"][0];
  EXPECT_EQ(rec1.session["capture_stats"]["outcome"], "camera_lost");
  EXPECT_EQ(gap1["role"], "right");
  EXPECT_EQ(gap1["pairs_before"].get<long>(), long(rec1.frames.size()));
  EXPECT_GE(rec1.frames.size(), 10u);
  // The label while it was away, the summary and session.json name the same loss.
  const QString named = QString("right camera (fake-R) lost at %1 s (%2)")
                            .arg(gap1["lost_after_s"].get<double>(), 0, 'f', 2)
                            .arg(QString::fromStdString(gap1["lost_at"].get<std::string>()));
  EXPECT_TRUE(live_text.contains(named)) << live_text.toStdString() << " / " << named.toStdString();
  EXPECT_TRUE(summary.contains(named)) << summary.toStdString();
  EXPECT_TRUE(faults[0].contains(named));
  EXPECT_TRUE(summary.contains(QString("%1 pairs before it").arg(rec1.frames.size()))) << summary.toStdString();

  // Recording again while the camera is away; it comes back.
  ASSERT_TRUE(w->startRecording(QString::fromStdString(out2.string())));
  ASSERT_TRUE(QTest::qWaitFor(
      [&]() { return w->isRecording() && label->text().contains("not back yet: 0 pairs before it"); }, kTimeoutMs))
      << label->text().toStdString();
  r->present = true;
  r->sending = true;
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->live()->stats().recorded >= 10; }, kTimeoutMs));
  // The label is refreshed twice a second.
  EXPECT_TRUE(QTest::qWaitFor([&]() { return label->text().contains("1 gap"); }, 5000)) << label->text().toStdString();
  EXPECT_FALSE(w->live()->stats().camera_lost);
  w->stopRecording();
  ASSERT_TRUE(finished.wait(kTimeoutMs));
  EXPECT_FALSE(finished.at(1).at(5).toBool());
  const QString summary2 = w->statusBar()->currentMessage();
  EXPECT_FALSE(summary2.contains("incomplete")) << summary2.toStdString();
  EXPECT_TRUE(summary2.contains("a gap of")) << summary2.toStdString();
  const Recording rec2 = readRecording(out2);
  EXPECT_EQ(rec2.session["capture_stats"]["outcome"], "gaps");
  const auto& gap2 = rec2.session["capture_stats"]["gaps"][0];
  EXPECT_EQ(gap2["role"], "right");
  EXPECT_EQ(gap2["pairs_before"], 0);
  EXPECT_LT(gap2["lost_after_s"].get<double>(), 0.0) << "lost before this recording started";
  ASSERT_FALSE(gap2["to"].is_null());
  EXPECT_NEAR(gap2["to_s"].get<double>(),
              (rec2.frames.front().t_left_ns - rec2.session["start_time_ns"].get<std::int64_t>()) / 1e9, 1e-6);
  w->stopLiveSource();
}

// The live source closed while recording (File → Stop live cameras, or the window
// closing): the GUI does not wait for the disk, and the recording still ends complete.
TEST(RecordLiveFrames, ClosingTheSourceFinishesTheRecording) {
  QTemporaryDir tmp;
  const fs::path out = fs::path(tmp.path().toStdString()) / "rec";
  auto w = newWindow();
  w->openLiveSource(quickFloorSource(tmp));
  ASSERT_TRUE(w->startRecording(QString::fromStdString(out.string())));
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->live()->stats().recorded >= 3; }, kTimeoutMs));
  w->stopLiveSource();
  EXPECT_FALSE(w->isRecording());
  ASSERT_TRUE(waitForBackgroundJobs(std::chrono::seconds(60)));
  const Recording rec = readRecording(out);
  EXPECT_GE(rec.frames.size(), 3u);
  EXPECT_TRUE(rec.session.contains("end_time"));
  EXPECT_EQ(rec.session["frames_written"].get<long>(), long(rec.frames.size()));
  EXPECT_EQ(rec.session["capture_stats"]["ended_because"], "source closed");
  for (const RecordingFrame& f : rec.frames) EXPECT_FALSE(readImage(f.left).empty());
}

// A saved session keeps the live source's settings; opening it opens the source with them.
TEST(RecordLiveFrames, SessionsKeepTheCameraSettings) {
  QTemporaryDir tmp;
  const QString path = tmp.filePath("live.fslab.json");
  CaptureRequest req;
  req.source = "synthetic:floor";
  req.fps = 12.5;
  req.tolerance_ms = 3;
  {
    auto w = newWindow();
    w->openLiveSource(req);
    ASSERT_TRUE(w->sessions()->saveSession(path));
    w->stopLiveSource();
  }
  auto w = newWindow();
  w->sessions()->openSession(path);
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->live()->running(); }, kTimeoutMs));
  EXPECT_EQ(w->live()->request().toJson(), req.toJson());
  w->stopLiveSource();
}

// A folder that is not empty is refused with its name; nothing in it is touched.
TEST(RecordLiveFrames, ANonEmptyFolderIsRefusedByName) {
  QTemporaryDir tmp;
  const fs::path out = fs::path(tmp.path().toStdString()) / "full";
  fs::create_directories(out);
  std::ofstream(out / "keep.txt") << "precious";
  auto w = newWindow();
  w->openLiveSource(QString("synthetic:floor"));
  QSignalSpy failed(w->live(), &LiveSource::recordingFailed);
  ASSERT_TRUE(w->startRecording(QString::fromStdString(out.string())));
  ASSERT_TRUE(failed.wait(kTimeoutMs));
  EXPECT_TRUE(failed.at(0).at(0).toString().contains(QString::fromStdString(out.string())))
      << failed.at(0).at(0).toString().toStdString();
  EXPECT_FALSE(w->isRecording());
  std::ifstream in(out / "keep.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "precious");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
  w->stopLiveSource();
}

}  // namespace
}  // namespace fslab::ui
