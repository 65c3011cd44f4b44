// mrcal .cameramodel files (mrcal 2.2, "cameramodel file formats"): a Python dict literal
//   {'lensmodel': 'LENSMODEL_...', 'intrinsics': [fx, fy, cx, cy, distortion...],
//    'extrinsics': rt_cam_ref [rx, ry, rz, tx, ty, tz], 'imagersize': [w, h], ...}
// with # comments; rt_cam_ref is a Rodrigues rotation r and translation t with
// x_cam = R(r) x_ref + t. One camera a file. Pixels as fslab's ((0, 0) the centre of the
// top-left pixel, as mrcal's OpenCV models with OpenCV's K).
//
// fslab models that are mrcal models exactly, read and written:
//   LENSMODEL_STEREOGRAPHIC  = stereographic (g = 2 tan(theta / 2))
//   LENSMODEL_OPENCV4        = mei with xi = 0 (a pinhole with k1, k2, p1, p2)
// and read only (written as OPENCV4): LENSMODEL_PINHOLE (mei, xi = 0, no distortion),
// LENSMODEL_OPENCV5 with k3 = 0, LENSMODEL_OPENCV8 with k3..k6 = 0. Every other lens model
// (OPENCV5/8 with those terms, OPENCV12, LATLON, LONLAT, CAHVOR, CAHVORE,
// SPLINED_STEREOGRAPHIC) and every other fslab model (kannala_brandt, equidistant, ...;
// mrcal 2.2 has no Kannala-Brandt) is refused, naming it: a fitted splined model is
// later work. Other keys (valid_intrinsics_region, optimization_inputs, ...) are not read.
// The rig's world is mrcal's reference frame: the camera's pose is R(r)^T, -R(r)^T t.
#pragma once

#include <filesystem>

#include "core/io/rig.h"

namespace fslab {

// A rig of one camera "left".
Rig readMrcalCameraModel(const std::filesystem::path& path);
// A rig of one camera. Atomic.
void writeMrcalCameraModel(const std::filesystem::path& path, const Rig& rig);

}  // namespace fslab
