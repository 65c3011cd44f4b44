// COLMAP cameras.txt (COLMAP's text model: "# Camera list with one line of data per
// camera", then "CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]"): camera ids 1, 2, ... in the rig's
// order. kannala_brandt is OPENCV_FISHEYE (fx, fy, cx, cy, k1, k2, k3, k4), equidistant
// OPENCV_FISHEYE with k = 0, mei with xi = 0 OPENCV (fx, fy, cx, cy, k1, k2, p1, p2); other
// models are refused. COLMAP puts (0.5, 0.5) at the centre of the top-left pixel, fslab
// (0, 0): its cx, cy are fslab's + 0.5. Poses are not in cameras.txt (COLMAP keeps them
// per image); one camera or all (selectCameras picks one).
#pragma once

#include <filesystem>

#include "core/io/rig.h"

namespace fslab {

void writeColmapCameras(const std::filesystem::path& path, const Rig& rig);

}  // namespace fslab
