// COLMAP cameras.txt export (core/calib/colmap_format.h): the lines as COLMAP's text
// reader takes them, each camera projected with COLMAP's OPENCV_FISHEYE and OPENCV
// formulas (sensor/models.h, written here from their documentation) in COLMAP's pixel
// convention ((0.5, 0.5) the centre of the top-left pixel) against the rig's model; then
// read back, hand-made lines of each model read against the same formulas, and the
// hand-made files a reader must refuse.
#include <cmath>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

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

fs::path tmpDir() { return testing::testDir("colmap_format_test"); }

struct ColmapCamera {
  int id = 0, width = 0, height = 0;
  std::string model;
  std::vector<double> params;
};

std::vector<ColmapCamera> readCameras(const fs::path& p) {
  std::vector<ColmapCamera> cams;
  std::istringstream lines(readFile(p));
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    ColmapCamera c;
    words >> c.id >> c.model >> c.width >> c.height;
    for (double x; words >> x;) c.params.push_back(x);
    EXPECT_TRUE(words.eof()) << line;
    cams.push_back(c);
  }
  return cams;
}

// COLMAP's ImgFromCam for the two models, then to fslab's pixel convention (- 0.5).
bool colmapProject(const ColmapCamera& c, const Eigen::Vector3d& p, Eigen::Vector2d* px) {
  const std::vector<double>& k = c.params;
  if (!(p.z() > 0)) return false;
  double u = p.x() / p.z(), v = p.y() / p.z();
  if (c.model == "OPENCV_FISHEYE") {
    const double r = std::hypot(u, v);
    if (r > 1e-12) {
      const double theta = std::atan(r), t2 = theta * theta;
      const double thetad = theta * (1 + t2 * (k[4] + t2 * (k[5] + t2 * (k[6] + t2 * k[7]))));
      u *= thetad / r, v *= thetad / r;
    }
  } else if (c.model == "OPENCV") {
    const double u2 = u * u, v2 = v * v, uv = u * v, r2 = u2 + v2;
    const double radial = k[4] * r2 + k[5] * r2 * r2;
    const double du = u * radial + 2 * k[6] * uv + k[7] * (r2 + 2 * u2);
    const double dv = v * radial + 2 * k[7] * uv + k[6] * (r2 + 2 * v2);
    u += du, v += dv;
  } else {
    return false;
  }
  *px = Eigen::Vector2d(k[0] * u + k[2] - 0.5, k[1] * v + k[3] - 0.5);
  return true;
}

TEST(ColmapFormat, CamerasAsColmapProjectsThem) {
  for (auto [type, name] : {std::pair{ModelType::kKannalaBrandt, "OPENCV_FISHEYE"},
                            {ModelType::kEquidistant, "OPENCV_FISHEYE"}, {ModelType::kMei, "OPENCV"}}) {
    SCOPED_TRACE(std::string(modelTypeName(type)));
    Rig rig = formatTestRig(type);
    if (type == ModelType::kMei) {
      for (RigCamera& c : rig.cameras) {
        c.model.xi = 0.0;
        c.model.fx = 600, c.model.fy = 601;
        setFovFromImage(&c.model, c.width, c.height);
      }
    }
    const fs::path p = tmpDir() / "cameras.txt";
    writeCalibrationFile(p, rig, outputFormatFor(p));
    const std::vector<ColmapCamera> cams = readCameras(p);
    ASSERT_EQ(cams.size(), 2u);
    EXPECT_NE(readFile(p).find("# Number of cameras: 2\n"), std::string::npos);
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(cams[i].id, static_cast<int>(i + 1));
      EXPECT_EQ(cams[i].model, name);
      EXPECT_EQ(cams[i].width, 1280);
      EXPECT_EQ(cams[i].height, 800);
      ASSERT_EQ(cams[i].params.size(), 8u);
      EXPECT_EQ(cams[i].params[2], rig.cameras[i].model.cx + 0.5);
      const CameraModel& m = rig.cameras[i].model;
      const double worst = worstPixelDistance(
          m, [&](const Eigen::Vector3d& d, Eigen::Vector2d* px) { return colmapProject(cams[i], d, px); },
          spreadOfDirections(m, 0.98, 89.0 * M_PI / 180.0));
      EXPECT_LT(worst, 1e-9) << i;
    }
  }
}

TEST(ColmapFormat, OneCameraAndRefusals) {
  const Rig rig = formatTestRig(ModelType::kKannalaBrandt);
  const fs::path p = tmpDir() / "one" / "cameras.txt";
  fs::create_directories(p.parent_path());
  writeCalibrationFile(p, selectCameras(rig, "right", CalibFileFormat::kColmap), CalibFileFormat::kColmap);
  const std::vector<ColmapCamera> cams = readCameras(p);
  ASSERT_EQ(cams.size(), 1u);
  EXPECT_EQ(cams[0].params[0], rig.cameras[1].model.fx);
  EXPECT_NE(readFile(p).find("1 = right"), std::string::npos);
  Rig mei = formatTestRig(ModelType::kMei);  // xi 0.0 but a wide mei: only xi = 0 is OPENCV
  mei.cameras[1].model.xi = 0.9;
  const std::string e = errorOf([&] { writeCalibrationFile(tmpDir() / "no.txt", mei, CalibFileFormat::kColmap); });
  EXPECT_NE(e.find("cameras[1].model (right): mei has no COLMAP form"), std::string::npos) << e;
  const Rig ds = formatTestRig(ModelType::kDoubleSphere);
  EXPECT_NE(errorOf([&] { writeCalibrationFile(tmpDir() / "no.txt", ds, CalibFileFormat::kColmap); })
                .find("double_sphere has no COLMAP form"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(tmpDir() / "no.txt"));
}

// Written and read back: each camera's model within 1e-9 px; the first camera is the
// world, the others have no pose (cameras.txt holds none), which is a warning.
TEST(ColmapFormat, RoundTrip) {
  for (const Rig& rig : {formatTestRig(ModelType::kKannalaBrandt, 3), formatTestRig(ModelType::kEquidistant, 1),
                         testing::pinholeTestRig(2)}) {
    SCOPED_TRACE(std::string(modelTypeName(rig.cameras[0].model.type)));
    const fs::path p = tmpDir() / "cameras.txt";
    writeCalibrationFile(p, rig, CalibFileFormat::kColmap);
    ASSERT_EQ(detectInputFormat(p), CalibFileFormat::kColmap);
    std::vector<Warning> warnings;
    const Rig back = readCalibrationFile(p, CalibFileFormat::kColmap, &warnings);
    ASSERT_EQ(back.cameras.size(), rig.cameras.size());
    for (size_t i = 0; i < rig.cameras.size(); ++i) {
      EXPECT_EQ(back.cameras[i].name, rig.cameras[i].name);
      EXPECT_EQ(back.cameras[i].width, rig.cameras[i].width);
      const CameraModel& m = rig.cameras[i].model;
      EXPECT_LT(worstPixelDistance(m, back.cameras[i].model, spreadOfDirections(m)), 1e-9) << i;
      EXPECT_EQ(back.cameras[i].pose.has_value(), i == 0) << i;
    }
    ASSERT_EQ(warnings.size(), rig.cameras.size() > 1 ? 1u : 0u);
    if (!warnings.empty()) {
      EXPECT_EQ(warnings[0].code, "colmap_no_poses");
      EXPECT_NE(warnings[0].message.find("holds no poses"), std::string::npos) << warnings[0].message;
    }
  }
}

// Lines as COLMAP writes them (any id order; CRLF, blank lines and indentation as an editor may leave), read and projected against COLMAP's
// formulas on the same numbers.
TEST(ColmapFormat, HandMadeLinesAgainstColmapsFormulas) {
  const fs::path p = tmpDir() / "hand" / "cameras.txt";
  fs::create_directories(p.parent_path());
  writeFileAtomic(p,
                  "# Camera list with one line of data per camera:\r\n"
                  "7 OPENCV_FISHEYE 1280 800 421.5 422.25 640.5 400.5 -0.012 0.0043 -0.001 0.0002\r\n"
                  "\n"
                  "  3 FULL_OPENCV 640 480 500 501 320 240 -0.28 0.07 0.001 -0.0005 0 0 0 0\n"
                  "2 PINHOLE 640 480 500 500 320.25 240.75\n");
  const Rig rig = readCalibrationFile(p, detectInputFormat(p));
  ASSERT_EQ(rig.cameras.size(), 3u);
  const std::vector<ColmapCamera> cams = readCameras(p);  // COLMAP's numbers, line by line
  ASSERT_EQ(cams.size(), 3u);
  const char* as[3] = {"OPENCV_FISHEYE", "OPENCV", "OPENCV"};
  for (size_t i = 0; i < 3; ++i) {
    ColmapCamera c = cams[i];
    c.model = as[i];  // FULL_OPENCV with k3..k6 = 0 and PINHOLE are OPENCV's formula
    c.params.resize(8, 0.0);
    const CameraModel& m = rig.cameras[i].model;
    EXPECT_EQ(rig.cameras[i].width, c.width);
    EXPECT_EQ(m.cx, c.params[2] - 0.5);
    const double worst = worstPixelDistance(
        m, [&](const Eigen::Vector3d& d, Eigen::Vector2d* px) { return colmapProject(c, d, px); },
        spreadOfDirections(m, 0.98, 89.0 * M_PI / 180.0));
    EXPECT_LT(worst, 1e-9) << i;
  }
  EXPECT_EQ(rig.cameras[0].model.type, ModelType::kKannalaBrandt);
  EXPECT_EQ(rig.cameras[2].model.type, ModelType::kMei);
  EXPECT_EQ(rig.cameras[2].model.coeffs, (std::vector<double>{0, 0, 0, 0}));
}

TEST(ColmapFormat, BadFilesAreRefusedNamingTheLine) {
  const fs::path p = tmpDir() / "bad" / "cameras.txt";
  fs::create_directories(p.parent_path());
  const std::string line2 = p.string() + ": line 2: ";
  auto refusal = [&](const std::string& line) {
    writeFileAtomic(p, "# Camera list\n" + line + "\n");
    return errorOf([&] { readCalibrationFile(p, CalibFileFormat::kColmap); });
  };
  const std::string params = " 421.5 422.25 640.5 400.5 -0.012 0.0043 -0.001 0.0002";
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280 800" + params), "");
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280"), line2 + "needs CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]");
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280 800 421.5"), line2 + "OPENCV_FISHEYE needs 8 parameters, got 1");
  EXPECT_EQ(refusal("1 SIMPLE_RADIAL 1280 800 421.5 640.5 400.5 0.01"),
            line2 + "MODEL: 'SIMPLE_RADIAL' is not read (OPENCV_FISHEYE, OPENCV, FULL_OPENCV, PINHOLE)");
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280 800 nan 422.25 640.5 400.5 -0.012 0.0043 -0.001 0.0002"),
            line2 + "PARAMS[0]: 'nan' is not a finite number");
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280 800 421.5 1e999 640.5 400.5 -0.012 0.0043 -0.001 0.0002"),
            line2 + "PARAMS[1]: '1e999' is not a finite number");
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280 800 421.5 422.25 inf 400.5 -0.012 0.0043 -0.001 0.0002"),
            line2 + "PARAMS[2]: 'inf' is not a finite number");
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280 800 421.5 422.25 640.5px 400.5 -0.012 0.0043 -0.001 0.0002"),
            line2 + "PARAMS[2]: '640.5px' is not a finite number");
  EXPECT_EQ(refusal("one OPENCV_FISHEYE 1280 800" + params), line2 + "CAMERA_ID: 'one' is not a finite number");
  EXPECT_EQ(refusal("0 OPENCV_FISHEYE 1280 800" + params), line2 + "CAMERA_ID: must be a whole number >= 1");
  EXPECT_EQ(refusal("1.5 OPENCV_FISHEYE 1280 800" + params), line2 + "CAMERA_ID: must be a whole number >= 1");
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280 800" + params + "\n1 OPENCV_FISHEYE 1280 800" + params),
            p.string() + ": line 3: CAMERA_ID 1: repeated");
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 40000 800" + params).find(line2 + "WIDTH, HEIGHT: 40000x800"), 0u);
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280 -1" + params).find(line2 + "WIDTH, HEIGHT: 1280x-1"), 0u);
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280.5 800" + params).find(line2 + "WIDTH, HEIGHT:"), 0u);
  EXPECT_EQ(refusal("1 OPENCV_FISHEYE 1280 wide" + params), line2 + "HEIGHT: 'wide' is not a finite number");
  EXPECT_EQ(refusal("1 FULL_OPENCV 640 480 500 501 320 240 -0.28 0.07 0.001 -0.0005 0.02 0 0 0"),
            line2 + "FULL_OPENCV k3 = 0.02: fslab's pinhole radial-tangential model (mei with xi = 0) has k1, k2, p1, "
                    "p2 only");
  EXPECT_EQ(refusal("1 FULL_OPENCV 640 480 500 501 320 240 -0.28 0.07 0.001 -0.0005 0 0 0 0.1").find(line2 + "FULL_OPENCV k6"),
            0u);
  EXPECT_EQ(refusal("1 PINHOLE 640 480 -500 500 320 240").find(line2), 0u);
  EXPECT_EQ(refusal("# nothing but comments"), p.string() + ": no camera (a COLMAP cameras.txt has a line per camera)");
  writeFileAtomic(p, std::string("1 PINHOLE 640 480 500 500 320\0 240\n", 36));
  EXPECT_EQ(errorOf([&] { readCalibrationFile(p, CalibFileFormat::kColmap); }),
            p.string() + ": not a text file (holds a NUL byte)");
}

}  // namespace
}  // namespace fslab
