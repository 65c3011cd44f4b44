// The app against real GigE Vision peers: two arv-fake-gv-camera-0.8 processes
// (Aravis-Fake-GV01 on 127.0.0.1, Aravis-Fake-GV02 on 127.0.0.2) in a private network
// namespace, found by the live-camera dialog, opened as a stereo pair with the dialog's
// settings, shown in the window and recorded from it. The fake cameras' pictures are
// known exactly (pixel (x, y) of frame f is (x + y + f) % 255, notes.md), so every image
// the window shows and every image the recording holds is checked pixel by pixel.
//
// Its own main(): the process must enter the namespace before Qt starts any thread.
#include <arv.h>  // before Qt: GLib's headers use the word Qt defines as `signals`

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <QApplication>
#include <QComboBox>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <gtest/gtest.h>

#include "core/capture/detached_jobs.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "tests/core/capture/peer_support.h"
#include "tests/ui/gui_window.h"
#include "tests/ui/qt_test_app.h"
#include "ui/capture/live_source.h"
#include "ui/capture/live_source_dialog.h"
#include "ui/main_window.h"

namespace fslab::ui {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string g_skip_reason;

using testing::fakePatternPhase;

TEST(LiveCapturePeer, TheDialogFindsTheCamerasAndTheWindowShowsAndRecordsThem) {
  if (!g_skip_reason.empty()) GTEST_SKIP() << g_skip_reason;
  QTemporaryDir tmp;
  const std::string log_dir = tmp.path().toStdString();
  testing::PeerProcess gv01({ARV_FAKE_GV_CAMERA, "-i", "127.0.0.1", "-s", "GV01"}, log_dir + "/gv01.log");
  testing::PeerProcess gv02({ARV_FAKE_GV_CAMERA, "-i", "127.0.0.2", "-s", "GV02"}, log_dir + "/gv02.log");
  ASSERT_TRUE(testing::cameraAnswers("Aravis-Fake-GV01", 10s));
  ASSERT_TRUE(testing::cameraAnswers("Aravis-Fake-GV02", 10s));

  // The dialog lists both cameras; choosing them as a stereo pair makes the SOURCE.
  LiveSourceDialog dialog(CaptureRequest{});
  QSignalSpy listed(&dialog, &LiveSourceDialog::camerasListed);
  dialog.refresh();
  ASSERT_TRUE(listed.wait(60000));
  int i01 = -1, i02 = -1;
  for (std::size_t i = 0; i < dialog.cameras().size(); ++i) {
    if (dialog.cameras()[i].id == "Aravis-Fake-GV01") i01 = int(i);
    if (dialog.cameras()[i].id == "Aravis-Fake-GV02") i02 = int(i);
  }
  ASSERT_GE(i01, 0) << "GV01 not listed";
  ASSERT_GE(i02, 0) << "GV02 not listed";
  auto* mode = dialog.findChild<QComboBox*>("mode");
  auto* left = dialog.findChild<QComboBox*>("leftCamera");
  auto* right = dialog.findChild<QComboBox*>("rightCamera");
  ASSERT_TRUE(mode && left && right);
  mode->setCurrentIndex(0);
  left->setCurrentIndex(i01);
  right->setCurrentIndex(i02);
  emit right->activated(i02);  // as a user's choice does
  CaptureRequest request = dialog.request();
  EXPECT_EQ(request.source, "aravis:Aravis-Fake-GV01,Aravis-Fake-GV02");
  request.width = 320;
  request.height = 240;
  request.fps = 20;
  request.pixel_format = "Mono8";
  request.packet_size = 8192;  // the fake camera does not negotiate
  dialog.setRequest(request);
  ASSERT_TRUE(dialog.problem().isEmpty()) << dialog.problem().toStdString();

  // The window shows the cameras' own pictures at the size asked for, and records them.
  auto w = testing::newWindow();
  int shown = 0, bad = 0;
  QObject::connect(w->live(), &LiveSource::frameReady, w.get(),
                   [&](const cv::Mat& l, const cv::Mat& r, long, bool, bool) {
                     ++shown;
                     if (l.cols != 320 || l.rows != 240 || fakePatternPhase(l) < 0 || fakePatternPhase(r) < 0) ++bad;
                   });
  w->openLiveSource(dialog.request());
  ASSERT_TRUE(QTest::qWaitFor([&]() { return shown >= 3; }, 60000)) << "no live frames";
  const fs::path out = fs::path(tmp.path().toStdString()) / "rec";
  ASSERT_TRUE(w->startRecording(QString::fromStdString(out.string())));
  ASSERT_TRUE(QTest::qWaitFor([&]() { return w->live()->stats().recorded >= 30; }, 60000));
  QTest::qWait(600);  // the REC counter refreshes every 500 ms
  EXPECT_TRUE(w->grab().save("live_capture_peer.png"));  // for a person to look at
  QSignalSpy finished(w->live(), &LiveSource::recordingFinished);
  w->stopRecording();
  ASSERT_TRUE(finished.wait(30000));
  w->stopLiveSource();
  EXPECT_EQ(bad, 0) << "of " << shown << " shown pairs";

  const Recording rec = readRecording(out);
  ASSERT_EQ(long(rec.frames.size()), finished.at(0).at(1).toLongLong());
  ASSERT_GE(rec.frames.size(), 30u);
  int prev_l = -1;
  for (const RecordingFrame& f : rec.frames) {
    const cv::Mat l = readImage(f.left), r = readImage(f.right);
    ASSERT_EQ(l.size(), cv::Size(320, 240));
    const int pl = fakePatternPhase(l);
    EXPECT_GE(pl, 0) << f.left << " is not a complete fake-camera frame";
    EXPECT_GE(fakePatternPhase(r), 0) << f.right << " is not a complete fake-camera frame";
    EXPECT_NE(pl, prev_l) << "a frame recorded twice";
    prev_l = pl;
  }
  EXPECT_EQ(rec.session["source"], "aravis:Aravis-Fake-GV01,Aravis-Fake-GV02");
  EXPECT_EQ(rec.session["frames_dropped_by_writer"], 0);
  fslab::waitForBackgroundJobs(20s);
}

}  // namespace
}  // namespace fslab::ui

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Before Qt (or anything else) starts a thread.
  if (!fslab::testing::enterPrivateNetwork(&fslab::ui::g_skip_reason)) {
    // skipped: the reason is reported by the test
  } else if (fslab::testing::runCommand({ARV_FAKE_GV_CAMERA, "--help"}) != 0) {
    fslab::ui::g_skip_reason = ARV_FAKE_GV_CAMERA " not found (package aravis-tools)";
  }
  return fslab::testing::runTestsInApplication(argc, argv);
}
