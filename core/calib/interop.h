// Calibration files of other tools, as rigs (world = the first camera's frame):
//
// OpenCV FileStorage (YAML or XML), as cv::fisheye / cv::omnidir results are saved:
//   image_width, image_height (ints); mono: K (3x3), D (4), stereo: K1, D1, K2, D2, R, T with
//   X_right = R X_left + T (cv::fisheye::stereoCalibrate). Optional xi (or xi1, xi2): the
//   cv::omnidir (mei) model, D = [k1, k2, p1, p2]; without it D is cv::fisheye's
//   kannala_brandt [k1..k4]. Also read: camera_matrix / distortion_coefficients (OpenCV's
//   calibration sample), image_size or imageSize [w, h]. We write a `model` key beside them.
// Kalibr camchain.yaml: cam0, cam1, ... with camera_model / distortion_model pinhole-equi
//   (kannala_brandt), omni-radtan (mei), ds-none (double_sphere), eucm-none (eucm);
//   intrinsics as Kalibr orders them ([fu fv pu pv], [xi fu fv pu pv],
//   [xi alpha fu fv pu pv], [alpha beta fu fv pu pv]); resolution [w, h]; T_cn_cnm1 =
//   cam_n_from_cam_(n-1) (4x4).
// OCamCalib calib_results.txt: import only (core/camera/ocam_import.h).
// fslab rig JSON (core/io/rig.h).
//
// Camera names: one camera "left"; two "left", "right"; more: "cam2", ... Imported models
// carry no field of view: they get the largest over which the mapping is monotonic and
// inside the image (spec, "Camera models").
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/io/rig.h"

namespace fslab {

enum class CalibFileFormat { kRig, kOpenCv, kKalibr, kOcam };

std::string formatName(CalibFileFormat f);
// "rig", "opencv", "kalibr", "ocam"; nullopt otherwise.
std::optional<CalibFileFormat> formatFromName(const std::string& name);

// By extension and content: .json rig, .txt OCamCalib, .xml OpenCV, .yaml/.yml Kalibr when
// it holds a top-level cam0, else OpenCV.
CalibFileFormat detectInputFormat(const std::filesystem::path& path);
// By extension: .json rig, .xml OpenCV, .yaml/.yml Kalibr when the name contains
// "camchain", else OpenCV. InputError for .txt (OCamCalib is import-only) and others.
CalibFileFormat outputFormatFor(const std::filesystem::path& path);

Rig readCalibrationFile(const std::filesystem::path& path, CalibFileFormat format);
// Atomic write. InputError naming the camera when its model has no form in the format.
void writeCalibrationFile(const std::filesystem::path& path, const Rig& rig, CalibFileFormat format);

// The field of view an imported model gets (see above); sets model->max_fov_deg.
void setFovFromImage(CameraModel* model, int width, int height);

}  // namespace fslab
