// ORB-SLAM3 settings export (core/calib/orbslam3_format.h): the file read as ORB-SLAM3's
// src/Settings.cc reads it (cv::FileStorage; every key it requires, of the type it
// requires; Stereo.T_c1_c2 as CV_32F), the cameras it describes projected through
// cv::fisheye (ORB-SLAM3's KannalaBrandt8 is cv::fisheye's model) against the rig's, and
// the relation against the rig's; then read back (KannalaBrandt8 and PinHole) and the
// hand-made files a reader must refuse.
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "core/calib/interop.h"
#include "core/util/atomic_file.h"
#include "tests/core/calib/projection_checks.h"
#include "tests/support/input_error.h"

namespace fslab {
namespace {
namespace fs = std::filesystem;
using testing::errorOf;
using testing::formatTestRig;
using testing::spreadOfDirections;
using testing::worstPixelDistance;
using testing::worstRigPixelDistance;

fs::path tmpDir() { return testing::testDir("orbslam3_format_test"); }

// What ORB-SLAM3 reads for camera i (1 or 2), as float as it holds it (Settings.cc:
// readCamera1 / readCamera2, which takes camera 2's k1..k4 from the Camera1 keys).
struct OrbCamera {
  std::vector<float> K, D;
};

OrbCamera readOrbCamera(const cv::FileStorage& f, int i) {
  const std::string c = "Camera" + std::to_string(i) + ".";
  OrbCamera o;
  for (const char* k : {"fx", "fy", "cx", "cy"}) {
    EXPECT_TRUE(f[c + k].isReal()) << c << k;
    o.K.push_back(static_cast<float>(f[c + k].real()));
  }
  for (const char* k : {"k1", "k2", "k3", "k4"}) o.D.push_back(static_cast<float>(f["Camera1." + std::string(k)].real()));
  return o;
}

bool orbProject(const OrbCamera& o, const Eigen::Vector3d& d, Eigen::Vector2d* px) {
  std::vector<cv::Point3d> in = {{d.x(), d.y(), d.z()}};
  std::vector<cv::Point2d> out;
  const cv::Matx33d K(o.K[0], 0, o.K[2], 0, o.K[1], o.K[3], 0, 0, 1);
  cv::fisheye::projectPoints(in, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Vec4d(o.D[0], o.D[1], o.D[2], o.D[3]));
  *px = Eigen::Vector2d(out[0].x, out[0].y);
  return true;
}

TEST(OrbSlam3Format, StereoSettingsAsOrbSlam3ReadsThem) {
  Rig rig = formatTestRig(ModelType::kKannalaBrandt);
  rig.cameras[1].model.coeffs = rig.cameras[0].model.coeffs;  // ORB-SLAM3 reads one set (see above)
  const fs::path p = tmpDir() / "stereo.yaml";
  std::vector<Warning> warnings;
  writeCalibrationFile(p, rig, CalibFileFormat::kOrbSlam3, &warnings);
  EXPECT_TRUE(warnings.empty());
  cv::FileStorage f(p.string(), cv::FileStorage::READ);
  ASSERT_TRUE(f.isOpened());
  EXPECT_EQ(f["Camera.type"].string(), "KannalaBrandt8");
  EXPECT_EQ(f["File.version"].string(), "1.0");
  // Settings.cc's required keys for a KannalaBrandt8 stereo run, with the types it asks for.
  for (const char* k : {"Camera1.overlappingBegin", "Camera1.overlappingEnd", "Camera2.overlappingBegin",
                        "Camera2.overlappingEnd", "Camera.width", "Camera.height", "Camera.fps", "Camera.RGB",
                        "ORBextractor.nFeatures", "ORBextractor.nLevels", "ORBextractor.iniThFAST",
                        "ORBextractor.minThFAST"}) {
    EXPECT_TRUE(f[k].isInt()) << k;
  }
  for (const char* k : {"Stereo.ThDepth", "ORBextractor.scaleFactor", "Viewer.KeyFrameSize", "Viewer.KeyFrameLineWidth",
                        "Viewer.GraphLineWidth", "Viewer.PointSize", "Viewer.CameraSize", "Viewer.CameraLineWidth",
                        "Viewer.ViewpointX", "Viewer.ViewpointY", "Viewer.ViewpointZ", "Viewer.ViewpointF"}) {
    EXPECT_TRUE(f[k].isReal()) << k;
  }
  EXPECT_EQ(static_cast<int>(f["Camera.width"]), 1280);
  EXPECT_EQ(static_cast<int>(f["Camera1.overlappingEnd"]), 1279);
  // Each camera: ORB-SLAM3's floats through cv::fisheye against the rig's model, in front
  // of the camera (cv::fisheye divides by z). Float rounding of fx ~ 420 is ~2e-5 px.
  for (int i = 1; i <= 2; ++i) {
    const CameraModel& m = rig.cameras[i - 1].model;
    const OrbCamera o = readOrbCamera(f, i);
    const double worst = worstPixelDistance(
        m, [&](const Eigen::Vector3d& d, Eigen::Vector2d* px) { return orbProject(o, d, px); },
        spreadOfDirections(m, 0.98, 89.0 * M_PI / 180.0));
    EXPECT_LT(worst, 1e-3) << "Camera" << i;
    RecordProperty("worst_camera" + std::to_string(i) + "_px", testing::pixelText(worst));
    // The doubles in the file are the rig's exactly.
    EXPECT_EQ(f["Camera" + std::to_string(i) + ".fx"].real(), m.fx);
    EXPECT_EQ(f["Camera" + std::to_string(i) + ".k3"].real(), m.coeffs[2]);
  }
  // T_c1_c2 = left_from_right, a 4x4 CV_32F as Converter::toSophus reads it.
  const cv::Mat T = f["Stereo.T_c1_c2"].mat();
  ASSERT_EQ(T.type(), CV_32F);
  ASSERT_EQ(T.rows, 4);
  ASSERT_EQ(T.cols, 4);
  const Eigen::Matrix3d world_from_right = rig.cameras[1].pose->orientation.toRotationMatrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(T.at<float>(r, c), world_from_right(r, c), 1e-7);
    EXPECT_NEAR(T.at<float>(r, 3), rig.cameras[1].pose->position(r), 1e-8);
  }
  EXPECT_EQ(T.at<float>(3, 3), 1.0f);
}

TEST(OrbSlam3Format, DifferentDistortionsAreAWarning) {
  const Rig rig = formatTestRig(ModelType::kKannalaBrandt);
  std::vector<Warning> warnings;
  writeCalibrationFile(tmpDir() / "differ.yaml", rig, CalibFileFormat::kOrbSlam3, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].code, "orbslam3_camera2_distortion");
  EXPECT_NE(warnings[0].message.find("left's distortion for right"), std::string::npos) << warnings[0].message;
  // The file still holds each camera's own.
  cv::FileStorage f((tmpDir() / "differ.yaml").string(), cv::FileStorage::READ);
  EXPECT_EQ(f["Camera2.k1"].real(), rig.cameras[1].model.coeffs[0]);
}

TEST(OrbSlam3Format, MonoEquidistantAndRefusals) {
  Rig mono = formatTestRig(ModelType::kEquidistant, 1);
  const fs::path p = tmpDir() / "mono.yaml";
  writeCalibrationFile(p, mono, CalibFileFormat::kOrbSlam3);
  cv::FileStorage f(p.string(), cv::FileStorage::READ);
  EXPECT_TRUE(f["Camera2.fx"].empty());
  EXPECT_TRUE(f["Stereo.T_c1_c2"].empty());
  const OrbCamera o = readOrbCamera(f, 1);
  EXPECT_EQ(o.D, (std::vector<float>{0, 0, 0, 0}));
  const double worst = worstPixelDistance(
      mono.cameras[0].model, [&](const Eigen::Vector3d& d, Eigen::Vector2d* px) { return orbProject(o, d, px); },
      spreadOfDirections(mono.cameras[0].model, 0.98, 89.0 * M_PI / 180.0));
  EXPECT_LT(worst, 1e-3);
  const Rig ds = formatTestRig(ModelType::kDoubleSphere);
  const std::string e = errorOf([&] { writeCalibrationFile(tmpDir() / "ds.yaml", ds, CalibFileFormat::kOrbSlam3); });
  EXPECT_NE(e.find("cameras[0].model (left): double_sphere has no ORB-SLAM3 KannalaBrandt8 form"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(tmpDir() / "ds.yaml"));
  Rig sizes = formatTestRig(ModelType::kKannalaBrandt);
  sizes.cameras[1].width = 640;
  EXPECT_NE(errorOf([&] { writeCalibrationFile(tmpDir() / "s.yaml", sizes, CalibFileFormat::kOrbSlam3); })
                .find("one Camera.width"),
            std::string::npos);
}

// Written and read back: every camera through both rigs, points at 2 m and at infinity.
// T_c1_c2 is float (~1e-8 relative), the intrinsics exact.
TEST(OrbSlam3Format, RoundTrip) {
  for (const auto& [what, rig] : {std::pair{"KannalaBrandt8 stereo", formatTestRig(ModelType::kKannalaBrandt)},
                                  {"KannalaBrandt8 mono", formatTestRig(ModelType::kKannalaBrandt, 1)},
                                  {"equidistant stereo", formatTestRig(ModelType::kEquidistant)},
                                  {"PinHole stereo", testing::pinholeTestRig()},
                                  {"PinHole mono", testing::pinholeTestRig(1)}}) {
    SCOPED_TRACE(what);
    const fs::path p = tmpDir() / "round_trip.yaml";
    writeCalibrationFile(p, rig, CalibFileFormat::kOrbSlam3);
    ASSERT_EQ(detectInputFormat(p), CalibFileFormat::kOrbSlam3);
    const Rig back = readCalibrationFile(p, CalibFileFormat::kOrbSlam3);
    ASSERT_EQ(back.cameras.size(), rig.cameras.size());
    for (size_t i = 0; i < rig.cameras.size(); ++i) {
      EXPECT_EQ(back.cameras[i].name, rig.cameras[i].name);
      EXPECT_EQ(back.cameras[i].width, 1280);
      EXPECT_EQ(back.cameras[i].height, 800);
      // Equidistant comes back as kannala_brandt with k = 0, the same mapping.
      EXPECT_LT(worstPixelDistance(rig.cameras[i].model, back.cameras[i].model, spreadOfDirections(rig.cameras[i].model)),
                1e-9);
    }
    for (double distance : {2.0, 0.0}) {
      const double worst = worstRigPixelDistance(rig, back, distance);
      EXPECT_LT(worst, 1e-4) << distance;
      RecordProperty(std::string(what) + " worst_rig_px_at_" + (distance > 0 ? "2m" : "infinity"), testing::pixelText(worst));
    }
  }
}

// A valid stereo file with `line` (a key's line, "Camera2.k1:" ...) replaced by `with`
// ("" deletes it); the reader's message.
std::string refusal(const std::string& key, const std::string& with, const Rig& rig = formatTestRig(ModelType::kKannalaBrandt)) {
  const fs::path good = tmpDir() / "good.yaml", bad = tmpDir() / "bad.yaml";
  writeCalibrationFile(good, rig, CalibFileFormat::kOrbSlam3);
  std::string text = readFile(good);
  const size_t at = text.find("\n" + key);
  EXPECT_NE(at, std::string::npos) << key;
  const size_t end = text.find('\n', at + 1);
  text.replace(at + 1, end - at - 1, with);
  writeFileAtomic(bad, text);
  return errorOf([&] { readCalibrationFile(bad, CalibFileFormat::kOrbSlam3); });
}

TEST(OrbSlam3Format, BadFilesAreRefusedNamingTheKey) {
  const std::string bad = (tmpDir() / "bad.yaml").string() + ": ";
  EXPECT_EQ(refusal("Camera2.k1:", ""), bad + "Camera2.k1: missing");
  EXPECT_EQ(refusal("Camera1.fy:", "Camera1.fy: \"four hundred\""), bad + "Camera1.fy: needs 1 numbers, got 0");
  EXPECT_EQ(refusal("Camera1.cx:", "Camera1.cx: .nan"), bad + "Camera1.cx: must be finite");
  EXPECT_EQ(refusal("Camera1.k2:", "Camera1.k2: .inf"), bad + "Camera1.k2: must be finite");
  EXPECT_EQ(refusal("Camera.type:", "Camera.type: \"Rectified\""), bad + "Camera.type: 'Rectified' is not read (KannalaBrandt8, PinHole)");
  EXPECT_EQ(refusal("Camera.type:", ""), bad + "Camera.type: missing (KannalaBrandt8 or PinHole)");
  EXPECT_EQ(refusal("Camera.type:", "Camera.type: 8"), bad + "Camera.type: must be a string (KannalaBrandt8 or PinHole)");
  EXPECT_EQ(refusal("Camera.width:", "Camera.width: 40000").find(bad + "Camera.width, Camera.height: 40000x800"), 0u);
  EXPECT_EQ(refusal("Camera.height:", "Camera.height: 0").find(bad + "Camera.width, Camera.height: 1280x0"), 0u);
  EXPECT_EQ(refusal("Camera.width:", "Camera.width: 1280.5").find(bad + "Camera.width, Camera.height:"), 0u);
  EXPECT_EQ(refusal("Camera.height:", ""), bad + "Camera.height: missing");
  EXPECT_EQ(refusal("  data:", "  data: [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0]"),
            bad + "Stereo.T_c1_c2: opencv-matrix of 4 x 4 x 1 needs 16 data, has 15");
  EXPECT_EQ(refusal("  data:", "  data: [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1]"),
            bad + "Stereo.T_c1_c2: the last row must be 0 0 0 1");
  EXPECT_EQ(refusal("  data:", "  data: [1, 0, 0, 0.1, 0, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]"),
            bad + "Stereo.T_c1_c2: not a rotation matrix");
  EXPECT_EQ(refusal("  dt:", "  dt: [f]").find(bad + "Stereo.T_c1_c2"), 0u);
  EXPECT_EQ(refusal("  data:", "  data: [1, 0, 0, \"x\", 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]").find(bad + "Stereo.T_c1_c2"), 0u);
  EXPECT_EQ(refusal("Camera1.fx:", "Camera.fx: 420.0"),
            bad + "Camera1.fx: missing (ORB-SLAM3 settings of File.version 1.0; the older Camera.fx layout is not read)");
  EXPECT_EQ(refusal("Camera1.fx:", "Camera1.fx: -420.0").find(bad + "fx"), 0u);
  // PinHole: a k3 other than 0 has no fslab form.
  EXPECT_EQ(refusal("Camera1.p2:", "Camera1.p2: 0.0\nCamera1.k3: 0.01", testing::pinholeTestRig()),
            bad + "Camera1.k3: 0.01: fslab's pinhole radial-tangential model (mei with xi = 0) has k1, k2, p1, p2 only");
  EXPECT_EQ(refusal("Camera1.p2:", "Camera1.p2: 0.0\nCamera1.k3: 0.0", testing::pinholeTestRig()), "");
  // Not a map at all.
  writeFileAtomic(tmpDir() / "bad.yaml", "%YAML:1.0\n---\n- 1\n- 2\n");
  EXPECT_EQ(errorOf([&] { readCalibrationFile(tmpDir() / "bad.yaml", CalibFileFormat::kOrbSlam3); }),
            bad + "cannot be parsed: line 3, column 1: the top level is a sequence, not a map");
}

}  // namespace
}  // namespace fslab
