// basalt calibration export (core/calib/basalt_format.h): the keys basalt-headers'
// serialization loads, T_imu_cam as the rig's relation, and each camera projected with
// basalt's formulas for kb4, ds and eucm (basalt-headers' camera headers, written here
// from their documentation) on the file's numbers against the rig's model.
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

}  // namespace
}  // namespace fslab
