// ImageView: the widget <-> image mapping (spec pixel convention: (0, 0) is the centre of
// the top-left pixel) checked against what the widget actually draws, clicks, wheel zoom
// around the cursor, drag panning, and the image-circle / marker overlays.
#include "ui/views/image_view.h"

#include <cmath>
#include <numbers>

#include <QApplication>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <QWheelEvent>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "ui/views/overlays.h"

namespace fslab::ui {
namespace {

// Each pixel's colour names its position: red = column, green = row.
QImage coordinateImage(int w, int h) {
  QImage img(w, h, QImage::Format_RGB888);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) img.setPixel(x, y, qRgb(x, y, 77));
  }
  return img;
}

class ImageViewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    view.resize(400, 400);
    view.setImage(coordinateImage(200, 100));
    view.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  }

  // The pixel the widget has drawn at widget point p, read back from its rendering.
  QPoint drawnPixelAt(const QPointF& p) {
    const QImage shot = view.grab().toImage();
    const QRgb c = shot.pixel(int(std::floor(p.x())), int(std::floor(p.y())));
    return {qRed(c), qGreen(c)};
  }

  void sendMouse(QEvent::Type type, const QPointF& pos, Qt::MouseButton button,
                 Qt::MouseButtons buttons) {
    QMouseEvent e(type, pos, view.mapToGlobal(pos.toPoint()), button, buttons, Qt::NoModifier);
    QApplication::sendEvent(&view, &e);
  }

  ImageView view;
};

TEST_F(ImageViewTest, FitPutsThePixelCentresWhereTheConventionSays) {
  // 200 x 100 into 400 x 400: scale 2, centred vertically.
  EXPECT_TRUE(view.fitMode());
  EXPECT_DOUBLE_EQ(view.scale(), 2.0);
  EXPECT_DOUBLE_EQ(view.origin().x(), 0.0);
  EXPECT_DOUBLE_EQ(view.origin().y(), 100.0);
  // The centre of pixel (0, 0) is one widget pixel inside the image's corner.
  const QPointF c = view.widgetFromImage(QPointF(0, 0));
  EXPECT_DOUBLE_EQ(c.x(), 1.0);
  EXPECT_DOUBLE_EQ(c.y(), 101.0);
  const QPointF back = view.imageFromWidget(QPointF(399.0, 299.0));
  EXPECT_DOUBLE_EQ(back.x(), 199.0);
  EXPECT_DOUBLE_EQ(back.y(), 99.0);
}

TEST_F(ImageViewTest, TheMappingAgreesWithTheDrawnPicture) {
  view.zoomBy(2.7, QPointF(130, 170));  // scale 5.4: nearest-neighbour drawing
  for (const QPointF w : {QPointF(20.3, 40.7), QPointF(130.0, 170.0), QPointF(333.2, 251.9)}) {
    const QPointF p = view.imageFromWidget(w);
    const QPoint drawn = drawnPixelAt(w);
    EXPECT_EQ(qRound(p.x()), drawn.x()) << "at widget " << w.x() << ", " << w.y();
    EXPECT_EQ(qRound(p.y()), drawn.y()) << "at widget " << w.x() << ", " << w.y();
  }
}

TEST_F(ImageViewTest, ClickEmitsTheImagePixelUnderTheCursorWhenZoomed) {
  view.zoomBy(3.0, QPointF(200, 200));
  ASSERT_NE(view.scale(), 1.0);
  QSignalSpy clicked(&view, &ImageView::pixelClicked);
  const QPoint at(251, 187);
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, at);
  ASSERT_EQ(clicked.count(), 1);
  const QPointF p = clicked.at(0).at(0).toPointF();
  // Independent of the view's own functions: the formula of the header ...
  EXPECT_NEAR(p.x(), (at.x() - view.origin().x()) / view.scale() - 0.5, 1e-9);
  EXPECT_NEAR(p.y(), (at.y() - view.origin().y()) / view.scale() - 0.5, 1e-9);
  // ... and the pixel the widget drew there.
  const QPoint drawn = drawnPixelAt(at);
  EXPECT_EQ(qRound(p.x()), drawn.x());
  EXPECT_EQ(qRound(p.y()), drawn.y());
}

TEST_F(ImageViewTest, ClickOutsideTheImageEmitsNothing) {
  QSignalSpy clicked(&view, &ImageView::pixelClicked);
  QTest::mouseClick(&view, Qt::LeftButton, Qt::NoModifier, QPoint(200, 50));  // above it
  EXPECT_EQ(clicked.count(), 0);
}

TEST_F(ImageViewTest, WheelZoomsAroundTheCursor) {
  const QPointF cursor(90.5, 140.25);
  const QPointF before = view.imageFromWidget(cursor);
  const double scale = view.scale();
  QWheelEvent wheel(cursor, view.mapToGlobal(cursor.toPoint()), QPoint(), QPoint(0, 240),
                    Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(&view, &wheel);
  EXPECT_NEAR(view.scale(), scale * 1.2 * 1.2, 1e-12);  // two notches
  const QPointF after = view.imageFromWidget(cursor);
  EXPECT_NEAR(after.x(), before.x(), 1e-9);
  EXPECT_NEAR(after.y(), before.y(), 1e-9);
  EXPECT_FALSE(view.fitMode());
  view.fitToWindow();
  EXPECT_DOUBLE_EQ(view.scale(), 2.0);
}

TEST_F(ImageViewTest, DragPansWithoutClicking) {
  view.zoomBy(2.0);
  QSignalSpy clicked(&view, &ImageView::pixelClicked);
  const QPointF start(150, 200), end(210, 170);
  const QPointF grabbed = view.imageFromWidget(start);
  sendMouse(QEvent::MouseButtonPress, start, Qt::LeftButton, Qt::LeftButton);
  sendMouse(QEvent::MouseMove, QPointF(180, 185), Qt::NoButton, Qt::LeftButton);
  sendMouse(QEvent::MouseMove, end, Qt::NoButton, Qt::LeftButton);
  sendMouse(QEvent::MouseButtonRelease, end, Qt::LeftButton, Qt::NoButton);
  EXPECT_EQ(clicked.count(), 0);
  // The image point that was under the cursor moved with it.
  const QPointF now = view.imageFromWidget(end);
  EXPECT_NEAR(now.x(), grabbed.x(), 1e-9);
  EXPECT_NEAR(now.y(), grabbed.y(), 1e-9);
  EXPECT_EQ(drawnPixelAt(end), QPoint(qRound(now.x()), qRound(now.y())));
}

TEST(ImageCircle, EquidistantIsACircleOfRadiusFTimesMaxTheta) {
  CameraModel m;
  m.type = ModelType::kEquidistant;
  m.fx = m.fy = 300;
  m.cx = 320;
  m.cy = 240;
  m.max_fov_deg = 200;
  const QPolygonF curve = imageCircle(m, 90);
  ASSERT_EQ(curve.size(), 90);
  const double r = 300 * 100 * std::numbers::pi / 180;
  for (const QPointF& p : curve) EXPECT_NEAR(std::hypot(p.x() - 320, p.y() - 240), r, 1e-6);
}

TEST(ImageCircle, KannalaBrandtMatchesOpenCvFisheye) {
  CameraModel m;
  m.type = ModelType::kKannalaBrandt;
  m.fx = 410;
  m.fy = 395;
  m.cx = 640.2;
  m.cy = 480.7;
  m.coeffs = {0.02, -0.004, 0.001, -0.0002};
  m.max_fov_deg = 160;  // OpenCV's fisheye projects through the plane z = 1: theta < 90
  const int n = 36;
  const QPolygonF curve = imageCircle(m, n);
  ASSERT_EQ(curve.size(), n);
  const double theta = 80 * std::numbers::pi / 180;
  std::vector<cv::Point3d> rays;
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * std::numbers::pi * i / n;
    rays.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                      std::cos(theta));
  }
  const cv::Matx33d K(m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
  const cv::Vec4d D(m.coeffs[0], m.coeffs[1], m.coeffs[2], m.coeffs[3]);
  std::vector<cv::Point2d> expected;
  cv::fisheye::projectPoints(rays, expected, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(curve[i].x(), expected[i].x, 1e-6) << i;
    EXPECT_NEAR(curve[i].y(), expected[i].y, 1e-6) << i;
  }
}

TEST(Markers, PredictionsAreTheLandmarksProjectedAtThePose) {
  RigCamera cam;
  cam.name = "left";
  cam.model.type = ModelType::kEquidistant;
  cam.model.fx = cam.model.fy = 400;
  cam.model.cx = 500;
  cam.model.cy = 400;
  cam.model.max_fov_deg = 200;
  Pose pose;
  pose.position = Eigen::Vector3d(1, 2, 3);  // camera axes = world axes
  cam.pose = pose;
  Landmarks lms;
  lms.landmarks.push_back({"A", Eigen::Vector3d(1.3, 2.4, 4.0), std::nullopt, {}});
  lms.landmarks.push_back({"behind", Eigen::Vector3d(1, 2, 1.0), std::nullopt, {}});  // 180 deg
  const auto markers = predictionMarkers(cam, lms, Qt::green);
  ASSERT_EQ(markers.size(), 1u);
  EXPECT_EQ(markers[0].label, "A");
  // In the camera: (0.3, 0.4, 1); theta = atan(0.5), direction (0.6, 0.8).
  const double g = 400 * std::atan(0.5);
  EXPECT_NEAR(markers[0].pixel.x(), 500 + g * 0.6, 1e-9);
  EXPECT_NEAR(markers[0].pixel.y(), 400 + g * 0.8, 1e-9);

  cam.pose.reset();
  EXPECT_TRUE(predictionMarkers(cam, lms, Qt::green).empty());
}

TEST(QImageFromMat, GreyAndBgrKeepTheirValues) {
  cv::Mat grey(3, 5, CV_8UC1);
  for (int i = 0; i < 15; ++i) grey.data[i] = static_cast<unsigned char>(i * 17);
  const QImage q = qimageFromMat(grey);
  ASSERT_EQ(q.size(), QSize(5, 3));
  EXPECT_EQ(qGray(q.pixel(4, 2)), 14 * 17);
  cv::Mat bgr(2, 2, CV_8UC3, cv::Scalar(10, 20, 30));
  const QRgb c = qimageFromMat(bgr).pixel(1, 1);
  EXPECT_EQ(qRed(c), 30);
  EXPECT_EQ(qBlue(c), 10);
  EXPECT_THROW(qimageFromMat(cv::Mat(2, 2, CV_32FC1)), std::exception);
}

}  // namespace
}  // namespace fslab::ui
