#include "core/calib/orbslam3_format.h"

#include <cstdio>
#include <sstream>

#include "core/calib/interop_detail.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;
using namespace interop_detail;

namespace {

// k1..k4 of a model KannalaBrandt8 holds.
std::vector<double> kb8Coeffs(const Rig& rig, size_t i) {
  if (const auto k = fisheyeCoeffs(rig.cameras[i].model)) return *k;
  throwNoForm(rig, i, "ORB-SLAM3 KannalaBrandt8", "kannala_brandt, or equidistant with k1..k4 = 0");
}

// A float as ORB-SLAM3 will hold it, written so that it reads back to the same float.
std::string floatText(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(x)));
  return buf;
}

// A real as YAML types it (with a point or an exponent: 423.0, not 423, which
// cv::FileStorage reads as an int).
std::string realText(double x) {
  std::string s = numberText(x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

void writeOrbSlam3Settings(const fs::path& path, const Rig& rig, std::vector<Warning>* warnings) {
  if (rig.cameras.empty() || rig.cameras.size() > 2) {
    throw InputError("ORB-SLAM3 settings hold one camera or a stereo pair, the rig has " +
                     std::to_string(rig.cameras.size()));
  }
  const bool stereo = rig.cameras.size() == 2;
  if (stereo && (rig.cameras[0].width != rig.cameras[1].width || rig.cameras[0].height != rig.cameras[1].height)) {
    throw InputError("cameras[1].image_size: ORB-SLAM3 has one Camera.width and Camera.height for both cameras");
  }
  std::ostringstream out;
  out << "%YAML:1.0\n\n# Written by fslab-cli convert from an fslab rig: the calibration of ";
  out << (stereo ? rig.cameras[0].name + " (Camera1) and " + rig.cameras[1].name + " (Camera2)" : rig.cameras[0].name);
  out << ".\nFile.version: \"1.0\"\n\nCamera.type: \"KannalaBrandt8\"\n";
  std::vector<std::vector<double>> k;
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const CameraModel& m = rig.cameras[i].model;
    k.push_back(kb8Coeffs(rig, i));
    const std::string c = "Camera" + std::to_string(i + 1) + ".";
    out << "\n# " << rig.cameras[i].name << " (cv::fisheye K and D)\n";
    out << c << "fx: " << realText(m.fx) << "\n" << c << "fy: " << realText(m.fy) << "\n";
    out << c << "cx: " << realText(m.cx) << "\n" << c << "cy: " << realText(m.cy) << "\n";
    for (int j = 0; j < 4; ++j) out << c << "k" << j + 1 << ": " << realText(k[i][j]) << "\n";
  }
  const int w = rig.cameras[0].width, h = rig.cameras[0].height;
  if (stereo) {
    const Eigen::Matrix4d T = bFromA(rig.cameras[1], rig.cameras[0]).matrix();  // c1_from_c2
    out << "\n# c1_from_c2: the second camera's pose in the first camera's frame\n";
    out << "Stereo.T_c1_c2: !!opencv-matrix\n  rows: 4\n  cols: 4\n  dt: f\n  data: [";
    for (int i = 0; i < 16; ++i) out << (i ? ", " : "") << floatText(T(i / 4, i % 4));
    out << "]\n";
  }
  out << "\nCamera.width: " << w << "\nCamera.height: " << h << "\n";
  out << "\n# Not from the calibration: ORB-SLAM3's example values (Examples/Stereo/TUM-VI.yaml); set them for "
         "your cameras.\n";
  if (stereo) {
    for (const char* c : {"Camera1", "Camera2"}) {
      out << c << ".overlappingBegin: 0\n" << c << ".overlappingEnd: " << w - 1 << "\n";
    }
    out << "Stereo.ThDepth: 40.0\n";
  }
  out << "Camera.fps: 20\nCamera.RGB: 1\n";
  out << "ORBextractor.nFeatures: 1000\nORBextractor.scaleFactor: 1.2\nORBextractor.nLevels: 8\n"
         "ORBextractor.iniThFAST: 20\nORBextractor.minThFAST: 7\n";
  out << "Viewer.KeyFrameSize: 0.05\nViewer.KeyFrameLineWidth: 1.0\nViewer.GraphLineWidth: 1.0\n"
         "Viewer.PointSize: 2.0\nViewer.CameraSize: 0.05\nViewer.CameraLineWidth: 2.0\nViewer.ViewpointX: 0.0\n"
         "Viewer.ViewpointY: -10.0\nViewer.ViewpointZ: -0.1\nViewer.ViewpointF: 2000.0\n";
  writeFileAtomic(path, out.str());
  if (stereo && k[0] != k[1] && warnings) {
    warnings->push_back({"orbslam3_camera2_distortion",
                         "ORB-SLAM3 1.0 reads the second camera's k1..k4 from the Camera1 keys (src/Settings.cc, "
                         "readCamera2), so it will use " + rig.cameras[0].name + "'s distortion for " +
                         rig.cameras[1].name + " as well; the file holds each camera's own",
                         std::nullopt});
  }
}

}  // namespace fslab
