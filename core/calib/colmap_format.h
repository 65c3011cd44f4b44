// COLMAP cameras.txt (COLMAP's text model: "# Camera list with one line of data per
// camera", then "CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]"): camera ids 1, 2, ... in the rig's
// order. kannala_brandt is OPENCV_FISHEYE (fx, fy, cx, cy, k1, k2, k3, k4), equidistant
// OPENCV_FISHEYE with k = 0, mei with xi = 0 OPENCV (fx, fy, cx, cy, k1, k2, p1, p2); other
// models are refused. COLMAP puts (0.5, 0.5) at the centre of the top-left pixel, fslab
// (0, 0): its cx, cy are fslab's + 0.5. Poses are not in cameras.txt (COLMAP keeps them
// per image); one camera or all (selectCameras picks one).
//
// Read: every line that is not blank or a "#" comment is a camera, ids positive and
// distinct, the rig's order the file's. OPENCV_FISHEYE is kannala_brandt, OPENCV mei with
// xi = 0, FULL_OPENCV (k1, k2, p1, p2, k3..k6) that too when k3..k6 = 0 (other values are
// refused, as mrcal's OPENCV8 and ROS's plumb_bob), PINHOLE (fx, fy, cx, cy) mei with
// xi = 0 and no distortion; other models are refused naming them. cx, cy are COLMAP's
// - 0.5. The first camera is the world (pose identity); the others have no pose (COLMAP
// keeps poses per image), the warning colmap_no_poses.
#pragma once

#include <filesystem>
#include <vector>

#include "core/io/report.h"
#include "core/io/rig.h"

namespace fslab {

Rig readColmapCameras(const std::filesystem::path& path, std::vector<Warning>* warnings);
void writeColmapCameras(const std::filesystem::path& path, const Rig& rig);

}  // namespace fslab
