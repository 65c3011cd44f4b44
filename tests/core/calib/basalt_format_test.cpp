// basalt calibration export (core/calib/basalt_format.h): the keys basalt-headers'
// serialization loads, T_imu_cam as the rig's relation, and each camera projected with
// basalt's formulas for kb4, ds and eucm (basalt-headers' camera headers, written here
// from their documentation) on the file's numbers against the rig's model; then read back,
// a file whose imu is not the first camera, and the hand-made files a reader must refuse.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

fs::path tmpDir() { return testing::testDir("basalt_format_test"); }

// basalt's projections of a point p with the file's intrinsics `in` of `type`.
bool basaltProject(const std::string& type, const nlohmann::json& in, const Eigen::Vector3d& p, Eigen::Vector2d* px) {
  const double fx = in["fx"], fy = in["fy"], cx = in["cx"], cy = in["cy"];
  const double x = p.x(), y = p.y(), z = p.z();
  double mx, my;
  if (type == "kb4") {
    const double r = std::hypot(x, y), theta = std::atan2(r, z), t2 = theta * theta;
    const double d = theta * (1 + t2 * (in["k1"].get<double>() + t2 * (in["k2"].get<double>() +
                                        t2 * (in["k3"].get<double>() + t2 * in["k4"].get<double>()))));
    mx = r > 0 ? d * x / r : 0.0, my = r > 0 ? d * y / r : 0.0;
  } else if (type == "ds") {
    const double xi = in["xi"], alpha = in["alpha"];
    const double d1 = p.norm(), k = xi * d1 + z, d2 = std::sqrt(x * x + y * y + k * k);
    const double norm = alpha * d2 + (1 - alpha) * k;
    mx = x / norm, my = y / norm;
  } else if (type == "eucm") {
    const double alpha = in["alpha"], beta = in["beta"];
    const double d = std::sqrt(beta * (x * x + y * y) + z * z), norm = alpha * d + (1 - alpha) * z;
    mx = x / norm, my = y / norm;
  } else {
    return false;
  }
  *px = Eigen::Vector2d(fx * mx + cx, fy * my + cy);
  return true;
}

TEST(BasaltFormat, EveryModelAsBasaltProjectsIt) {
  for (auto [type, name] : {std::pair{ModelType::kKannalaBrandt, "kb4"}, {ModelType::kEquidistant, "kb4"},
                            {ModelType::kDoubleSphere, "ds"}, {ModelType::kEucm, "eucm"}}) {
    SCOPED_TRACE(std::string(modelTypeName(type)));
    const Rig rig = formatTestRig(type);
    const fs::path p = tmpDir() / (std::string(modelTypeName(type)) + ".json");
    writeCalibrationFile(p, rig, CalibFileFormat::kBasalt);
    const nlohmann::json doc = nlohmann::json::parse(readFile(p));
    const nlohmann::json& v = doc.at("value0");
    for (const char* k : {"T_imu_cam", "intrinsics", "resolution", "calib_accel_bias", "calib_gyro_bias",
                          "imu_update_rate", "accel_noise_std", "gyro_noise_std", "accel_bias_std", "gyro_bias_std",
                          "cam_time_offset_ns", "vignette"}) {
      EXPECT_TRUE(v.contains(k)) << k;
    }
    EXPECT_EQ(v["calib_accel_bias"].size(), 9u);
    EXPECT_EQ(v["calib_gyro_bias"].size(), 12u);
    ASSERT_EQ(v["intrinsics"].size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
      const nlohmann::json& c = v["intrinsics"][i];
      EXPECT_EQ(c["camera_type"], name);
      EXPECT_EQ(v["resolution"][i], nlohmann::json::array({1280, 800}));
      const CameraModel& m = rig.cameras[i].model;
      const double worst = worstPixelDistance(
          m, [&](const Eigen::Vector3d& d, Eigen::Vector2d* px) { return basaltProject(name, c["intrinsics"], d, px); },
          spreadOfDirections(m));
      EXPECT_LT(worst, 1e-9) << i;
    }
    // imu = the first camera; T_imu_cam[1] = left_from_right.
    const nlohmann::json& t0 = v["T_imu_cam"][0];
    EXPECT_EQ(t0["qw"], 1.0);
    EXPECT_EQ(t0["px"], 0.0);
    const nlohmann::json& t1 = v["T_imu_cam"][1];
    const Eigen::Quaterniond q(t1["qw"].get<double>(), t1["qx"].get<double>(), t1["qy"].get<double>(),
                               t1["qz"].get<double>());
    EXPECT_LT(q.angularDistance(rig.cameras[1].pose->orientation), 1e-12);
    EXPECT_NEAR(t1["px"].get<double>(), rig.cameras[1].pose->position.x(), 1e-15);
    EXPECT_NEAR(t1["pz"].get<double>(), rig.cameras[1].pose->position.z(), 1e-15);
  }
}

TEST(BasaltFormat, ModelsBasaltDoesNotHaveAreRefused) {
  for (ModelType t : {ModelType::kMei, ModelType::kStereographic, ModelType::kPolynomial}) {
    Rig rig = formatTestRig(t);
    if (t == ModelType::kPolynomial) {
      for (RigCamera& c : rig.cameras) c.model.coeffs = {1.0, 0.0, -0.02};
    }
    const std::string e = errorOf([&] { writeCalibrationFile(tmpDir() / "no.json", rig, CalibFileFormat::kBasalt); });
    EXPECT_NE(e.find(std::string(modelTypeName(t)) + " has no basalt form"), std::string::npos) << e;
    EXPECT_NE(e.find("kb4, ds, eucm"), std::string::npos) << e;
  }
  EXPECT_FALSE(fs::exists(tmpDir() / "no.json"));
}

// Written and read back: every camera through both rigs, points at 2 m and at infinity.
TEST(BasaltFormat, RoundTrip) {
  for (ModelType t : {ModelType::kKannalaBrandt, ModelType::kEquidistant, ModelType::kDoubleSphere, ModelType::kEucm}) {
    SCOPED_TRACE(std::string(modelTypeName(t)));
    for (int n : {1, 2, 3}) {
      const Rig rig = formatTestRig(t, n);
      const fs::path p = tmpDir() / "round_trip.json";
      writeCalibrationFile(p, rig, CalibFileFormat::kBasalt);
      ASSERT_EQ(detectInputFormat(p), CalibFileFormat::kBasalt);
      const Rig back = readCalibrationFile(p, CalibFileFormat::kBasalt);
      ASSERT_EQ(back.cameras.size(), rig.cameras.size());
      for (size_t i = 0; i < rig.cameras.size(); ++i) {
        EXPECT_EQ(back.cameras[i].name, rig.cameras[i].name);
        EXPECT_EQ(back.cameras[i].width, rig.cameras[i].width);
        EXPECT_EQ(back.cameras[i].height, rig.cameras[i].height);
      }
      for (double distance : {2.0, 0.0}) EXPECT_LT(worstRigPixelDistance(rig, back, distance), 1e-9) << n;
    }
  }
}

// The file as basalt's calibration of a rig with an IMU holds it: T_imu_cam[0] is not the
// identity. The rig is relative to cam0 all the same.
TEST(BasaltFormat, ImuFrameIsDropped) {
  const Rig rig = formatTestRig(ModelType::kKannalaBrandt, 3);
  const fs::path p = tmpDir() / "imu.json";
  writeCalibrationFile(p, rig, CalibFileFormat::kBasalt);
  nlohmann::json doc = nlohmann::json::parse(readFile(p));
  Eigen::Isometry3d imu_from_cam0 = Eigen::Isometry3d::Identity();
  imu_from_cam0.linear() = Eigen::AngleAxisd(1.9, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  imu_from_cam0.translation() = Eigen::Vector3d(0.05, -0.31, 0.02);
  for (nlohmann::json& t : doc["value0"]["T_imu_cam"]) {
    Eigen::Isometry3d cam0_from_cam = Eigen::Isometry3d::Identity();
    cam0_from_cam.linear() = Eigen::Quaterniond(t["qw"], t["qx"], t["qy"], t["qz"]).toRotationMatrix();
    cam0_from_cam.translation() = Eigen::Vector3d(t["px"], t["py"], t["pz"]);
    const Eigen::Isometry3d imu_from_cam = imu_from_cam0 * cam0_from_cam;
    const Eigen::Quaterniond q(imu_from_cam.linear());
    t = {{"px", imu_from_cam.translation().x()}, {"py", imu_from_cam.translation().y()},
         {"pz", imu_from_cam.translation().z()}, {"qx", q.x()}, {"qy", q.y()}, {"qz", q.z()}, {"qw", q.w()}};
  }
  writeFileAtomic(p, doc.dump(2));
  const Rig back = readCalibrationFile(p, CalibFileFormat::kBasalt);
  EXPECT_LT(back.cameras[0].pose->position.norm(), 1e-15);
  EXPECT_LT(back.cameras[0].pose->orientation.angularDistance(Eigen::Quaterniond::Identity()), 1e-15);
  for (double distance : {2.0, 0.0}) EXPECT_LT(worstRigPixelDistance(rig, back, distance), 1e-9);
}

// The message of reading the written stereo kb4 file after `edit`.
template <class Edit>
std::string refusal(Edit edit, ModelType t = ModelType::kKannalaBrandt) {
  const fs::path p = tmpDir() / "bad.json";
  writeCalibrationFile(p, formatTestRig(t), CalibFileFormat::kBasalt);
  nlohmann::json doc = nlohmann::json::parse(readFile(p));
  edit(doc["value0"]);
  writeFileAtomic(p, doc.dump(2));
  return errorOf([&] { readCalibrationFile(p, CalibFileFormat::kBasalt); });
}

TEST(BasaltFormat, BadFilesAreRefusedNamingTheKey) {
  const std::string bad = (tmpDir() / "bad.json").string() + ": ";
  using J = nlohmann::json;
  EXPECT_EQ(refusal([](J& v) { v.erase("resolution"); }), bad + "value0.resolution: missing");
  EXPECT_EQ(refusal([](J& v) { v["intrinsics"][1]["intrinsics"].erase("k3"); }),
            bad + "value0.intrinsics[1].intrinsics.k3: missing");
  EXPECT_EQ(refusal([](J& v) { v["T_imu_cam"][1].erase("qw"); }), bad + "value0.T_imu_cam[1].qw: missing");
  EXPECT_EQ(refusal([](J& v) { v["intrinsics"][0]["intrinsics"]["fx"] = "420"; }).find(bad + "value0.intrinsics[0].intrinsics.fx:"), 0u);
  EXPECT_EQ(refusal([](J& v) { v["intrinsics"][0]["camera_type"] = 4; }).find(bad + "value0.intrinsics[0].camera_type:"), 0u);
  EXPECT_EQ(refusal([](J& v) { v["T_imu_cam"] = J::object(); }).find(bad + "value0.T_imu_cam:"), 0u);
  EXPECT_EQ(refusal([](J& v) { v["intrinsics"][1]["camera_type"] = "fov"; }),
            bad + "value0.intrinsics[1].camera_type: 'fov' is not read (kb4, ds, eucm)");
  EXPECT_EQ(refusal([](J& v) { v["intrinsics"][0]["camera_type"] = "pinhole"; }),
            bad + "value0.intrinsics[0].camera_type: 'pinhole' is not read (kb4, ds, eucm)");
  EXPECT_EQ(refusal([](J& v) { v["resolution"][1] = {1280, 40000}; }).find(bad + "value0.resolution[1]: 1280x40000"), 0u);
  EXPECT_EQ(refusal([](J& v) { v["resolution"][0] = {0, 800}; }).find(bad + "value0.resolution[0]: 0x800"), 0u);
  EXPECT_EQ(refusal([](J& v) { v["resolution"][0] = {1280}; }).find(bad + "value0.resolution[0]:"), 0u);
  EXPECT_EQ(refusal([](J& v) { v["T_imu_cam"][1]["qw"] = 2.0; }).find(bad + "value0.T_imu_cam[1]: the quaternion"), 0u);
  EXPECT_EQ(refusal([](J& v) { v["resolution"].erase(1); }),
            bad + "value0: T_imu_cam, intrinsics and resolution hold 2, 2 and 1 entries: one per camera each");
  EXPECT_EQ(refusal([](J& v) { v["intrinsics"] = J::array(); }), bad + "value0.intrinsics: no camera");
  EXPECT_EQ(refusal([](J& v) { v["intrinsics"][0]["intrinsics"]["fy"] = -1.0; }).find(bad + "value0.intrinsics[0].intrinsics: "), 0u);
  EXPECT_EQ(refusal([](J& v) { v["intrinsics"][0]["intrinsics"]["alpha"] = 1.5; }, ModelType::kDoubleSphere)
                .find(bad + "value0.intrinsics[0].intrinsics: "),
            0u);
  // Non-finite numbers: JSON has none, an overflowing literal is refused as it is parsed.
  const fs::path p = tmpDir() / "bad.json";
  writeCalibrationFile(p, formatTestRig(ModelType::kKannalaBrandt), CalibFileFormat::kBasalt);
  std::string text = readFile(p);
  text.replace(text.find("\"fx\": ") + 6, 3, "1e999");
  writeFileAtomic(p, text);
  EXPECT_EQ(errorOf([&] { readCalibrationFile(p, CalibFileFormat::kBasalt); }).find(bad + "not valid JSON"), 0u);
  writeFileAtomic(p, "{\"value1\": {}}");
  EXPECT_EQ(errorOf([&] { readCalibrationFile(p, CalibFileFormat::kBasalt); }), bad + "value0: missing");
}

}  // namespace
}  // namespace fslab
