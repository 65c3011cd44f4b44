// The calibration page driven through its widgets on real fisheye stereo images
// (tests/data/calib/ros_image_pipeline_pr439_fisheye_stereo, PROVENANCE.md there): the
// board is detected on the worker, a solve cancelled from its Cancel button leaves no
// result and a usable page, the next solve agrees with the ROS calibrator's K as the
// core test (calibrate_ros_test) compares it, the table has one row per view with the
// stereo outlier pair flagged, the summary has both rms figures, the uncertainty and the
// cross-validation, the views are tinted by the uncertainty beside the coverage, and the
// saved report is the one `fslab-cli calibrate` writes. Bad input (a corrupt image, no
// board anywhere, too few views) is a message naming the file or the problem.
// A screenshot of the page goes to the build folder (calibration_page.png).
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <QPushButton>
#include <QSignalSpy>
#include <QTest>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/calib/report.h"
#include "core/io/rig.h"
#include "ui/calibration/calibration_page.h"
#include "ui/calibration/calibration_settings.h"
#include "ui/calibration/calibration_views.h"
#include "ui/views/image_view.h"
#include "ui/common/job_controller.h"

namespace fslab::ui {
namespace {
namespace fs = std::filesystem;

constexpr int kTimeoutMs = 90000;
const fs::path kDir = fs::path(FSLAB_TEST_DATA_DIR) / "calib" / "ros_image_pipeline_pr439_fisheye_stereo";
const fs::path kOut = fs::path(FSLAB_BINARY_DIR) / "calibration_page_test";

// The first `n` pairs of the folder's 15 (0002, 0005, ...), sorted as the CLI sorts.
QStringList images(const char* camera, int n) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kDir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(std::string(camera) + "-", 0) == 0 && e.path().extension() == ".png") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  QStringList out;
  for (int i = 0; i < n && i < int(files.size()); ++i) out << QString::fromStdString(files[i].string());
  return out;
}

// The ROS calibrator's K (left.yaml, right.yaml), as calibrate_ros_test.cpp has them.
struct RosK {
  double fx, fy, cx, cy;
};
const RosK kRos[2] = {{290.738946, 290.825658, 399.936425, 273.618354},
                      {290.519306, 290.371639, 397.967038, 270.054928}};
// calibrate_ros_test asserts 2 px on f and c with the folder's 15 pairs. With the first
// 12 of them f stays within 2 px, but the principal point moves: PROVENANCE.md records
// 1-3 px between subsets, and kannala_brandt on 8-15-pair subsets of this folder (every
// view, each camera alone, as here) gave c up to 3.6 px from ROS's (right cx 401.59 with
// these 12). Hence 2 px on f and 4 px on c.
constexpr double kFocalTolPx = 2.0;
constexpr double kCentreTolPx = 4.0;
constexpr int kViews = 12;

void waitIdle(const CalibrationPage& page) {
  QTRY_VERIFY_WITH_TIMEOUT(!page.busy(), kTimeoutMs);
}

void setRosBoardAndModel(CalibrationPage* page) {
  page->settings()->setBoard(BoardSpec::parse("checkerboard:8x6:0.039"));
  // Like with like (calibrate_ros_test): each camera's own intrinsics kept in the stereo
  // step, as the ROS calibrator did; outliers dropped (none of these 12 views is one in a
  // camera's own fit, one pair is a stereo outlier).
  CalibOptions opt;
  opt.model = ModelType::kKannalaBrandt;
  opt.drop_outliers = true;
  opt.stereo_fix_intrinsics = true;
  page->settings()->setOptions(opt);
}

QPushButton* button(CalibrationPage& page, const char* name) {
  auto* b = page.findChild<QPushButton*>(name);
  EXPECT_NE(b, nullptr) << name;
  return b;
}

TEST(CalibrationPage, RealStereoPairsCalibrateLikeTheCoreAndCancelLeavesNoResult) {
  fs::create_directories(kOut);
  CalibrationPage page;
  page.resize(1700, 1000);
  page.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&page));
  QSignalSpy calibrated(&page, &CalibrationPage::calibrated);
  QSignalSpy saved(&page, &CalibrationPage::rigSaved);
  setRosBoardAndModel(&page);
  page.setImages(images("left", kViews), images("right", kViews));
  ASSERT_EQ(page.leftImages().size(), kViews);

  QTest::mouseClick(button(page, "detect"), Qt::LeftButton);
  EXPECT_TRUE(page.busy());
  waitIdle(page);
  ASSERT_NE(page.detection(), nullptr) << page.messageText().toStdString();
  EXPECT_TRUE(page.messageText().isEmpty()) << page.messageText().toStdString();
  EXPECT_EQ(page.viewTable()->rowCount(), kViews);
  EXPECT_EQ(int(page.detection()->data.views.size()), kViews);
  for (int c = 0; c < 2; ++c) {
    int found = 0;
    for (const auto& im : page.detection()->report.cameras[c]) found += im.found;
    EXPECT_GE(found, kViews * 8 / 10) << c;  // "most views", as the core test
  }
  // The selected view's 8 x 6 corners are drawn, and every view's board for the coverage.
  ASSERT_GE(page.currentView(), 0);
  EXPECT_EQ(page.imageView(0)->markers("view").size(), 48u);
  EXPECT_GE(page.imageView(0)->outlines("coverage").size(), size_t(kViews * 8 / 10));
  // These images show no dark border (the lens's circle covers the sensor), so no circle
  // is detected and none is drawn until the solve gives the model's field of view.
  EXPECT_FALSE(page.detection()->report.circles[0].has_value());
  EXPECT_TRUE(page.imageView(0)->imageCircle().isEmpty());

  // Cancel while the solve runs: no result, no signal, and the page works on. (Cancelled
  // right away: on an idle machine the whole solve can end between its first progress
  // report and a click that waits for it.)
  QTest::mouseClick(button(page, "calibrate"), Qt::LeftButton);
  ASSERT_TRUE(page.busy());
  ASSERT_TRUE(button(page, "cancel")->isEnabled());
  QTest::mouseClick(button(page, "cancel"), Qt::LeftButton);
  waitIdle(page);
  EXPECT_EQ(page.solve(), nullptr);
  EXPECT_EQ(calibrated.count(), 0);
  EXPECT_TRUE(page.statusText().contains("cancelled")) << page.statusText().toStdString();
  EXPECT_TRUE(page.messageText().isEmpty()) << page.messageText().toStdString();
  EXPECT_FALSE(button(page, "save")->isEnabled());
  EXPECT_TRUE(button(page, "calibrate")->isEnabled());

  QTest::mouseClick(button(page, "calibrate"), Qt::LeftButton);
  waitIdle(page);
  ASSERT_NE(page.solve(), nullptr) << page.messageText().toStdString();
  ASSERT_EQ(calibrated.count(), 1);
  const CalibResult& r = page.solve()->result;
  ASSERT_EQ(r.cameras.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    SCOPED_TRACE(c ? "right" : "left");
    const CameraModel& m = r.cameras[c].model;
    EXPECT_NEAR(m.fx, kRos[c].fx, kFocalTolPx);
    EXPECT_NEAR(m.fy, kRos[c].fy, kFocalTolPx);
    EXPECT_NEAR(m.cx, kRos[c].cx, kCentreTolPx);
    EXPECT_NEAR(m.cy, kRos[c].cy, kCentreTolPx);
    std::printf("%s: fx %.3f fy %.3f cx %.3f cy %.3f rms %.4f px (%d views)\n", c ? "right" : "left", m.fx, m.fy,
                m.cx, m.cy, r.cameras[c].rms_px, r.cameras[c].views_used);
  }
  // The signal carries the rig written.
  const Rig signalled = calibrated.at(0).at(0).value<Rig>();
  EXPECT_EQ(signalled.cameras.size(), 2u);
  EXPECT_DOUBLE_EQ(signalled.cameras[1].model.fx, r.cameras[1].model.fx);

  // One table row per view, each camera's rms where the board was found.
  ASSERT_EQ(page.viewTable()->rowCount(), kViews);
  int rms_cells = 0;
  for (int i = 0; i < kViews; ++i) {
    for (int col : {CalibrationViewTable::kLeftRms, CalibrationViewTable::kRightRms}) {
      rms_cells += !page.viewTable()->item(i, col)->text().isEmpty();
    }
  }
  EXPECT_EQ(rms_cells, int(r.views.size()));
  EXPECT_FALSE(page.imageView(1)->outlines("residuals").empty());
  EXPECT_FALSE(page.imageView(0)->imageCircle().isEmpty());

  // Saved: the rig as written and the report of fslab-cli calibrate.
  const fs::path rig_path = kOut / "rig.json", report_path = kOut / "report.json";
  fs::remove(rig_path);
  ASSERT_TRUE(page.save(QString::fromStdString(rig_path.string()), QString::fromStdString(report_path.string())))
      << page.messageText().toStdString();
  ASSERT_EQ(saved.count(), 1);
  EXPECT_EQ(saved.at(0).at(0).toString().toStdString(), rig_path.string());
  const Rig read = readRig(rig_path);
  EXPECT_NEAR(read.cameras[0].model.cx, r.cameras[0].model.cx, 1e-9);
  std::ifstream report_in(report_path);
  const nlohmann::json report = nlohmann::json::parse(report_in);
  EXPECT_EQ(report["format"], "fslab.report.v1");
  EXPECT_EQ(report["subcommand"], "calibrate");
  EXPECT_EQ(report["inputs"].size(), 2u * kViews);
  EXPECT_EQ(report["parameters"]["board"], "checkerboard:8x6:0.039");
  EXPECT_EQ(report["results"], calibResultsJson(page.detection()->data, r, page.solve()->rig,
                                                       &page.detection()->report));

  // No view of these 12 is an outlier in a camera's own fit; left-0035.png fits the stereo
  // relation at several px (the hand-held board moved between the two exposures): a stereo
  // outlier pair (with milder ones: 0002, 0005, 0014, 0020 tied at 2-4x their own fits),
  // named in the table (amber, both cameras' rms tied and alone) and the summary.
  EXPECT_TRUE(r.dropped_views.empty());
  const auto& outliers = r.stereo_outliers;
  ASSERT_NE(std::find(outliers.begin(), outliers.end(), "left-0035.png"), outliers.end());
  EXPECT_LE(outliers.size(), 5u);  // measured 5: with the intrinsics kept the relation absorbs less
  for (int i = 0; i < kViews; ++i) {
    const QString status = page.viewTable()->item(i, CalibrationViewTable::kStatus)->text();
    const std::string name = page.viewTable()->item(i, 0)->text().toStdString();
    const bool outlier = std::find(outliers.begin(), outliers.end(), name) != outliers.end();
    EXPECT_EQ(status.startsWith("stereo outlier"), outlier) << status.toStdString();
    if (outlier) {
      EXPECT_TRUE(status.contains("left") && status.contains("right") && status.contains("px tied"))
          << status.toStdString();
    }
  }
  // Both rms figures, labelled; the uncertainty at the angles; the cross-validation.
  const QString summary = page.summaryText();
  std::printf("summary:\n%s\n", summary.toStdString().c_str());
  EXPECT_EQ(summary.count("single-camera fit: rms"), 2) << summary.toStdString();
  EXPECT_TRUE(summary.contains(QString("rms %1 px, %2 views").arg(r.cameras[0].rms_px, 0, 'f', 3).arg(kViews)))
      << summary.toStdString();
  EXPECT_TRUE(summary.contains(QString("single-camera fit: rms %1 px").arg(r.cameras[1].single_rms_px, 0, 'f', 3)));
  EXPECT_EQ(summary.count("σ px: 0° "), 2) << summary.toStdString();
  EXPECT_EQ(summary.count("held-out rms"), 2) << summary.toStdString();
  EXPECT_TRUE(summary.contains("stereo outliers (not used for R, T): ")) << summary.toStdString();
  EXPECT_TRUE(summary.contains("left-0035.png")) << summary.toStdString();
  // The result's warnings in amber, as the CLI prints them; none here (the stereo step was
  // asked to keep each camera's intrinsics: nothing to warn about).
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_TRUE(page.warningsText().isEmpty()) << page.warningsText().toStdString();
  // The uncertainty beside the coverage: the view images tinted by sigma, the coverage
  // outlines still drawn over them, a colour scale; grey again when switched off.
  auto coloured = [](const QImage& im) {
    int n = 0;
    for (int y = 0; y < im.height(); y += 7) {
      for (int x = 0; x < im.width(); x += 7) {
        const QRgb p = im.pixel(x, y);
        n += qRed(p) != qGreen(p) || qGreen(p) != qBlue(p);
      }
    }
    return n;
  };
  for (int c = 0; c < 2; ++c) {
    EXPECT_GT(coloured(page.imageView(c)->image()), 1000) << c;
    EXPECT_GE(page.imageView(c)->outlines("coverage").size(), size_t(kViews * 8 / 10));
  }
  EXPECT_TRUE(page.uncertaintyLegend().contains("left")) << page.uncertaintyLegend().toStdString();
  page.setUncertaintyShown(false);
  EXPECT_EQ(coloured(page.imageView(0)->image()), 0);
  EXPECT_TRUE(page.uncertaintyLegend().isEmpty());
  page.setUncertaintyShown(true);
  EXPECT_GT(coloured(page.imageView(0)->image()), 1000);
  CalibResult marked = r;
  for (ViewResidual& v : marked.views) v.dropped = v.view == "left-0035.png";
  CalibrationViewTable table;
  table.setDetection(*page.detection());
  table.setResult(marked);
  for (int i = 0; i < table.rowCount(); ++i) {
    const QString status = table.item(i, CalibrationViewTable::kStatus)->text();
    EXPECT_EQ(status.startsWith("dropped: outlier"), table.item(i, 0)->text() == "left-0035.png")
        << status.toStdString();
  }

  page.viewTable()->selectRow(3);
  EXPECT_EQ(page.currentView(), 3);
  QCoreApplication::processEvents();
  const QString shot = QString::fromStdString((fs::path(FSLAB_BINARY_DIR) / "calibration_page.png").string());
  ASSERT_TRUE(page.grab().save(shot));

  // Solved again with the stereo step free to refine: the stereo outlier pair makes it keep
  // each camera's own fit after all (docs/calibration.md, step 8), and the page says so in
  // amber, as `fslab-cli calibrate` does.
  CalibOptions free_opt = page.settings()->options();
  free_opt.stereo_fix_intrinsics = false;
  page.settings()->setOptions(free_opt);
  QTest::mouseClick(button(page, "calibrate"), Qt::LeftButton);
  waitIdle(page);
  ASSERT_NE(page.solve(), nullptr) << page.messageText().toStdString();
  const CalibResult& again = page.solve()->result;
  ASSERT_FALSE(again.warnings.empty());
  EXPECT_FALSE(again.stereo_intrinsics_refined);
  for (const std::string& w : again.warnings)
    EXPECT_TRUE(page.warningsText().contains(QString::fromStdString(w))) << w;
  EXPECT_TRUE(page.warningsText().contains("keeps its own intrinsics")) << page.warningsText().toStdString();
}

// A folder of copies with one corrupt image; a folder of blank images; one view only.
TEST(CalibrationPage, BadInputIsAMessageNamingTheFileOrProblem) {
  const fs::path dir = kOut / "bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const QStringList left = images("left", 3), right = images("right", 3);
  QStringList bad_left, bad_right, blank_left, blank_right;
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 2; ++c) {
      const fs::path src = (c ? right : left)[i].toStdString();
      const fs::path dst = dir / src.filename();
      fs::copy_file(src, dst);
      (c ? bad_right : bad_left) << QString::fromStdString(dst.string());
      const fs::path blank = dir / ("blank-" + src.filename().string());
      cv::imwrite(blank.string(), cv::Mat(503, 800, CV_8UC1, cv::Scalar(90)));
      (c ? blank_right : blank_left) << QString::fromStdString(blank.string());
    }
  }
  const fs::path corrupt = dir / "left-9999.png";
  std::ofstream(corrupt) << "\x89PNG\r\n\x1a\n not really a png";
  bad_left << QString::fromStdString(corrupt.string());
  bad_right << right.front();

  CalibrationPage page;
  page.show();
  setRosBoardAndModel(&page);
  page.setImages(bad_left, bad_right);
  ASSERT_TRUE(page.detect());
  waitIdle(page);
  EXPECT_EQ(page.detection(), nullptr);
  EXPECT_TRUE(page.messageText().contains("left-9999.png")) << page.messageText().toStdString();

  page.setImages(blank_left, blank_right);
  ASSERT_TRUE(page.detect());
  waitIdle(page);
  EXPECT_EQ(page.detection(), nullptr);
  EXPECT_TRUE(page.messageText().contains("not found in any left image")) << page.messageText().toStdString();
  EXPECT_TRUE(page.messageText().contains("blank-left-0002.png")) << page.messageText().toStdString();

  // One view: detection works, the solve says how many views it needs.
  page.setImages(left.mid(0, 1), right.mid(0, 1));
  ASSERT_TRUE(page.detect());
  waitIdle(page);
  ASSERT_NE(page.detection(), nullptr) << page.messageText().toStdString();
  ASSERT_TRUE(page.calibrate());
  waitIdle(page);
  EXPECT_EQ(page.solve(), nullptr);
  EXPECT_TRUE(page.messageText().contains("at least 3 views")) << page.messageText().toStdString();
  EXPECT_TRUE(button(page, "calibrate")->isEnabled());
}

}  // namespace
}  // namespace fslab::ui
