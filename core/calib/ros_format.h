// ROS camera_info YAML (sensor_msgs/CameraInfo as camera_calibration_parsers writes it):
//   image_width, image_height, camera_name,
//   camera_matrix {rows: 3, cols: 3, data: K}, distortion_model, distortion_coefficients
//   {rows: 1, cols: n, data: D}, rectification_matrix {3x3: R}, projection_matrix {3x4: P}.
// Models: `equidistant` (D = k1..k4) is OpenCV's cv::fisheye, fslab's kannala_brandt;
// `plumb_bob` (D = k1, k2, p1, p2, k3) is a pinhole with radial-tangential distortion,
// fslab's mei with xi = 0, read when k3 = 0 (mei has no k3; other k3 are refused).
// The ROS fisheye calibrator of image_pipeline pull request 439 wrote `plumb_bob` beside
// the four cv::fisheye coefficients: a plumb_bob with 4 coefficients is read as
// kannala_brandt, with the warning ros_plumb_bob_fisheye naming the file.
//
// One file is one camera ("left"); its R and P describe the rectified image and are not
// read. Two files (left, right) are a stereo pair whose R and P are stereoRectify's:
// R rotates each camera's frame into the common rectified frame, and the right P's
// P[0][3] = -f' B (P[1][3] = -f' B_y for a vertical pair) with the right camera's centre at
// (B, B_y, 0) in the left rectified frame. So right_from_left = R_r^T [R_l | -(B, B_y, 0)],
// world = the left camera.
//
// Written: one camera a file (selectCameras picks it), R = identity, P = [K | 0] as a
// monocular calibration writes them; kannala_brandt and equidistant (k = 0) as
// equidistant, mei with xi = 0 as plumb_bob (k3 = 0). Other models are refused.
//
// Written as a pair (a rig of two cameras, left then right): each camera's R and P are
// stereoRectify's on the rig's K, D, R = right_from_left's rotation and T its translation
// (X_right = R X_left + T), with flags CALIB_ZERO_DISPARITY (the two principal points
// equal: zero disparity at infinity) and the new image size the image's: for equidistant
// cv::fisheye::stereoRectify with balance 0 and fov_scale 1 (f' = f'y = f'x the smaller of
// the two cameras' estimateNewCameraMatrixForUndistortRectify focal lengths, c' their
// principal points' mean), for plumb_bob cv::stereoRectify with alpha 0 (the rectified
// image holds valid pixels only). Both cameras need the same model family, the same image
// size and poses. The existing pair reader reads the files back to the rig.
#pragma once

#include <array>
#include <string>

#include <filesystem>
#include <vector>

#include "core/io/report.h"
#include "core/io/rig.h"

namespace fslab {

// One file (a camera "left") or two (left, right; the relation from their R and P).
Rig readRosCameraInfo(const std::vector<std::filesystem::path>& paths, std::vector<Warning>* warnings);
// A rig of one camera. Atomic.
void writeRosCameraInfo(const std::filesystem::path& path, const Rig& rig);
// The two camera_info texts (left, right) of a rig of two cameras, stereo-rectified as above.
std::array<std::string, 2> rosStereoCameraInfo(const Rig& rig);
// Both files, each atomic.
void writeRosCameraInfoPair(const std::filesystem::path& left, const std::filesystem::path& right, const Rig& rig);

}  // namespace fslab
