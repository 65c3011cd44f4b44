// Reading OCamCalib's calib_results.txt (Scaramuzza's toolbox export) into an ocam model.
//
// The file holds, after '#' comment lines: the length of pol then pol (a0..aN,
// cam2world), the length of invpol then invpol (world2cam), the centre as "row column"
// (xc yc, 0-based), the affine "c d e", and the image size "height width". See
// ocam_model.h for how OCam's row/column frame maps to ours (cx = yc, cy = xc).
#pragma once

#include <filesystem>

#include <Eigen/Core>

#include "core/camera/camera_model.h"

namespace fslab {

// The file carries no field of view: max_fov_deg is set to twice maxThetaInImage() over
// the file's image size. Throws InputError naming the file and what is wrong.
// *image_size (optional) receives [width, height].
CameraModel readOcamCalibTxt(const std::filesystem::path& path,
                             Eigen::Vector2i* image_size = nullptr);

}  // namespace fslab
