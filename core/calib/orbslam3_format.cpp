#include "core/calib/orbslam3_format.h"

#include <cstdio>
#include <sstream>

#include "core/calib/file_storage.h"
#include "core/calib/interop_detail.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;
using namespace interop_detail;

namespace {

// The distortion keys and values of camera i in a file of Camera.type `type`: k1..k4 of
// KannalaBrandt8, k1, k2, p1, p2 of PinHole (mei with xi = 0).
std::vector<std::pair<std::string, double>> distortionKeys(const Rig& rig, size_t i, const std::string& type) {
  const CameraModel& m = rig.cameras[i].model;
  std::vector<double> v;
  if (type == "PinHole" && isPinholeRadtan(m)) {
    v = m.coeffs;
    return {{"k1", v[0]}, {"k2", v[1]}, {"p1", v[2]}, {"p2", v[3]}};
  }
  if (const auto k = fisheyeCoeffs(m); k && type == "KannalaBrandt8") {
    v = *k;
    return {{"k1", v[0]}, {"k2", v[1]}, {"k3", v[2]}, {"k4", v[3]}};
  }
  throwNoForm(rig, i, "ORB-SLAM3 " + type,
              i == 0 ? "KannalaBrandt8 is kannala_brandt or equidistant, PinHole is mei with xi = 0"
                     : "both cameras need one Camera.type, the first camera's");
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

// One number under `key`, an int or a real as cv::FileStorage holds it.
double number(const cv::FileNode& f, const std::string& where, const std::string& key) {
  return numbers(f[key], where, key, 1)[0];
}

RigCamera readOrbCamera(const cv::FileNode& f, const std::string& where, const std::string& type, int index,
                        int count, int width, int height) {
  const std::string c = "Camera" + std::to_string(index + 1) + ".";
  RigCamera cam;
  cam.name = cameraName(index, count);
  cam.width = width, cam.height = height;
  CameraModel& m = cam.model;
  m.fx = number(f, where, c + "fx"), m.fy = number(f, where, c + "fy");
  m.cx = number(f, where, c + "cx"), m.cy = number(f, where, c + "cy");
  if (type == "KannalaBrandt8") {
    m.type = ModelType::kKannalaBrandt;
    for (const char* k : {"k1", "k2", "k3", "k4"}) m.coeffs.push_back(number(f, where, c + k));
  } else {
    m.type = ModelType::kMei;
    m.xi = 0.0;
    for (const char* k : {"k1", "k2", "p1", "p2"}) m.coeffs.push_back(number(f, where, c + k));
    if (!f[c + "k3"].empty()) {
      const double k3 = number(f, where, c + "k3");
      if (k3 != 0.0) {
        throw InputError(where + c + "k3: " + numberText(k3) +
                         ": fslab's pinhole radial-tangential model (mei with xi = 0) has k1, k2, p1, p2 only");
      }
    }
  }
  finishImportedCamera(&cam, where);
  return cam;
}

Rig readSettings(const fs::path& path) {
  const std::string where = path.string() + ": ";
  cv::FileStorage storage = openStorage(path, StorageSyntax::kYaml);
  const cv::FileNode f = storage.root();
  const cv::FileNode type_node = f["Camera.type"];
  if (type_node.empty()) throw InputError(where + "Camera.type: missing (KannalaBrandt8 or PinHole)");
  if (!type_node.isString()) throw InputError(where + "Camera.type: must be a string (KannalaBrandt8 or PinHole)");
  const std::string type = type_node;
  if (type != "KannalaBrandt8" && type != "PinHole") {
    throw InputError(where + "Camera.type: '" + type + "' is not read (KannalaBrandt8, PinHole)");
  }
  if (f["Camera1.fx"].empty()) {
    throw InputError(where + "Camera1.fx: missing (ORB-SLAM3 settings of File.version 1.0; the older Camera.fx "
                     "layout is not read)");
  }
  const double w = number(f, where, "Camera.width"), h = number(f, where, "Camera.height");
  limits::checkImageSize(w, h, where + "Camera.width, Camera.height");
  const bool stereo = !f["Camera2.fx"].empty();
  const int n = stereo ? 2 : 1;
  Rig rig;
  for (int i = 0; i < n; ++i) {
    rig.cameras.push_back(readOrbCamera(f, where, type, i, n, static_cast<int>(w), static_cast<int>(h)));
  }
  rig.cameras[0].pose = Pose();
  if (stereo) {
    const auto T = numbers(f["Stereo.T_c1_c2"], where, "Stereo.T_c1_c2", 16);
    const Eigen::Matrix4d M = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T.data());
    if (M(3, 0) != 0.0 || M(3, 1) != 0.0 || M(3, 2) != 0.0 || M(3, 3) != 1.0) {
      throw InputError(where + "Stereo.T_c1_c2: the last row must be 0 0 0 1");
    }
    checkRotation(M.topLeftCorner<3, 3>(), where + "Stereo.T_c1_c2");
    Eigen::Isometry3d left_from_right = Eigen::Isometry3d::Identity();
    left_from_right.linear() = M.topLeftCorner<3, 3>();
    left_from_right.translation() = M.topRightCorner<3, 1>();
    rig.cameras[1].pose = poseFromWorldFromCam(left_from_right);
  } else if (!f["Stereo.T_c1_c2"].empty()) {
    throw InputError(where + "Stereo.T_c1_c2: given without Camera2.* (a second camera)");
  }
  return rig;
}

}  // namespace

Rig readOrbSlam3Settings(const fs::path& path) {
  return readStorage(path, [&] { return readSettings(path); });
}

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
  const std::string type = isPinholeRadtan(rig.cameras[0].model) ? "PinHole" : "KannalaBrandt8";
  out << ".\nFile.version: \"1.0\"\n\nCamera.type: \"" << type << "\"\n";
  std::vector<std::vector<std::pair<std::string, double>>> k;
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const CameraModel& m = rig.cameras[i].model;
    k.push_back(distortionKeys(rig, i, type));
    const std::string c = "Camera" + std::to_string(i + 1) + ".";
    out << "\n# " << rig.cameras[i].name
        << (type == "PinHole" ? " (pinhole K, radial-tangential k1, k2, p1, p2)\n" : " (cv::fisheye K and D)\n");
    out << c << "fx: " << realText(m.fx) << "\n" << c << "fy: " << realText(m.fy) << "\n";
    out << c << "cx: " << realText(m.cx) << "\n" << c << "cy: " << realText(m.cy) << "\n";
    for (const auto& [key, value] : k[i]) out << c << key << ": " << realText(value) << "\n";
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
  if (stereo && type == "KannalaBrandt8" && k[0] != k[1] && warnings) {
    warnings->push_back({"orbslam3_camera2_distortion",
                         "ORB-SLAM3 1.0 reads the second camera's k1..k4 from the Camera1 keys (src/Settings.cc, "
                         "readCamera2), so it will use " + rig.cameras[0].name + "'s distortion for " +
                         rig.cameras[1].name + " as well; the file holds each camera's own",
                         std::nullopt});
  }
}

}  // namespace fslab
