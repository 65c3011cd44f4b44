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
//
// Read: value0.T_imu_cam, intrinsics and resolution (one entry per camera, as many of
// each, at least one), camera types kb4, ds, eucm (others, e.g. pinhole, fov, bal, are
// refused naming them); a quaternion's norm must be 1 within 1e-6. The rig is relative to
// cam0 (world = cam0: world_from_cam_i = (imu_from_cam_0)^-1 imu_from_cam_i); the IMU keys are
// not read.
#pragma once

#include <filesystem>

#include "core/io/rig.h"

namespace fslab {

Rig readBasaltCalibration(const std::filesystem::path& path);
void writeBasaltCalibration(const std::filesystem::path& path, const Rig& rig);

}  // namespace fslab
