#include "core/calib/basalt_format.h"

#include <nlohmann/json.hpp>

#include "core/calib/interop_detail.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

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

}  // namespace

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
