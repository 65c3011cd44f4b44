// Import and export of other tools' calibration files: round trips through OpenCV
// FileStorage (YAML, XML), Kalibr camchain (pinhole-equi, omni-radtan, ds, eucm) and our
// rig; files as the tools write them; OCamCalib import against OCamCalib's own formulas;
// and `fslab-cli convert`.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include "core/calib/interop.h"
#include "core/camera/ocam_import.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "tests/core/calib/projection_checks.h"
#include "tests/support/input_error.h"

using fslab::testing::errorOf;

namespace fslab {
namespace {
namespace fs = std::filesystem;

fs::path tmpDir() {
  const fs::path d = fs::path(FSLAB_BINARY_DIR) / "tmp" / "interop_test";
  fs::create_directories(d);
  return d;
}

CameraModel model(ModelType t) {
  CameraModel m;
  m.type = t;
  m.fx = 561.195925927249, m.fy = 562.849402029712, m.cx = 621.282400272412, m.cy = 380.555455380889;
  switch (t) {
    case ModelType::kKannalaBrandt:
      m.coeffs = {-7.44253716539556e-05, -0.00702662033932424, 0.00737569823650885, -0.00342230256441771};
      break;
    case ModelType::kMei:
      m.xi = 1.2, m.coeffs = {-0.1, 0.02, 0.001, -0.0005};
      m.fx *= 2.2, m.fy *= 2.2;
      break;
    case ModelType::kDoubleSphere:
      m.xi = -0.18, m.alpha = 0.59;
      break;
    case ModelType::kEucm:
      m.alpha = 0.61, m.beta = 1.04;
      break;
    case ModelType::kEquidistant:  // no Kalibr form
    case ModelType::kEquisolid:
    case ModelType::kStereographic:
    case ModelType::kOrthographic:
    case ModelType::kPolynomial:
    case ModelType::kOcam:
      break;
  }
  m.max_fov_deg = 359.0;
  setFovFromImage(&m, 1280, 800);
  return m;
}

// A stereo rig as stereoCalibrate's R, T give it (world = left camera).
Rig stereoRig(ModelType t) {
  Rig rig;
  for (int c = 0; c < 2; ++c) {
    RigCamera cam;
    cam.name = c == 0 ? "left" : "right";
    cam.width = 1280, cam.height = 800;
    cam.model = model(t);
    if (c == 1) cam.model.cx += 57.7, cam.model.fx -= 0.8;
    setFovFromImage(&cam.model, 1280, 800);
    cam.pose = Pose();
    rig.cameras.push_back(cam);
  }
  Eigen::Matrix3d R;
  R << 0.9975587205950972, 0.06953016383322372, 0.006492709911733523, -0.06956823121068059,
      0.9975601387249519, 0.005833595226966235, -0.006071257768382089, -0.006271040135405457,
      0.9999619062167968;
  const Eigen::Vector3d T(-0.099402724724121, 0.00270812139265413, 0.00129330292472699);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R = svd.matrixU() * svd.matrixV().transpose();
  rig.cameras[1].pose->orientation = Eigen::Quaterniond(R.transpose());
  rig.cameras[1].pose->position = -(R.transpose() * T);
  return rig;
}

void expectSameRig(const Rig& a, const Rig& b, double tol = 1e-12) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (size_t c = 0; c < a.cameras.size(); ++c) {
    SCOPED_TRACE(a.cameras[c].name);
    const CameraModel &ma = a.cameras[c].model, &mb = b.cameras[c].model;
    EXPECT_EQ(a.cameras[c].name, b.cameras[c].name);
    EXPECT_EQ(a.cameras[c].width, b.cameras[c].width);
    EXPECT_EQ(a.cameras[c].height, b.cameras[c].height);
    EXPECT_EQ(ma.type, mb.type);
    for (auto [x, y] : {std::pair{ma.fx, mb.fx}, {ma.fy, mb.fy}, {ma.cx, mb.cx}, {ma.cy, mb.cy},
                        {ma.xi, mb.xi}, {ma.alpha, mb.alpha}, {ma.beta, mb.beta}}) {
      EXPECT_NEAR(x, y, tol * (1 + std::fabs(x)));
    }
    ASSERT_EQ(ma.coeffs.size(), mb.coeffs.size());
    for (size_t i = 0; i < ma.coeffs.size(); ++i) EXPECT_NEAR(ma.coeffs[i], mb.coeffs[i], tol);
    EXPECT_NEAR(ma.max_fov_deg, mb.max_fov_deg, 1e-6);
    ASSERT_TRUE(a.cameras[c].pose && b.cameras[c].pose);
    EXPECT_NEAR((a.cameras[c].pose->position - b.cameras[c].pose->position).norm(), 0.0, 1e-12);
    EXPECT_NEAR(a.cameras[c].pose->orientation.angularDistance(b.cameras[c].pose->orientation), 0.0, 1e-9);
  }
}

TEST(Interop, OpenCvRoundTrips) {
  for (ModelType t : {ModelType::kKannalaBrandt, ModelType::kMei}) {
    for (const char* ext : {".yaml", ".xml"}) {
      SCOPED_TRACE(std::string(modelTypeName(t)) + ext);
      const Rig rig = stereoRig(t);
      const fs::path p = tmpDir() / (std::string("stereo_") + std::string(modelTypeName(t)) + ext);
      EXPECT_EQ(outputFormatFor(p), CalibFileFormat::kOpenCv);
      writeCalibrationFile(p, rig, CalibFileFormat::kOpenCv);
      EXPECT_EQ(detectInputFormat(p), CalibFileFormat::kOpenCv);
      expectSameRig(rig, readCalibrationFile(p, CalibFileFormat::kOpenCv));
      // Mono.
      Rig mono = rig;
      mono.cameras.resize(1);
      writeCalibrationFile(p, mono, CalibFileFormat::kOpenCv);
      expectSameRig(mono, readCalibrationFile(p, CalibFileFormat::kOpenCv));
    }
  }
}

TEST(Interop, ReadsOpenCvStereoCalibrateOutput) {
  // Saved the way an OpenCV program saves cv::fisheye::stereoCalibrate's outputs.
  const Rig rig = stereoRig(ModelType::kKannalaBrandt);
  const fs::path p = tmpDir() / "opencv_written.yml";
  {
    cv::FileStorage f(p.string(), cv::FileStorage::WRITE);
    const CameraModel &l = rig.cameras[0].model, &r = rig.cameras[1].model;
    f << "image_width" << 1280 << "image_height" << 800;
    f << "K1" << cv::Matx33d(l.fx, 0, l.cx, 0, l.fy, l.cy, 0, 0, 1);
    f << "D1" << cv::Vec4d(l.coeffs[0], l.coeffs[1], l.coeffs[2], l.coeffs[3]);
    f << "K2" << cv::Matx33d(r.fx, 0, r.cx, 0, r.fy, r.cy, 0, 0, 1);
    f << "D2" << cv::Vec4d(r.coeffs[0], r.coeffs[1], r.coeffs[2], r.coeffs[3]);
    const Eigen::Matrix3d R = rig.cameras[1].pose->orientation.toRotationMatrix().transpose();
    const Eigen::Vector3d T = -(R * rig.cameras[1].pose->position);
    f << "R" << cv::Matx33d(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
    f << "T" << cv::Vec3d(T.x(), T.y(), T.z());
  }
  const Rig back = readCalibrationFile(p, detectInputFormat(p));
  expectSameRig(rig, back);
  EXPECT_GT(back.cameras[1].pose->position.x(), 0.09);  // right camera toward +x
}

TEST(Interop, KalibrRoundTripsEveryModel) {
  for (ModelType t : {ModelType::kKannalaBrandt, ModelType::kMei, ModelType::kDoubleSphere, ModelType::kEucm}) {
    SCOPED_TRACE(std::string(modelTypeName(t)));
    const Rig rig = stereoRig(t);
    const fs::path p = tmpDir() / (std::string(modelTypeName(t)) + "-camchain.yaml");
    EXPECT_EQ(outputFormatFor(p), CalibFileFormat::kKalibr);
    writeCalibrationFile(p, rig, CalibFileFormat::kKalibr);
    EXPECT_EQ(detectInputFormat(p), CalibFileFormat::kKalibr);
    expectSameRig(rig, readCalibrationFile(p, CalibFileFormat::kKalibr), 1e-15);
  }
}

TEST(Interop, ReadsKalibrCamchain) {
  // As Kalibr writes it (PyYAML layout: the rows of T_cn_cnm1 at the key's indentation;
  // ds-none and eucm-none): T_cn_cnm1 maps
  // cam0 points into cam1, so cam1's centre in cam0 is -R^T t.
  const fs::path p = tmpDir() / "kalibr-camchain.yaml";
  writeFileAtomic(p,
                  "cam0:\n"
                  "  cam_overlaps: [1]\n"
                  "  camera_model: ds\n"
                  "  distortion_coeffs: []\n"
                  "  distortion_model: none\n"
                  "  intrinsics: [-0.2, 0.58, 350.1, 350.3, 640.2, 401.7]\n"
                  "  resolution: [1280, 800]\n"
                  "  rostopic: /cam0/image_raw\n"
                  "cam1:\n"
                  "  T_cn_cnm1:\n"
                  "  - [0.99995000041666526, -0.0099998333341666645, 0.0, -0.1100]\n"
                  "  - [0.0099998333341666645, 0.99995000041666526, 0.0, 0.0005]\n"
                  "  - [0.0, 0.0, 1.0, 0.0020]\n"
                  "  - [0.0, 0.0, 0.0, 1.0]\n"
                  "  cam_overlaps: [0]\n"
                  "  camera_model: eucm\n"
                  "  distortion_coeffs: []\n"
                  "  distortion_model: none\n"
                  "  intrinsics: [0.6, 1.1, 351.0, 350.0, 639.0, 399.0]\n"
                  "  resolution: [1280, 800]\n"
                  "  rostopic: /cam1/image_raw\n");
  const Rig rig = readCalibrationFile(p, detectInputFormat(p));
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_EQ(rig.cameras[0].model.type, ModelType::kDoubleSphere);
  EXPECT_DOUBLE_EQ(rig.cameras[0].model.xi, -0.2);
  EXPECT_DOUBLE_EQ(rig.cameras[0].model.alpha, 0.58);
  EXPECT_DOUBLE_EQ(rig.cameras[0].model.cx, 640.2);
  EXPECT_EQ(rig.cameras[1].model.type, ModelType::kEucm);
  EXPECT_DOUBLE_EQ(rig.cameras[1].model.beta, 1.1);
  EXPECT_NEAR(rig.cameras[1].pose->position.x(), 0.11, 2e-3);
  EXPECT_GT(rig.cameras[0].model.max_fov_deg, 150.0);
}

// Kalibr's own files (tests/data/kalibr, PROVENANCE.md): camchain-imucam with T_cam_imu
// and timeshift_cam_imu beside the camera keys, three omni-radtan cameras chained by
// T_cn_cnm1, a double-sphere camera alone. Every number against the file's own, read with
// yaml-cpp's node API: intrinsics in Kalibr's order, camera n's pose the chain of the
// inverses of T_cn_cnm1 (world = cam0).
TEST(Interop, ReadsKalibrFilesAsKalibrWritesThem) {
  const fs::path dir = fs::path(FSLAB_TEST_DATA_DIR) / "kalibr";
  for (const char* name : {"camchain-imucam-pinhole-equidistant.yaml", "camchain-omni-radtan-3cams.yaml",
                           "camchain-ds-mono.yaml"}) {
    SCOPED_TRACE(name);
    const fs::path p = dir / name;
    ASSERT_EQ(detectInputFormat(p), CalibFileFormat::kKalibr);
    const Rig rig = readCalibrationFile(p, CalibFileFormat::kKalibr);
    const YAML::Node file = YAML::LoadFile(p.string());
    ASSERT_EQ(rig.cameras.size(), file.size());
    Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
    for (size_t i = 0; i < rig.cameras.size(); ++i) {
      const YAML::Node cam = file["cam" + std::to_string(i)];
      const CameraModel& m = rig.cameras[i].model;
      const auto intrinsics = cam["intrinsics"].as<std::vector<double>>();
      const std::string kind = cam["camera_model"].as<std::string>();
      const size_t k = kind == "pinhole" ? 0 : kind == "omni" ? 1 : 2;  // where fu starts
      EXPECT_EQ(m.type, k == 0 ? ModelType::kKannalaBrandt : k == 1 ? ModelType::kMei : ModelType::kDoubleSphere);
      EXPECT_EQ(m.fx, intrinsics[k]);
      EXPECT_EQ(m.fy, intrinsics[k + 1]);
      EXPECT_EQ(m.cx, intrinsics[k + 2]);
      EXPECT_EQ(m.cy, intrinsics[k + 3]);
      if (k >= 1) { EXPECT_EQ(m.xi, intrinsics[0]); }
      if (k == 2) { EXPECT_EQ(m.alpha, intrinsics[1]); }
      EXPECT_EQ(m.coeffs, k == 2 ? std::vector<double>() : cam["distortion_coeffs"].as<std::vector<double>>());
      EXPECT_EQ(rig.cameras[i].width, cam["resolution"][0].as<int>());
      EXPECT_EQ(rig.cameras[i].height, cam["resolution"][1].as<int>());
      EXPECT_GT(m.max_fov_deg, 150.0);
      if (i > 0) {
        Eigen::Matrix4d cur_from_prev;
        for (int r = 0; r < 4; ++r) {
          for (int c = 0; c < 4; ++c) cur_from_prev(r, c) = cam["T_cn_cnm1"][r][c].as<double>();
        }
        world_from_cam = world_from_cam * Eigen::Isometry3d(cur_from_prev).inverse();
      }
      ASSERT_TRUE(rig.cameras[i].pose.has_value());
      EXPECT_LT((rig.cameras[i].pose->position - world_from_cam.translation()).norm(), 1e-15);
      EXPECT_LT(rig.cameras[i].pose->orientation.angularDistance(Eigen::Quaterniond(world_from_cam.linear())), 1e-12);
    }
  }
  EXPECT_EQ(readCalibrationFile(dir / "camchain-omni-radtan-3cams.yaml", CalibFileFormat::kKalibr).cameras[2].name,
            "cam2");
}

// Kalibr files that are almost right: each message names the file and the key (or the
// line, for YAML that does not parse).
TEST(Interop, KalibrErrorsNameTheFileAndKey) {
  const std::string good = readFile(fs::path(FSLAB_TEST_DATA_DIR) / "kalibr" / "camchain-omni-radtan-3cams.yaml");
  auto errorReading = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const fs::path p = tmpDir() / name;
    writeFileAtomic(p, text);
    return std::make_pair(p.string(), fslab::testing::errorOf([&] { readCalibrationFile(p, CalibFileFormat::kKalibr); }));
  };
  // cam1's T_cn_cnm1 without its last row.
  auto [p, e] = errorReading("short-T-camchain.yaml", "  - [0.0, 0.0, 0.0, 1.0]\n  cam_overlaps: [0, 2]",
                             "  cam_overlaps: [0, 2]");
  EXPECT_EQ(e, p + ": cam1.T_cn_cnm1: needs 16 numbers, got 12");
  std::tie(p, e) = errorReading("no-intrinsics-camchain.yaml", "  intrinsics: [1.7257", "  intrinsic: [1.7257");
  EXPECT_EQ(e, p + ": cam0.intrinsics: missing");
  std::tie(p, e) = errorReading("fov-camchain.yaml", "  distortion_model: radtan\n  intrinsics: [1.739",
                                "  distortion_model: fov\n  intrinsics: [1.739");
  EXPECT_EQ(e, p + ": cam1.camera_model: omni-fov is not supported (pinhole-equidistant, omni-radtan, ds-none, eucm-none)");
  std::tie(p, e) = errorReading("word-camchain.yaml", "[-0.2766869612186657,", "[minus,");
  EXPECT_EQ(e, p + ": cam0.distortion_coeffs: needs 4 numbers, got 3");
  // A row of T_cn_cnm1 one space in: a YAML error, with its line.
  std::tie(p, e) = errorReading("indent-camchain.yaml", "  - [0.0, 0.0, 0.0, 1.0]\n  cam_overlaps: [0, 2]",
                                "  - [0.0, 0.0, 0.0, 1.0]\n   cam_overlaps: [0, 2]");
  EXPECT_EQ(e.rfind(p + ": cannot be parsed: line 15, column ", 0), 0u) << e;
  // Rows indented below the key, as other YAML writers put them, read the same.
  std::string text = good;
  for (size_t at = 0; (at = text.find("\n  - [", at)) != std::string::npos; at += 4) text.insert(at + 1, "  ");
  const fs::path indented = tmpDir() / "indented-camchain.yaml";
  writeFileAtomic(indented, text);
  const Rig a = readCalibrationFile(indented, CalibFileFormat::kKalibr);
  const Rig b = readCalibrationFile(fs::path(FSLAB_TEST_DATA_DIR) / "kalibr" / "camchain-omni-radtan-3cams.yaml",
                                    CalibFileFormat::kKalibr);
  EXPECT_EQ(rigToJson(a), rigToJson(b));
}

// Image sizes are checked as read, before they become ints: a negative or huge Kalibr
// resolution was std::bad_alloc, an OpenCV image_width of 1e20 a negative image_size.
TEST(Interop, ImageSizesBeyondTheLimitsAreRefused) {
  auto kalibr = [](const std::string& resolution) {
    const fs::path p = tmpDir() / "size-camchain.yaml";
    writeFileAtomic(p,
                    "cam0:\n"
                    "  camera_model: pinhole\n"
                    "  distortion_coeffs: [0.01, 0.0, 0.0, 0.0]\n"
                    "  distortion_model: equidistant\n"
                    "  intrinsics: [350.0, 350.0, 640.0, 480.0]\n"
                    "  resolution: " + resolution + "\n");
    return std::make_pair(p, fslab::testing::errorOf([&] { readCalibrationFile(p, CalibFileFormat::kKalibr); }));
  };
  auto [p, e] = kalibr("[-1280, 960]");
  EXPECT_EQ(e, p.string() + ": cam0.resolution: -1280x960 px: width and height must be >= 1");
  std::tie(p, e) = kalibr("[3e9, 960]");
  EXPECT_EQ(e, p.string() + ": cam0.resolution: 3000000000x960 px: more than the limit of 32768 px a side");
  std::tie(p, e) = kalibr("[1280.5, 960]");
  EXPECT_EQ(e, p.string() + ": cam0.resolution: 1280.5x960 px: width and height must be whole numbers");
  std::tie(p, e) = kalibr("[1280, 960]");
  EXPECT_EQ(e, "");

  const fs::path cv_file = tmpDir() / "size-opencv.yml";
  writeFileAtomic(cv_file, "%YAML:1.0\n---\nimage_width: 1.0e+20\nimage_height: 800\n");
  EXPECT_EQ(fslab::testing::errorOf([&] { readCalibrationFile(cv_file, CalibFileFormat::kOpenCv); }),
            cv_file.string() + ": image_width, image_height: 1e+20x800 px: more than the limit of 32768 px a side");
  writeFileAtomic(cv_file, "%YAML:1.0\n---\nimage_size: [20000, 20000]\n");
  EXPECT_EQ(fslab::testing::errorOf([&] { readCalibrationFile(cv_file, CalibFileFormat::kOpenCv); }),
            cv_file.string() + ": image_size: 20000x20000 px = 400000000 pixels, more than the limit of 100000000");
}

// What OpenCV's FileStorage throws or crashes on is an InputError naming the file
// (docs/fuzzing.md, "Findings"): a top level that is not a map (operator[] asserts),
// std::length_error from inside FileStorage::open, an opencv-matrix whose rows x cols
// cv::read would allocate unchecked or whose data do not fill it, and NUL bytes, on which
// OpenCV 4.6's XML parser dereferences NULL.
TEST(Interop, FileStorageFailuresNameTheFile) {
  auto errorReading = [](const std::string& name, const std::string& text, CalibFileFormat format) {
    const fs::path p = tmpDir() / name;
    writeFileAtomic(p, text);
    return std::make_pair(p.string(), fslab::testing::errorOf([&] { readCalibrationFile(p, format); }));
  };
  auto [p, e] = errorReading("seq-camchain.yaml", "- [1, 2]\n- 3\n", CalibFileFormat::kKalibr);
  EXPECT_EQ(e.rfind(p + ": cannot be parsed: ", 0), 0u) << e;
  std::tie(p, e) = errorReading("seq.yaml", "%YAML:1.0\n---\n- [1, 2]\n", CalibFileFormat::kOpenCv);
  EXPECT_EQ(e.rfind(p + ": cannot be parsed: ", 0), 0u) << e;
  // The fuzzer's input of row 8: std::length_error (basic_string::_M_create) inside open.
  std::tie(p, e) = errorReading("mangled-camchain.yaml",
                                "cam0:\n  cam_overlaps: [1, 2]\n  camera_model: pinhole\n  \n  T_cn_cnm1:\n"
                                "    - [1.0, 0.0, 0.0, -0.12]\n    - [0.0, 1.0, 0.0, 0.0]\n"
                                "    - [0.0, 0.0, 1.0, 0.0]\n    - [0.0, 0.0, 0.0, 1.0]\n"
                                "  cam_overlaps: [0]\n  camera_model: omni\n"
                                "  distortion_coeffs: [-0.1, 0.02, 0.001, -0.0005]\n  distortion_model: radtan\n"
                                "  indrinsics: [1.2, 700.0, 700.0, 320.0, 240.0]\n  : pinhole\n"
                                "  distortion_coef300, 300, 320, 240]\n  resolution: [640, 480]\n",
                                CalibFileFormat::kKalibr);
  EXPECT_EQ(e.rfind(p + ": ", 0), 0u) << e;

  const std::string head = "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n";
  auto matrix = [&](const std::string& rows, const std::string& dt, const std::string& data) {
    return head + "K: !!opencv-matrix\n   rows: " + rows + "\n   cols: 3\n   dt: " + dt + "\n   data: " + data +
           "\nD: [0.01, 0.0, 0.0, 0.0]\n";
  };
  const std::string k = "[700., 0., 320., 0., 700., 240., 0., 0., 1.]";
  std::tie(p, e) = errorReading("huge.yaml", matrix("2000000000", "d", k), CalibFileFormat::kOpenCv);
  EXPECT_EQ(e, p + ": K: opencv-matrix of 2000000000 x 3 x 1 = 6000000000 values, more than the limit of 16777216");
  std::tie(p, e) = errorReading("short.yaml", matrix("3", "d", "[700., 0., 320.]"), CalibFileFormat::kOpenCv);
  EXPECT_EQ(e, p + ": K: opencv-matrix of 3 x 3 x 1 needs 9 data, has 3");
  std::tie(p, e) = errorReading("two-channels.yaml", matrix("3", "\"2d\"", k), CalibFileFormat::kOpenCv);
  EXPECT_EQ(e, p + ": K: opencv-matrix of 3 x 3 x 2 needs 18 data, has 9");
  std::tie(p, e) = errorReading("not-numbers.yaml", matrix("3", "d", "[a, b, c, d, e, f, g, h, i]"),
                                CalibFileFormat::kOpenCv);
  EXPECT_EQ(e.rfind(p + ": K: ", 0), 0u) << e;
  std::tie(p, e) = errorReading("no-rows.yaml", head + "K: !!opencv-matrix\n   dt: d\n   data: " + k + "\n",
                                CalibFileFormat::kOpenCv);
  EXPECT_EQ(e, p + ": K: an opencv-matrix needs rows and cols, whole numbers");
  std::tie(p, e) = errorReading("good.yaml", matrix("3", "d", k), CalibFileFormat::kOpenCv);
  EXPECT_EQ(e, "");  // the same file, well formed, reads

  std::tie(p, e) = errorReading("nul.xml", "<?xml version=" + std::string(3, '\0') + "\"1.0\"?>\n<opencv_storage>\n",
                                CalibFileFormat::kOpenCv);
  EXPECT_EQ(e, p + ": holds a NUL byte (byte 14): not a YAML, XML or JSON text file");
}

TEST(Interop, ModelsWithoutAFormAreRejected) {
  Rig rig = stereoRig(ModelType::kKannalaBrandt);
  rig.cameras[0].model.type = ModelType::kPolynomial;
  rig.cameras[0].model.coeffs = {1.0, 0.0, -0.02};
  EXPECT_THROW(writeCalibrationFile(tmpDir() / "x.yaml", rig, CalibFileFormat::kOpenCv), InputError);
  EXPECT_THROW(writeCalibrationFile(tmpDir() / "x-camchain.yaml", rig, CalibFileFormat::kKalibr), InputError);
  EXPECT_FALSE(fs::exists(tmpDir() / "x.yaml"));
  EXPECT_THROW(outputFormatFor("calib_results.txt"), InputError);
}

// OCamCalib's cam2world and world2cam, written from the toolbox's documented formulas
// (PROVENANCE.md of the sample), in OCam's frame: x = row, y = column, z = pol(rho).
struct Ocam {
  std::vector<double> pol, invpol;
  double xc, yc, c, d, e;
  Eigen::Vector3d cam2world(double row, double col) const {
    const double inv_det = 1.0 / (c - d * e);
    const double xp = inv_det * ((row - xc) - d * (col - yc));
    const double yp = inv_det * (-e * (row - xc) + c * (col - yc));
    const double rho = std::hypot(xp, yp);
    double z = 0.0;
    for (size_t i = pol.size(); i-- > 0;) z = z * rho + pol[i];
    return Eigen::Vector3d(xp, yp, z).normalized();
  }
  Eigen::Vector2d world2cam(const Eigen::Vector3d& p) const {  // (row, col)
    const double norm = std::hypot(p.x(), p.y());
    const double theta = std::atan(p.z() / norm);
    double rho = 0.0;
    for (size_t i = invpol.size(); i-- > 0;) rho = rho * theta + invpol[i];
    const double u = p.x() / norm * rho, v = p.y() / norm * rho;
    return Eigen::Vector2d(u * c + v * d + xc, u * e + v + yc);
  }
};

TEST(Interop, OcamImportMatchesOcamCalibFormulas) {
  const fs::path p = fs::path(FSLAB_TEST_DATA_DIR) / "ocamcalib_fisheye_sample" / "calib_results_fisheye.txt";
  ASSERT_EQ(detectInputFormat(p), CalibFileFormat::kOcam);
  const Rig rig = readCalibrationFile(p, CalibFileFormat::kOcam);
  ASSERT_EQ(rig.cameras.size(), 1u);
  const CameraModel& m = rig.cameras[0].model;
  EXPECT_EQ(m.type, ModelType::kOcam);
  EXPECT_EQ(rig.cameras[0].width, 1024);
  EXPECT_EQ(rig.cameras[0].height, 768);
  const Ocam ocam{{-5.517655e+002, 0.000000e+000, 8.372454e-004, -6.474789e-007, 1.235631e-009},
                  {730.949123, 315.876984, -177.960849, -352.468231, -678.144608, -615.917273, -262.086205, -42.961956},
                  381.777786, 505.480427, 1.0, 0.0, 0.0};
  int checked = 0;
  double worst_ray = 0.0, worst_pixel = 0.0;
  for (int row = 20; row < 768; row += 40) {
    for (int col = 20; col < 1024; col += 40) {
      const Eigen::Vector3d o = ocam.cam2world(row, col);
      const Eigen::Vector3d ours_expected(o.y(), o.x(), -o.z());  // ours = (y, x, -z) of OCam
      Eigen::Vector3d ray;
      if (!m.unproject(Eigen::Vector2d(col, row), &ray)) continue;
      ++checked;
      // The ray difference in pixels: project OCam's ray with our model.
      Eigen::Vector2d px;
      ASSERT_TRUE(m.project(ours_expected, &px));
      worst_ray = std::max(worst_ray, (px - Eigen::Vector2d(col, row)).norm());
      EXPECT_NEAR(ray.dot(ours_expected), 1.0, 1e-12);
      // world2cam of that ray against our projection.
      const Eigen::Vector2d rc = ocam.world2cam(o);
      Eigen::Vector2d ours_px;
      ASSERT_TRUE(m.project(ray, &ours_px));
      worst_pixel = std::max(worst_pixel, (ours_px - Eigen::Vector2d(rc.y(), rc.x())).norm());
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_LT(worst_ray, 0.01);
  EXPECT_LT(worst_pixel, 0.01);
  RecordProperty("worst_world2cam_px", std::to_string(worst_pixel));
  // And on to our rig file.
  const fs::path out = tmpDir() / "ocam_rig.json";
  writeCalibrationFile(out, rig, CalibFileFormat::kRig);
  expectSameRig(rig, readCalibrationFile(out, CalibFileFormat::kRig), 1e-15);
}

// The OpenCV file's K, D (and xi) through OpenCV's own projection, cv::fisheye or
// cv::omnidir, against the rig that was written, both cameras; and the Kalibr file read
// back projects as the rig.
TEST(Interop, OpenCvAndKalibrFilesProjectAsTheirPeers) {
  for (ModelType t : {ModelType::kKannalaBrandt, ModelType::kMei}) {
    SCOPED_TRACE(std::string(modelTypeName(t)));
    const Rig rig = stereoRig(t);
    const fs::path p = tmpDir() / (std::string("peer_") + std::string(modelTypeName(t)) + ".xml");
    writeCalibrationFile(p, rig, CalibFileFormat::kOpenCv);
    cv::FileStorage f(p.string(), cv::FileStorage::READ);
    for (int c = 0; c < 2; ++c) {
      cv::Matx33d K;
      cv::Mat D;
      f[c == 0 ? "K1" : "K2"] >> K;
      f[c == 0 ? "D1" : "D2"] >> D;
      const double xi = t == ModelType::kMei ? static_cast<double>(f[c == 0 ? "xi1" : "xi2"]) : 0.0;
      const CameraModel& m = rig.cameras[c].model;
      auto opencv = [&](const Eigen::Vector3d& d, Eigen::Vector2d* px) {
        std::vector<cv::Point3d> in = {{d.x(), d.y(), d.z()}};
        std::vector<cv::Point2d> out;
        if (t == ModelType::kKannalaBrandt) {
          cv::fisheye::projectPoints(in, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
        } else {
          cv::omnidir::projectPoints(in, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, xi, D);
        }
        *px = Eigen::Vector2d(out[0].x, out[0].y);
        return true;
      };
      // cv::fisheye divides by z: in front of the camera only.
      const double max_theta = t == ModelType::kKannalaBrandt ? 89.0 * M_PI / 180.0 : M_PI;
      EXPECT_LT(fslab::testing::worstPixelDistance(m, opencv, fslab::testing::spreadOfDirections(m, 0.98, max_theta)),
                1e-9) << c;
    }
  }
  for (ModelType t : {ModelType::kKannalaBrandt, ModelType::kMei, ModelType::kDoubleSphere, ModelType::kEucm}) {
    const Rig rig = stereoRig(t);
    const fs::path p = tmpDir() / (std::string("peer_") + std::string(modelTypeName(t)) + "-camchain.yaml");
    writeCalibrationFile(p, rig, CalibFileFormat::kKalibr);
    const Rig back = readCalibrationFile(p, CalibFileFormat::kKalibr);
    for (int c = 0; c < 2; ++c) {
      const CameraModel& m = rig.cameras[c].model;
      EXPECT_LT(fslab::testing::worstPixelDistance(m, back.cameras[c].model, fslab::testing::spreadOfDirections(m)), 1e-9);
    }
  }
}

TEST(Interop, FormatNamesAndDetection) {
  for (const char* name : {"rig", "opencv", "kalibr", "ocam", "ros", "mrcal", "orbslam3", "basalt", "colmap"}) {
    const auto f = formatFromName(name);
    ASSERT_TRUE(f) << name;
    EXPECT_EQ(formatName(*f), name);
  }
  EXPECT_FALSE(formatFromName("camchain"));
  EXPECT_EQ(formatNames(false), "rig, opencv, kalibr, ocam, ros, mrcal, orbslam3, basalt, colmap");
  EXPECT_EQ(formatNames(true), "rig, opencv, kalibr, ros, mrcal, orbslam3, basalt, colmap");
  const fs::path d = tmpDir();
  const fs::path ros = fs::path(FSLAB_TEST_DATA_DIR) / "calib" / "ros_image_pipeline_pr439_fisheye_stereo" / "left.yaml";
  // By content where the extension does not say.
  writeFileAtomic(d / "camera_info", readFile(ros));
  EXPECT_EQ(detectInputFormat(d / "camera_info"), CalibFileFormat::kRos);
  writeFileAtomic(d / "model", "# a model\n{\n 'lensmodel': 'LENSMODEL_STEREOGRAPHIC',\n 'intrinsics': [1, 1, 0, 0],\n}\n");
  EXPECT_EQ(detectInputFormat(d / "model"), CalibFileFormat::kMrcal);
  writeCalibrationFile(d / "rig_no_ext", stereoRig(ModelType::kKannalaBrandt), CalibFileFormat::kRig);
  EXPECT_EQ(detectInputFormat(d / "rig_no_ext"), CalibFileFormat::kRig);
  writeCalibrationFile(d / "chain_no_ext", stereoRig(ModelType::kKannalaBrandt), CalibFileFormat::kKalibr);
  EXPECT_EQ(detectInputFormat(d / "chain_no_ext"), CalibFileFormat::kKalibr);
  writeFileAtomic(d / "mystery", "hello\n");
  EXPECT_NE(errorOf([&] { detectInputFormat(d / "mystery"); }).find("--in-format"), std::string::npos);
  // ORB-SLAM3, basalt and COLMAP files by their content, with and without the extension
  // that would make them a neighbour's (OpenCV YAML, rig JSON, OCamCalib .txt).
  const Rig rig = stereoRig(ModelType::kKannalaBrandt);
  EXPECT_EQ(outputFormatFor(d / "cameras.txt"), CalibFileFormat::kColmap);
  EXPECT_EQ(outputFormatFor(d / "x.cameramodel"), CalibFileFormat::kMrcal);
  for (auto [file, format] : {std::pair{"orb.yaml", CalibFileFormat::kOrbSlam3}, {"orb", CalibFileFormat::kOrbSlam3},
                              {"basalt.json", CalibFileFormat::kBasalt}, {"basalt", CalibFileFormat::kBasalt},
                              {"cameras.txt", CalibFileFormat::kColmap}, {"cameras", CalibFileFormat::kColmap}}) {
    writeCalibrationFile(d / file, rig, format);
    EXPECT_EQ(detectInputFormat(d / file), format) << file;
  }
}

TEST(Interop, SelectCamerasNamesTheChoices) {
  const Rig rig = stereoRig(ModelType::kKannalaBrandt);
  EXPECT_EQ(selectCameras(rig, "", CalibFileFormat::kKalibr).cameras.size(), 2u);
  EXPECT_EQ(selectCameras(rig, "right", CalibFileFormat::kRos).cameras[0].name, "right");
  EXPECT_EQ(selectCameras(rig, "right", CalibFileFormat::kRos).cameras[0].pose->position, rig.cameras[1].pose->position);
  std::string e = errorOf([&] { selectCameras(rig, "", CalibFileFormat::kMrcal); });
  EXPECT_NE(e.find("--camera: a mrcal file"), std::string::npos) << e;
  EXPECT_NE(e.find("holds one camera, the rig has 2 (left, right)"), std::string::npos) << e;
  e = errorOf([&] { selectCameras(rig, "middle", CalibFileFormat::kColmap); });
  EXPECT_EQ(e, "--camera: no camera 'middle' in the rig (left, right)");
  Rig three = rig;
  three.cameras.push_back(rig.cameras[1]);
  three.cameras[2].name = "cam2";
  e = errorOf([&] { selectCameras(three, "", CalibFileFormat::kOrbSlam3); });
  EXPECT_NE(e.find("holds 2 cameras, the rig has 3 (left, right, cam2)"), std::string::npos) << e;
  e = errorOf([&] { selectCameras(three, "", CalibFileFormat::kOpenCv); });
  EXPECT_NE(e.find("--camera: an opencv file (OpenCV FileStorage) holds 2 cameras"), std::string::npos) << e;
}

#ifdef FSLAB_CLI
// Exit code, with stderr in *err.
int runCapture(const std::string& args, std::string* err) {
  const fs::path log = tmpDir() / "stderr.txt";
  const int rc = std::system((std::string(FSLAB_CLI) + " " + args + " 2>" + log.string()).c_str());
  *err = readFile(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(Interop, ConvertFormatsAndCamera) {
  const fs::path d = tmpDir();
  const fs::path ros = fs::path(FSLAB_TEST_DATA_DIR) / "calib" / "ros_image_pipeline_pr439_fisheye_stereo";
  const std::string pair = (d / "ros_pair.json").string();
  std::string err;
  ASSERT_EQ(runCapture("convert --in " + (ros / "left.yaml").string() + " --in " + (ros / "right.yaml").string() +
                           " --out " + pair, &err), 0) << err;
  EXPECT_NE(err.find("warning ros_plumb_bob_fisheye: " + (ros / "left.yaml").string()), std::string::npos) << err;
  EXPECT_NE(err.find("ros -> rig, 2 camera(s): left (kannala_brandt) right (kannala_brandt)"), std::string::npos) << err;
  // --quiet: the warnings alone.
  ASSERT_EQ(runCapture("--quiet convert --in " + (ros / "left.yaml").string() + " --out " + (d / "quiet.json").string(),
                       &err), 0) << err;
  EXPECT_NE(err.find("warning ros_plumb_bob_fisheye"), std::string::npos) << err;
  EXPECT_EQ(err.find("ros -> rig"), std::string::npos) << err;
  // A one-camera format and a rig of two: exit 2 naming the choices, nothing written.
  const fs::path out = d / "one.yaml";
  fs::remove(out);
  EXPECT_EQ(runCapture("convert --in " + pair + " --out " + out.string() + " --out-format ros", &err), 2);
  EXPECT_NE(err.find("the rig has 2 (left, right): name one with --camera"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(runCapture("convert --in " + pair + " --out " + out.string() + " --out-format ros --camera middle", &err), 2);
  EXPECT_NE(err.find("no camera 'middle' in the rig (left, right)"), std::string::npos) << err;
  ASSERT_EQ(runCapture("convert --in " + pair + " --out " + out.string() + " --out-format ros --camera right", &err), 0)
      << err;
  const Rig back = readCalibrationFile(out, detectInputFormat(out));
  EXPECT_EQ(back.cameras[0].model.fx, readRig(pair).cameras[1].model.fx);
  EXPECT_EQ(back.cameras[0].model.coeffs, readRig(pair).cameras[1].model.coeffs);
  // Names that are not formats, or not of that direction.
  EXPECT_EQ(runCapture("convert --in " + pair + " --out " + out.string() + " --out-format ocam", &err), 2);
  EXPECT_NE(err.find("--out-format: fslab does not write 'ocam'"), std::string::npos) << err;
  EXPECT_EQ(runCapture("convert --in " + pair + " --out " + out.string() + " --in-format basalt", &err), 2);
  EXPECT_NE(err.find(pair + ": value0: missing"), std::string::npos) << err;
  EXPECT_EQ(runCapture("convert --in " + pair + " --out " + out.string() + " --out-format cahvor", &err), 2);
  EXPECT_NE(err.find("unknown format 'cahvor'"), std::string::npos) << err;
  // Two inputs are a ROS pair only.
  EXPECT_EQ(runCapture("convert --in " + pair + " --in " + pair + " --out " + (d / "x.json").string(), &err), 2);
  EXPECT_NE(err.find("two are read only as a ROS camera_info pair (left, right)"), std::string::npos) << err;
}

// The formats that were export-only read through the CLI; the ROS pair export (two
// --out) read back as a pair; bad files and a second --out of another format are exit 2.
TEST(Interop, ConvertReadsOrbSlam3BasaltColmapAndWritesARosPair) {
  const fs::path d = tmpDir();
  const Rig rig = stereoRig(ModelType::kKannalaBrandt);
  const fs::path rig_path = d / "pair_rig.json";
  writeRig(rig_path, rig);
  std::string err;
  for (auto [name, format] : {std::pair{"orb.yaml", "orbslam3"}, {"basalt_calib.json", "basalt"}, {"cameras.txt", "colmap"}}) {
    const fs::path file = d / name, back = d / (std::string(name) + ".json");
    ASSERT_EQ(runCapture("convert --in " + rig_path.string() + " --out-format " + format + " --out " + file.string(), &err), 0)
        << err;
    ASSERT_EQ(runCapture("convert --in " + file.string() + " --out " + back.string(), &err), 0) << err;
    EXPECT_NE(err.find(std::string(format) + " -> rig, 2 camera(s)"), std::string::npos) << err;
    EXPECT_EQ(readRig(back).cameras[1].model.coeffs, rig.cameras[1].model.coeffs) << format;
  }
  EXPECT_NE(err.find("warning colmap_no_poses"), std::string::npos) << err;
  // Bad input: exit 2 naming the file and the key.
  writeFileAtomic(d / "bad_calib.json", "{\"value0\": {\"T_imu_cam\": []}}");
  EXPECT_EQ(runCapture("convert --in " + (d / "bad_calib.json").string() + " --out " + (d / "x.json").string(), &err), 2);
  EXPECT_NE(err.find((d / "bad_calib.json").string() + ": value0.intrinsics: missing"), std::string::npos) << err;
  // The ROS pair.
  const fs::path l = d / "pair_l.yaml", r = d / "pair_r.yaml", back = d / "pair_back.json";
  ASSERT_EQ(runCapture("convert --in " + rig_path.string() + " --out-format ros --out " + l.string() + " --out " +
                           r.string(), &err), 0) << err;
  ASSERT_EQ(runCapture("convert --in " + l.string() + " --in " + r.string() + " --out " + back.string(), &err), 0) << err;
  const Rig b = readRig(back);
  EXPECT_LT((b.cameras[1].pose->position - rig.cameras[1].pose->position).norm(), 1e-6);
  EXPECT_LT(b.cameras[1].pose->orientation.angularDistance(rig.cameras[1].pose->orientation), 1e-6);
  fs::remove(l), fs::remove(r);
  EXPECT_EQ(runCapture("convert --in " + rig_path.string() + " --out " + l.string() + " --out " + r.string(), &err), 2);
  EXPECT_NE(err.find("--out: two files are written only as a ROS camera_info pair"), std::string::npos) << err;
  EXPECT_EQ(runCapture("convert --in " + rig_path.string() + " --out-format ros --camera left --out " + l.string() +
                           " --out " + r.string(), &err), 2);
  EXPECT_FALSE(fs::exists(l));
  EXPECT_FALSE(fs::exists(r));
}

int run(const std::string& args) {
  const int rc = std::system((std::string(FSLAB_CLI) + " " + args + " 2>/dev/null").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(Interop, ConvertCommand) {
  const fs::path d = tmpDir();
  const Rig rig = stereoRig(ModelType::kKannalaBrandt);
  writeCalibrationFile(d / "cli_in.json", rig, CalibFileFormat::kRig);
  ASSERT_EQ(run("convert --in " + (d / "cli_in.json").string() + " --out " + (d / "cli.yaml").string()), 0);
  ASSERT_EQ(run("convert --in " + (d / "cli.yaml").string() + " --out " + (d / "cli-camchain.yaml").string()), 0);
  ASSERT_EQ(run("convert --in " + (d / "cli-camchain.yaml").string() + " --out " + (d / "cli.xml").string()), 0);
  ASSERT_EQ(run("convert --in " + (d / "cli.xml").string() + " --out " + (d / "cli_out.json").string()), 0);
  expectSameRig(rig, readRig(d / "cli_out.json"), 1e-12);
  const fs::path ocam = fs::path(FSLAB_TEST_DATA_DIR) / "ocamcalib_fisheye_sample" / "calib_results_fisheye.txt";
  ASSERT_EQ(run("convert --in " + ocam.string() + " --out " + (d / "cli_ocam.json").string()), 0);
  EXPECT_EQ(readRig(d / "cli_ocam.json").cameras[0].model.type, ModelType::kOcam);
  // Bad input: exit 2, nothing written.
  EXPECT_EQ(run("convert --in " + ocam.string() + " --out " + (d / "cli_ocam.yaml").string()), 2);
  EXPECT_FALSE(fs::exists(d / "cli_ocam.yaml"));
  EXPECT_EQ(run("convert --in " + (d / "missing.json").string() + " --out " + (d / "x.json").string()), 2);
}
#endif

}  // namespace
}  // namespace fslab
