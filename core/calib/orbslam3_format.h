// ORB-SLAM3 settings YAML (File.version "1.0", Examples/Stereo/TUM-VI.yaml's layout, read
// by ORB-SLAM3's src/Settings.cc through cv::FileStorage): Camera.type "KannalaBrandt8",
// Camera1.fx, .fy, .cx, .cy, .k1..k4 (cv::fisheye's), for two cameras Camera2.* and
// Stereo.T_c1_c2, the 4x4 c1_from_c2 (left_from_right) as an opencv-matrix of dt f (ORB-SLAM3
// reads its elements as float), Camera.width, Camera.height. Pixels as fslab's.
//
// kannala_brandt and equidistant (k = 0) are written as KannalaBrandt8, mei with xi = 0 as
// PinHole (k1, k2, p1, p2; both cameras of one type); other models are refused. One or two
// cameras (selectCameras picks one of a larger rig). The settings ORB-SLAM3 also requires
// that no calibration holds (Camera.fps, Camera.RGB, Stereo.ThDepth, the overlapping
// columns as the whole image, ORBextractor.*, Viewer.*) are its examples' values, under a
// comment that says so. ORB-SLAM3 1.0 reads the second camera's k1..k4 from the Camera1
// keys (Settings.cc, readCamera2): when the two cameras' coefficients differ this is the
// warning orbslam3_camera2_distortion.
//
// Read: Camera.type "KannalaBrandt8" (kannala_brandt) or "PinHole" (Camera1.k1, k2, p1,
// p2 and an optional k3: fslab's mei with xi = 0, read when k3 is absent or 0, as ROS's
// plumb_bob), one camera or two (Camera2.* with its own k1.. keys, and Stereo.T_c1_c2,
// 4x4, dt f or d, last row 0 0 0 1, a rotation to 1e-5), Camera.width, Camera.height.
// Other types (Rectified, the pre-1.0 Camera.fx layout) are refused naming them. The
// keys that are no calibration (Camera.fps, ORBextractor.*, ...) are not read. World =
// the first camera.
#pragma once

#include <filesystem>
#include <vector>

#include "core/io/report.h"
#include "core/io/rig.h"

namespace fslab {

Rig readOrbSlam3Settings(const std::filesystem::path& path);
void writeOrbSlam3Settings(const std::filesystem::path& path, const Rig& rig, std::vector<Warning>* warnings);

}  // namespace fslab
