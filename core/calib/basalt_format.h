// basalt calibration JSON (basalt's data/*_calib.json layout, read by basalt-headers'
// cereal serialization): {"value0": {"T_imu_cam": [{px, py, pz, qx, qy, qz, qw}, ...],
// "intrinsics": [{"camera_type": ..., "intrinsics": {...}}, ...], "resolution": [[w, h],
// ...], ...}}. T_imu_cam[i] is imu_from_cam_i; fslab has no IMU, so the "imu" frame is the
// rig's first camera (T_imu_cam[0] = identity, T_imu_cam[1] = left_from_right). The IMU
// keys basalt also requires (calib_accel_bias, calib_gyro_bias, imu_update_rate, the noise
// and bias sigmas, cam_time_offset_ns, vignette) are basalt's no-IMU values: zero biases,
// the EuRoC noise figures of its examples, offset 0, no vignette. Pixels as fslab's.
//
// camera_type by fslab model: kannala_brandt kb4 (fx, fy, cx, cy, k1..k4), equidistant
// kb4 with k = 0, double_sphere ds (fx, fy, cx, cy, xi, alpha), eucm eucm (fx, fy, cx, cy,
// alpha, beta). Models basalt has no type for are refused, naming them.
#pragma once

#include <filesystem>

#include "core/io/rig.h"

namespace fslab {

void writeBasaltCalibration(const std::filesystem::path& path, const Rig& rig);

}  // namespace fslab
