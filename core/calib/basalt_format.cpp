#include "core/calib/basalt_format.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/calib/interop_detail.h"
#include "core/io/json_reader.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;
using namespace interop_detail;

namespace {

// basalt's {"camera_type", "intrinsics"} of camera i, keys in basalt's order.
nlohmann::ordered_json basaltIntrinsics(const Rig& rig, size_t i) {
  const CameraModel& m = rig.cameras[i].model;
  nlohmann::ordered_json in = {{"fx", m.fx}, {"fy", m.fy}, {"cx", m.cx}, {"cy", m.cy}};
  std::string type;
  if (const auto k = fisheyeCoeffs(m)) {
    type = "kb4";
    const char* names[4] = {"k1", "k2", "k3", "k4"};
    for (int j = 0; j < 4; ++j) in[names[j]] = (*k)[j];
  } else if (m.type == ModelType::kDoubleSphere) {
    type = "ds", in["xi"] = m.xi, in["alpha"] = m.alpha;
  } else if (m.type == ModelType::kEucm) {
    type = "eucm", in["alpha"] = m.alpha, in["beta"] = m.beta;
  } else {
    throwNoForm(rig, i, "basalt",
                "basalt's camera types kb4, ds, eucm are fslab's kannala_brandt (or equidistant), double_sphere, eucm");
  }
  return {{"camera_type", type}, {"intrinsics", in}};
}

// imu_from_cam of a T_imu_cam entry.
Eigen::Isometry3d readImuFromCam(const JsonReader& t) {
  t.expectObject();
  const Eigen::Quaterniond q(t.number("qw"), t.number("qx"), t.number("qy"), t.number("qz"));
  if (std::abs(q.norm() - 1.0) > 1e-6) {
    t.fail("the quaternion qx, qy, qz, qw has norm " + numberText(q.norm()) + ", not 1");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t.number("px"), t.number("py"), t.number("pz"));
  return T;
}

CameraModel readIntrinsics(const JsonReader& c) {
  c.expectObject();
  const std::string type = c.string("camera_type");
  const JsonReader in = c.member("intrinsics");
  in.expectObject();
  CameraModel m;
  m.fx = in.number("fx"), m.fy = in.number("fy"), m.cx = in.number("cx"), m.cy = in.number("cy");
  if (type == "kb4") {
    m.type = ModelType::kKannalaBrandt;
    m.coeffs = {in.number("k1"), in.number("k2"), in.number("k3"), in.number("k4")};
  } else if (type == "ds") {
    m.type = ModelType::kDoubleSphere;
    m.xi = in.number("xi"), m.alpha = in.number("alpha");
  } else if (type == "eucm") {
    m.type = ModelType::kEucm;
    m.alpha = in.number("alpha"), m.beta = in.number("beta");
  } else {
    c.member("camera_type").fail("'" + type + "' is not read (kb4, ds, eucm)");
  }
  return m;
}

Rig basaltRig(const nlohmann::json& doc) {
  const JsonReader v = JsonReader(doc).expectObject().member("value0");
  v.expectObject();
  const JsonReader poses = v.member("T_imu_cam"), intrinsics = v.member("intrinsics"),
                   resolution = v.member("resolution");
  poses.expectArray(), intrinsics.expectArray(), resolution.expectArray();
  const size_t n = intrinsics.size();
  if (n == 0) intrinsics.fail("no camera");
  if (poses.size() != n || resolution.size() != n) {
    v.fail("T_imu_cam, intrinsics and resolution hold " + std::to_string(poses.size()) + ", " + std::to_string(n) +
           " and " + std::to_string(resolution.size()) + " entries: one per camera each");
  }
  Rig rig;
  Eigen::Isometry3d cam0_from_imu = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < n; ++i) {
    RigCamera cam;
    cam.name = cameraName(i, n);
    const std::vector<double> wh = resolution[i].asNumbers(2);
    limits::checkImageSize(wh[0], wh[1], resolution[i].path());
    cam.width = static_cast<int>(wh[0]), cam.height = static_cast<int>(wh[1]);
    cam.model = readIntrinsics(intrinsics[i]);
    finishImportedCamera(&cam, intrinsics[i].path() + ".intrinsics: ");
    const Eigen::Isometry3d imu_from_cam = readImuFromCam(poses[i]);
    if (i == 0) cam0_from_imu = imu_from_cam.inverse();
    cam.pose = poseFromWorldFromCam(cam0_from_imu * imu_from_cam);
    rig.cameras.push_back(std::move(cam));
  }
  return rig;
}

}  // namespace

Rig readBasaltCalibration(const fs::path& path) {
  return readJsonFileAs(path, basaltRig);
}

void writeBasaltCalibration(const fs::path& path, const Rig& rig) {
  if (rig.cameras.empty()) throw InputError("a basalt calibration needs a camera, the rig has none");
  nlohmann::ordered_json v;
  v["T_imu_cam"] = nlohmann::ordered_json::array();
  v["intrinsics"] = nlohmann::ordered_json::array();
  v["resolution"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const Eigen::Isometry3d imu_from_cam = bFromA(rig.cameras[i], rig.cameras[0]);
    const Eigen::Quaterniond q(imu_from_cam.linear());
    const Eigen::Vector3d p = imu_from_cam.translation();
    v["T_imu_cam"].push_back({{"px", p.x()}, {"py", p.y()}, {"pz", p.z()},
                              {"qx", q.x()}, {"qy", q.y()}, {"qz", q.z()}, {"qw", q.w()}});
    v["intrinsics"].push_back(basaltIntrinsics(rig, i));
    v["resolution"].push_back({rig.cameras[i].width, rig.cameras[i].height});
  }
  // No IMU: basalt's required IMU keys with no bias and its examples' noise figures.
  v["calib_accel_bias"] = std::vector<double>(9, 0.0);
  v["calib_gyro_bias"] = std::vector<double>(12, 0.0);
  v["imu_update_rate"] = 200.0;
  v["accel_noise_std"] = {0.016, 0.016, 0.016};
  v["gyro_noise_std"] = {0.000282, 0.000282, 0.000282};
  v["accel_bias_std"] = {0.001, 0.001, 0.001};
  v["gyro_bias_std"] = {0.0001, 0.0001, 0.0001};
  v["cam_time_offset_ns"] = 0;
  v["vignette"] = nlohmann::ordered_json::array();
  const nlohmann::ordered_json doc = {{"value0", v}};
  writeFileAtomic(path, doc.dump(4) + "\n");
}

}  // namespace fslab
