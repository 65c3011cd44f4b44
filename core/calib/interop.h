// Calibration files of other tools, as rigs (world = the first camera's frame unless the
// file says otherwise). docs/formats.md, "convert", is the user's description of each.
//
// rig      fslab rig JSON (core/io/rig.h).
// opencv   OpenCV FileStorage (YAML or XML), as cv::fisheye / cv::omnidir results are saved:
//   image_width, image_height (ints); mono: K (3x3), D (4), stereo: K1, D1, K2, D2, R, T with
//   X_right = R X_left + T (cv::fisheye::stereoCalibrate). Optional xi (or xi1, xi2): the
//   cv::omnidir (mei) model, D = [k1, k2, p1, p2]; without it D is cv::fisheye's
//   kannala_brandt [k1..k4]. Also read: camera_matrix / distortion_coefficients (OpenCV's
//   calibration sample), image_size or imageSize [w, h]. We write a `model` key beside them.
// kalibr   Kalibr camchain.yaml: cam0, cam1, ... with camera_model / distortion_model
//   pinhole-equi (kannala_brandt), omni-radtan (mei), ds-none (double_sphere), eucm-none
//   (eucm); intrinsics as Kalibr orders them ([fu fv pu pv], [xi fu fv pu pv],
//   [xi alpha fu fv pu pv], [alpha beta fu fv pu pv]); resolution [w, h]; T_cn_cnm1 =
//   cam_n_from_cam_(n-1) (4x4).
// ocam     OCamCalib calib_results.txt: import only (core/camera/ocam_import.h).
// ros      ROS camera_info YAML, one camera a file, or a stereo pair from two files
//   (core/calib/ros_format.h).
// mrcal    mrcal .cameramodel, one camera (core/calib/mrcal_format.h).
// orbslam3 ORB-SLAM3 settings YAML, KannalaBrandt8 and PinHole (core/calib/orbslam3_format.h).
// basalt   basalt calibration JSON, kb4 / ds / eucm (core/calib/basalt_format.h).
// colmap   COLMAP cameras.txt (core/calib/colmap_format.h); read without poses but the first.
//
// Camera names: one camera "left"; two "left", "right"; more: "cam2", ... Imported models
// carry no field of view: they get the largest over which the mapping is monotonic and
// inside the image (spec, "Camera models").
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/io/report.h"
#include "core/io/rig.h"

namespace fslab {

enum class CalibFileFormat { kRig, kOpenCv, kKalibr, kOcam, kRos, kMrcal, kOrbSlam3, kBasalt, kColmap };

std::string formatName(CalibFileFormat f);
// A format's name ("rig", "opencv", "kalibr", "ocam", "ros", "mrcal", "orbslam3", "basalt",
// "colmap"); nullopt otherwise.
std::optional<CalibFileFormat> formatFromName(const std::string& name);
// "rig, opencv, ..." of the formats that can be read (`writable` false) or written.
std::string formatNames(bool writable);
bool canRead(CalibFileFormat f);
bool canWrite(CalibFileFormat f);
// The most cameras one file of the format holds (0: no limit).
size_t maxCameras(CalibFileFormat f);

// By extension, then by content where the extension does not say: .json rig (basalt with
// "value0" and "T_imu_cam" and no "fslab.rig.v1"), .cameramodel mrcal, .txt OCamCalib
// (COLMAP when it reads as a camera list), .xml OpenCV; .yaml/.yml: Kalibr with a
// top-level cam0, ROS with camera_matrix and distortion_model, ORB-SLAM3 with Camera.type
// or Camera1.fx, else OpenCV. Another extension or none: by the first bytes (a JSON object
// with "fslab.rig.v1" rig, with "value0" and "T_imu_cam" basalt, a Python dict with
// 'lensmodel' mrcal, a "# Camera list" line COLMAP, YAML as above). InputError naming the
// file when nothing fits.
CalibFileFormat detectInputFormat(const std::filesystem::path& path);
// By name: .json rig, .xml OpenCV, .cameramodel mrcal, cameras.txt COLMAP, .yaml/.yml
// Kalibr when the name contains "camchain", else OpenCV. ROS, ORB-SLAM3 and basalt files
// need --out-format (their extensions say nothing). InputError for .txt (OCamCalib is
// import-only) and others.
CalibFileFormat outputFormatFor(const std::filesystem::path& path);

// Reads one file. Things a file says that are read by an assumption (the ROS fisheye
// calibrator's plumb_bob beside Kannala-Brandt coefficients) are appended to `warnings`.
Rig readCalibrationFile(const std::filesystem::path& path, CalibFileFormat format,
                        std::vector<Warning>* warnings = nullptr);
// One file, or two of a format that describes one camera a file (ros: left, right).
Rig readCalibrationFiles(const std::vector<std::filesystem::path>& paths, CalibFileFormat format,
                         std::vector<Warning>* warnings = nullptr);
// Each file's format detected (detectInputFormat), then read: one file, or two ROS
// camera_info files as a pair (InputError when two files are not that). The app's Open rig
// and dropped files, and convert without --in-format. *format (if given) is what was read.
Rig readDetectedFiles(const std::vector<std::filesystem::path>& paths, std::vector<Warning>* warnings,
                      CalibFileFormat* format = nullptr);
// Atomic write. InputError naming the camera when its model has no form in the format,
// or when the rig has more cameras than the format holds. What the peer tool will read
// differently from the rig (ORB-SLAM3's second camera's distortion) goes to `warnings`.
void writeCalibrationFile(const std::filesystem::path& path, const Rig& rig, CalibFileFormat format,
                          std::vector<Warning>* warnings = nullptr);

// The cameras that go to a file of `format`: the one named `camera` (InputError "--camera:
// no camera 'x' in the rig (left, right)"), or with `camera` empty the whole rig, which
// must fit the format (InputError "--camera: a ros file holds one camera, the rig has 2
// (left, right): name one with --camera"). The chosen camera keeps its pose.
Rig selectCameras(const Rig& rig, const std::string& camera, CalibFileFormat format);

// The field of view an imported model gets (see above); sets model->max_fov_deg.
void setFovFromImage(CameraModel* model, int width, int height);

}  // namespace fslab
