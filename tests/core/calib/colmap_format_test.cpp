// COLMAP cameras.txt export (core/calib/colmap_format.h): the lines as COLMAP's text
// reader takes them, each camera projected with COLMAP's OPENCV_FISHEYE and OPENCV
// formulas (sensor/models.h, written here from their documentation) in COLMAP's pixel
// convention ((0.5, 0.5) the centre of the top-left pixel) against the rig's model.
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

}  // namespace
}  // namespace fslab
