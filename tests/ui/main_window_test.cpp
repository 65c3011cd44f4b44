// The application's first light: the main window loads the built-in demo scene on a
// worker thread, its image views show exactly the core renderer's images with the image
// circles and landmarks, clicks map to image pixels, the 3D view draws the rig, and the
// real `fslab --demo --screenshot` binary saves a PNG with all of it.
#include "ui/main_window.h"

#include <QDir>
#include <QImage>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <gtest/gtest.h>

#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "ui/views/image_view.h"
#include "ui/common/job_controller.h"
#include "ui/views/scene_view_3d.h"
#include "ui/views/stereo_view.h"

namespace fslab::ui {
namespace {

constexpr int kLoadTimeoutMs = 300000;
const QSize kWindowSize(1600, 900);
// The colour of the first camera's glyph in the 3D view (scene_view_3d.cpp), drawn unlit.
const QRgb kLeftCameraColor = qRgb(255, 140, 60);

int countColor(const QImage& image, const QRect& area, QRgb color) {
  int n = 0;
  for (int y = area.top(); y <= area.bottom(); ++y) {
    for (int x = area.left(); x <= area.right(); ++x) n += (image.pixel(x, y) & 0xffffff) == (color & 0xffffff);
  }
  return n;
}

double meanGrey(const QImage& image, const QRect& area) {
  double sum = 0;
  for (int y = area.top(); y <= area.bottom(); ++y) {
    for (int x = area.left(); x <= area.right(); ++x) sum += qGray(image.pixel(x, y));
  }
  return sum / (double(area.width()) * area.height());
}

class MainWindowTest : public ::testing::Test {
 protected:
  // One window and one reference rendering for all tests: each takes seconds.
  static void SetUpTestSuite() {
    window = new MainWindow;
    window->setSaveSettingsOnClose(false);
    window->resize(kWindowSize);
    window->show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(window));
    QSignalSpy loaded(window, &MainWindow::workspaceChanged);
    QSignalSpy progress(window->jobs(), &JobController::progress);
    window->openDemoScene();
    EXPECT_TRUE(window->jobs()->busy());
    ASSERT_TRUE(loaded.wait(kLoadTimeoutMs));
    // The event loop ran while the scene rendered: progress arrived before the result.
    intermediate_progress = false;
    for (const auto& args : progress) {
      const double f = args.at(0).toDouble();
      intermediate_progress |= f > 0.0 && f < 1.0;
    }
    reference = new RenderedScene(renderScene(builtinScene("floor")));
  }
  static void TearDownTestSuite() {
    delete window;
    delete reference;
    window = nullptr;
    reference = nullptr;
  }

  static MainWindow* window;
  static RenderedScene* reference;
  static bool intermediate_progress;
};

MainWindow* MainWindowTest::window = nullptr;
RenderedScene* MainWindowTest::reference = nullptr;
bool MainWindowTest::intermediate_progress = false;

TEST_F(MainWindowTest, LoadsTheDemoSceneOffTheGuiThread) {
  EXPECT_TRUE(intermediate_progress);
  EXPECT_FALSE(window->jobs()->busy());
  EXPECT_EQ(window->workspace().rig.cameras.size(), 2u);
}

TEST_F(MainWindowTest, ImageViewsHoldTheRenderedImages) {
  for (const char* side : {"left", "right"}) {
    const cv::Mat& expected = std::string(side) == "left" ? reference->left : reference->right;
    const QImage& shown = window->stereoView()->view(side)->image();
    ASSERT_EQ(shown.width(), expected.cols) << side;
    ASSERT_EQ(shown.height(), expected.rows) << side;
    int differing = 0, nonzero = 0;
    for (int v = 0; v < expected.rows; v += 7) {
      for (int u = 0; u < expected.cols; u += 5) {
        const int want = expected.at<unsigned char>(v, u);
        differing += qGray(shown.pixel(u, v)) != want;
        nonzero += want > 0;
      }
    }
    EXPECT_EQ(differing, 0) << side;
    EXPECT_GT(nonzero, 1000) << side;  // a real picture, not an empty one
  }
}

TEST_F(MainWindowTest, OverlaysShowTheImageCircleAndLandmarks) {
  ImageView* left = window->stereoView()->left();
  EXPECT_GE(left->imageCircle().size(), 300);
  const auto& truth = reference->observations.cameras.at("left");
  ASSERT_FALSE(truth.empty());
  EXPECT_EQ(left->markers("observations").size(), truth.size());
  // The landmarks projected at the rig's true poses land on the true observations.
  const auto& predicted = left->markers("predictions");
  ASSERT_GE(predicted.size(), truth.size());
  for (const ImageMarker& obs : left->markers("observations")) {
    const auto it = std::find_if(predicted.begin(), predicted.end(), [&](const ImageMarker& m) {
      return QLineF(m.pixel, obs.pixel).length() < 0.5;
    });
    EXPECT_NE(it, predicted.end()) << obs.label.toStdString();
  }
}

TEST_F(MainWindowTest, ClickOnAZoomedViewGivesTheImagePixel) {
  ImageView* view = window->stereoView()->right();
  window->stereoView()->setMarkersVisible(false);
  window->stereoView()->setImageCirclesVisible(false);
  view->setScale(3.0);
  QSignalSpy clicked(window->stereoView(), &StereoView::pixelClicked);
  const QPoint at(view->width() / 2 + 17, view->height() / 2 - 23);
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, at);
  ASSERT_EQ(clicked.count(), 1);
  EXPECT_EQ(clicked.at(0).at(0).toString(), "right");
  const QPointF p = clicked.at(0).at(1).toPointF();
  EXPECT_NEAR(p.x(), (at.x() - view->origin().x()) / 3.0 - 0.5, 1e-9);
  EXPECT_NEAR(p.y(), (at.y() - view->origin().y()) / 3.0 - 0.5, 1e-9);
  // What the view draws at the click is the renderer's pixel there.
  const QImage drawn = view->grab().toImage();
  EXPECT_EQ(qGray(drawn.pixel(at)), reference->right.at<unsigned char>(qRound(p.y()), qRound(p.x())));
  // Panning moves the mapping by exactly the drag.
  view->panBy(QPointF(-40, 25));
  EXPECT_NEAR(view->imageFromWidget(QPointF(at) + QPointF(-40, 25)).x(), p.x(), 1e-9);
  EXPECT_NEAR(view->imageFromWidget(QPointF(at) + QPointF(-40, 25)).y(), p.y(), 1e-9);
  window->stereoView()->setMarkersVisible(true);
  window->stereoView()->setImageCirclesVisible(true);
  window->stereoView()->fitToWindow();
}

TEST_F(MainWindowTest, TheSceneViewDrawsTheRig) {
  EXPECT_EQ(window->sceneView()->shownCameraCount(), 2);
  EXPECT_EQ(window->sceneView()->shownLandmarkCount(), int(reference->landmarks.landmarks.size()));
  const QImage frame = window->sceneView()->grabFramebuffer();
  ASSERT_FALSE(frame.isNull());
  EXPECT_GT(countColor(frame, frame.rect(), kLeftCameraColor), 20);
}

TEST_F(MainWindowTest, TheApplicationSavesAScreenshotWithAllViews) {
  QTemporaryDir dir;
  const QString png = dir.filePath("shot.png");
  QProcess fslab;
  fslab.setProcessChannelMode(QProcess::ForwardedChannels);
  fslab.start(FSLAB_GUI, {"--demo", "--screenshot", png, "--size",
                          QString("%1x%2").arg(kWindowSize.width()).arg(kWindowSize.height()),
                          "--timeout", "280"});
  ASSERT_TRUE(fslab.waitForFinished(kLoadTimeoutMs));
  ASSERT_EQ(fslab.exitStatus(), QProcess::NormalExit);
  ASSERT_EQ(fslab.exitCode(), 0);
  QImage shot(png);
  ASSERT_FALSE(shot.isNull());
  EXPECT_EQ(shot.size(), kWindowSize);
  EXPECT_TRUE(QDir(dir.path()).entryList(QDir::Files) == QStringList{"shot.png"});  // no temp left

  // The same layout in this process tells where the views are.
  window->stereoView()->fitToWindow();
  QTest::qWait(50);
  for (ImageView* view : {window->stereoView()->left(), window->stereoView()->right()}) {
    const QRect r = view->imageRectInWidget().toAlignedRect().translated(view->mapTo(window, QPoint()));
    const int cw = r.width() / 20, ch = r.height() / 20;
    // Fisheye content inside the image circle, black corners outside it.
    EXPECT_GT(meanGrey(shot, QRect(r.center() - QPoint(cw, ch), QSize(2 * cw, 2 * ch))), 40.0);
    for (const QPoint corner : {r.topLeft() + QPoint(2, 2), r.topRight() + QPoint(-cw - 1, 2),
                                r.bottomLeft() + QPoint(2, -ch - 1), r.bottomRight() - QPoint(cw + 1, ch + 1)}) {
      EXPECT_LT(meanGrey(shot, QRect(corner, QSize(cw, ch))), 12.0) << view->objectName().toStdString();
    }
  }
  // The 3D view's GL content was composited in, not left black.
  QWidget* gl = window->sceneView()->renderWidget();
  const QRect r3d(gl->mapTo(window, QPoint()), gl->size());
  EXPECT_GT(countColor(shot, r3d, kLeftCameraColor), 20);
  EXPECT_GT(meanGrey(shot, r3d), 20.0);
}

}  // namespace
}  // namespace fslab::ui

namespace fslab::ui {
namespace {

TEST(MainWindowCancel, CancellingTheDemoLoadStopsTheRendererAndKeepsTheWorkspace) {
  MainWindow window;
  window.setSaveSettingsOnClose(false);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  QSignalSpy progress(window.jobs(), &JobController::progress);
  QSignalSpy cancelled(window.jobs(), &JobController::cancelled);
  QSignalSpy finished(window.jobs(), &JobController::finished);
  QSignalSpy changed(&window, &MainWindow::workspaceChanged);
  window.openDemoScene();
  ASSERT_TRUE(progress.wait(kLoadTimeoutMs));  // the renderer is under way
  window.jobs()->cancel();
  ASSERT_TRUE(finished.count() > 0 || finished.wait(kLoadTimeoutMs));
  EXPECT_EQ(cancelled.count(), 1);
  EXPECT_EQ(changed.count(), 0);
  EXPECT_TRUE(window.workspace().left.empty());
  EXPECT_TRUE(window.stereoView()->left()->image().isNull());
}

}  // namespace
}  // namespace fslab::ui
