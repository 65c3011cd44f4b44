#include "core/calib/colmap_format.h"

#include <sstream>

#include "core/calib/interop_detail.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;
using namespace interop_detail;

void writeColmapCameras(const fs::path& path, const Rig& rig) {
  if (rig.cameras.empty()) throw InputError("a COLMAP camera list needs a camera, the rig has none");
  std::ostringstream out;
  out << "# Camera list with one line of data per camera:\n";
  out << "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n";
  out << "# Number of cameras: " << rig.cameras.size() << "\n";
  out << "# Written by fslab-cli convert: cameras";
  for (size_t i = 0; i < rig.cameras.size(); ++i) out << " " << i + 1 << " = " << rig.cameras[i].name;
  out << "; cx, cy with COLMAP's (0.5, 0.5) pixel centre\n";
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCamera& cam = rig.cameras[i];
    const CameraModel& m = cam.model;
    std::string model;
    std::vector<double> d;
    if (const auto k = fisheyeCoeffs(m)) {
      model = "OPENCV_FISHEYE", d = *k;
    } else if (isPinholeRadtan(m)) {
      model = "OPENCV", d = m.coeffs;
    } else {
      throwNoForm(rig, i, "COLMAP", "OPENCV_FISHEYE is kannala_brandt or equidistant, OPENCV is mei with xi = 0");
    }
    std::vector<double> params = {m.fx, m.fy, m.cx + 0.5, m.cy + 0.5};
    params.insert(params.end(), d.begin(), d.end());
    out << i + 1 << " " << model << " " << cam.width << " " << cam.height;
    for (double x : params) out << " " << numberText(x);
    out << "\n";
  }
  writeFileAtomic(path, out.str());
}

}  // namespace fslab
