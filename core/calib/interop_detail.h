// The pieces that the readers and writers of other tools' calibration files share
// (core/calib/interop.cpp and the core/calib/*_format.cpp files). Not for other callers.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/io/report.h"
#include "core/io/rig.h"

namespace fslab::interop_detail {

// Camera names of an imported rig of n cameras: "left"; "left", "right"; "cam2", ...
std::string cameraName(size_t i, size_t n);

// camera_from_world of a rig camera (world_from_camera pose; absent = identity).
Eigen::Isometry3d camFromWorld(const RigCamera& c);
// cam_b_from_cam_a of two rig cameras.
Eigen::Isometry3d bFromA(const RigCamera& a, const RigCamera& b);
Pose poseFromWorldFromCam(const Eigen::Isometry3d& world_from_cam);
// InputError "<what>: not a rotation matrix" unless R is orthonormal (1e-5) with det > 0.
void checkRotation(const Eigen::Matrix3d& R, const std::string& what);

// The numbers of a node: a number, a sequence (nested), or an opencv-matrix.
std::vector<double> flatNumbers(const cv::FileNode& n, const std::string& what);
// Exactly `count` finite numbers under `key`; InputError "<where><key>: ..." otherwise.
std::vector<double> numbers(const cv::FileNode& n, const std::string& where, const std::string& key,
                            size_t count);

// Validates an imported camera's model (messages prefixed with `where`) and gives it the
// field of view over which it is monotonic and inside the image.
void finishImportedCamera(RigCamera* cam, const std::string& where);

// "[a, b, c]" with every double written to round-trip (%.17g: Kalibr's writer).
std::string listText(const std::vector<double>& v);
// One double in the fewest digits that read back to it (290.738946, not 290.73894599999999).
std::string numberText(double x);
// "[a, b, c]" of numberText.
std::string shortListText(const std::vector<double>& v);
std::string lower(std::string s);
// "left, right"
std::string cameraNames(const Rig& rig);

// mei with xi = 0: a pinhole with OpenCV's radial-tangential k1, k2, p1, p2.
bool isPinholeRadtan(const CameraModel& m);

// InputError "cameras[i].model: TYPE has no FORMAT form (WHAT)" for a model a format
// cannot hold.
[[noreturn]] void throwNoForm(const Rig& rig, size_t i, const std::string& format, const std::string& what);

}  // namespace fslab::interop_detail
