#include "core/calib/interop.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/calib/file_storage.h"
#include "core/calib/basalt_format.h"
#include "core/calib/colmap_format.h"
#include "core/calib/interop_detail.h"
#include "core/calib/mrcal_format.h"
#include "core/calib/orbslam3_format.h"
#include "core/calib/ros_format.h"
#include "core/camera/ocam_import.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;

namespace interop_detail {

std::string cameraName(size_t i, size_t n) {
  if (i == 0) return "left";
  if (i == 1 && n == 2) return "right";
  return i == 1 ? "right" : "cam" + std::to_string(i);
}

Eigen::Isometry3d camFromWorld(const RigCamera& c) {
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  if (c.pose) {
    w.linear() = c.pose->orientation.toRotationMatrix();
    w.translation() = c.pose->position;
  }
  return w.inverse();
}

Eigen::Isometry3d bFromA(const RigCamera& a, const RigCamera& b) {
  return camFromWorld(b) * camFromWorld(a).inverse();
}

Pose poseFromWorldFromCam(const Eigen::Isometry3d& w) {
  Pose p;
  p.orientation = Eigen::Quaterniond(w.linear()).normalized();
  p.position = w.translation();
  return p;
}

void checkRotation(const Eigen::Matrix3d& R, const std::string& what) {
  if (!R.allFinite() || (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-5 || R.determinant() < 0) {
    throw InputError(what + ": not a rotation matrix");
  }
}

std::vector<double> flatNumbers(const cv::FileNode& n, const std::string& what) {
  std::vector<double> v;
  if (n.isMap()) {
    v = matrixValues(n, what);
  } else if (n.isSeq()) {
    for (cv::FileNodeIterator it = n.begin(); it != n.end(); ++it) {
      const std::vector<double> sub = flatNumbers(*it, what);
      v.insert(v.end(), sub.begin(), sub.end());
    }
  } else if (n.isReal() || n.isInt()) {
    v.push_back(static_cast<double>(n));
  }
  return v;
}

std::vector<double> numbers(const cv::FileNode& n, const std::string& where, const std::string& key,
                            size_t count) {
  if (n.empty() || n.isNone()) throw InputError(where + key + ": missing");
  std::vector<double> v = flatNumbers(n, where + key);
  if (v.size() != count) {
    throw InputError(where + key + ": needs " + std::to_string(count) + " numbers, got " +
                     std::to_string(v.size()));
  }
  for (double x : v) {
    if (!std::isfinite(x)) throw InputError(where + key + ": must be finite");
  }
  return v;
}

void finishImportedCamera(RigCamera* cam, const std::string& where) {
  try {
    cam->model.max_fov_deg = 359.0;
    cam->model.validate();
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  setFovFromImage(&cam->model, cam->width, cam->height);
}

std::string numberText(double x) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::string listText(const std::vector<double>& v) {
  std::string s = "[";
  char buf[40];
  for (size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", v[i]);
    s += (i ? ", " : "") + std::string(buf);
  }
  return s + "]";
}

std::string shortListText(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + numberText(v[i]);
  return s + "]";
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string cameraNames(const Rig& rig) {
  std::string s;
  for (const RigCamera& c : rig.cameras) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

bool isPinholeRadtan(const CameraModel& m) { return m.type == ModelType::kMei && m.xi == 0.0; }

void throwNoForm(const Rig& rig, size_t i, const std::string& format, const std::string& what) {
  throw InputError("cameras[" + std::to_string(i) + "].model (" + rig.cameras[i].name + "): " +
                   std::string(modelTypeName(rig.cameras[i].model.type)) + " has no " + format + " form (" + what +
                   ")");
}

}  // namespace interop_detail

namespace {
using namespace interop_detail;

// ---- OpenCV FileStorage -------------------------------------------------------------

Rig readOpenCv(const fs::path& path) {
  const std::string where = path.string() + ": ";
  cv::FileStorage f = openStorage(path);
  // Sizes are checked as read (doubles), before they are narrowed to int.
  Eigen::Vector2i size(0, 0);
  if (!f["image_width"].empty()) {
    if (f["image_height"].empty()) throw InputError(where + "image_height: missing (a rig needs the image size)");
    const double w = numbers(f["image_width"], where, "image_width", 1)[0];
    const double h = numbers(f["image_height"], where, "image_height", 1)[0];
    limits::checkImageSize(w, h, where + "image_width, image_height");
    size = Eigen::Vector2i(static_cast<int>(w), static_cast<int>(h));
  } else {
    for (const char* key : {"image_size", "imageSize"}) {
      if (f[key].empty()) continue;
      const auto v = numbers(f[key], where, key, 2);
      limits::checkImageSize(v[0], v[1], where + key);
      size = Eigen::Vector2i(static_cast<int>(v[0]), static_cast<int>(v[1]));
    }
  }
  if (size.minCoeff() <= 0) {
    throw InputError(where + "image_width, image_height: missing (a rig needs the image size)");
  }
  const bool stereo = !f["K1"].empty();
  const char* kK[2] = {stereo ? "K1" : (f["K"].empty() ? "camera_matrix" : "K"), "K2"};
  const char* kD[2] = {stereo ? "D1" : (f["D"].empty() ? "distortion_coefficients" : "D"), "D2"};
  const char* kXi[2] = {stereo ? "xi1" : "xi", "xi2"};
  Rig rig;
  const int n = stereo ? 2 : 1;
  for (int c = 0; c < n; ++c) {
    RigCamera cam;
    cam.name = cameraName(c, n);
    cam.width = size.x(), cam.height = size.y();
    const auto K = numbers(f[kK[c]], where, kK[c], 9);
    if (K[1] != 0.0) throw InputError(where + kK[c] + ": skew is not supported (K[0][1] must be 0)");
    cam.model.fx = K[0], cam.model.cx = K[2], cam.model.fy = K[4], cam.model.cy = K[5];
    cam.model.coeffs = numbers(f[kD[c]], where, kD[c], 4);
    cv::FileNode xi = f[kXi[c]];
    if (xi.empty() && stereo) xi = f["xi"];
    if (!xi.empty()) {
      cam.model.type = ModelType::kMei;
      cam.model.xi = numbers(xi, where, kXi[c], 1)[0];
    } else {
      cam.model.type = ModelType::kKannalaBrandt;
    }
    const cv::FileNode model = f["model"];
    if (!model.empty() && model.isString() &&
        std::string(model) != std::string(modelTypeName(cam.model.type))) {
      throw InputError(where + "model: '" + std::string(model) + "' does not match the keys (" +
                       std::string(modelTypeName(cam.model.type)) + ")");
    }
    finishImportedCamera(&cam, where);
    cam.pose = Pose();
    rig.cameras.push_back(std::move(cam));
  }
  if (stereo) {
    const auto R = numbers(f["R"], where, "R", 9);
    const auto T = numbers(f["T"], where, "T", 3);
    Eigen::Isometry3d right_from_left = Eigen::Isometry3d::Identity();
    right_from_left.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
    right_from_left.translation() = Eigen::Vector3d(T[0], T[1], T[2]);
    const Eigen::Matrix3d Rm = right_from_left.linear();
    if ((Rm * Rm.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-5 || Rm.determinant() < 0) {
      throw InputError(where + "R: not a rotation matrix");
    }
    rig.cameras[1].pose = poseFromWorldFromCam(right_from_left.inverse());
  }
  return rig;
}

void writeOpenCv(const fs::path& path, const Rig& rig) {
  if (rig.cameras.empty() || rig.cameras.size() > 2) {
    throw InputError("OpenCV FileStorage holds one camera or a stereo pair, the rig has " +
                     std::to_string(rig.cameras.size()));
  }
  const bool stereo = rig.cameras.size() == 2;
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    const CameraModel& m = rig.cameras[c].model;
    if (m.type != ModelType::kKannalaBrandt && m.type != ModelType::kMei) {
      throw InputError("cameras[" + std::to_string(c) + "].model: " + std::string(modelTypeName(m.type)) +
                       " has no OpenCV FileStorage form (cv::fisheye is kannala_brandt, cv::omnidir "
                       "is mei); write a Kalibr camchain or a rig");
    }
    if (m.type != rig.cameras[0].model.type) {
      throw InputError("cameras[1].model: both cameras need the same model type in OpenCV FileStorage");
    }
  }
  if (stereo && (rig.cameras[0].width != rig.cameras[1].width || rig.cameras[0].height != rig.cameras[1].height)) {
    throw InputError("cameras[1].image_size: OpenCV's stereo calibration has one image size for both cameras");
  }
  writeFileAtomic(path, [&](const fs::path& tmp) {
    cv::FileStorage f(tmp.string(), cv::FileStorage::WRITE);
    f << "image_width" << rig.cameras[0].width << "image_height" << rig.cameras[0].height;
    f << "model" << std::string(modelTypeName(rig.cameras[0].model.type));
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      const CameraModel& m = rig.cameras[c].model;
      const cv::Matx33d K(m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
      const cv::Mat D = cv::Mat(m.coeffs, true).reshape(1, 1);
      f << (stereo ? (c == 0 ? "K1" : "K2") : "K") << cv::Mat(K);
      f << (stereo ? (c == 0 ? "D1" : "D2") : "D") << D;
      if (m.type == ModelType::kMei) f << (stereo ? (c == 0 ? "xi1" : "xi2") : "xi") << m.xi;
    }
    if (stereo) {
      const Eigen::Isometry3d rfl = camFromWorld(rig.cameras[1]) * camFromWorld(rig.cameras[0]).inverse();
      cv::Matx33d R;
      for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = rfl.linear()(i / 3, i % 3);
      const cv::Vec3d T(rfl.translation().x(), rfl.translation().y(), rfl.translation().z());
      f << "R" << cv::Mat(R) << "T" << cv::Mat(T);
    }
  });
}

// ---- Kalibr camchain ----------------------------------------------------------------

Rig readKalibr(const fs::path& path) {
  // Plain YAML as PyYAML writes it (no %YAML line; block sequences at their key's
  // indentation), read by yaml-cpp (core/calib/file_storage.h).
  cv::FileStorage f = openStorage(path, StorageSyntax::kYaml);
  Rig rig;
  std::vector<cv::FileNode> nodes;
  for (int i = 0; !f["cam" + std::to_string(i)].empty(); ++i) nodes.push_back(f["cam" + std::to_string(i)]);
  if (nodes.empty()) throw InputError(path.string() + ": no cam0 (not a Kalibr camchain)");
  Eigen::Isometry3d world_from_prev = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < nodes.size(); ++i) {
    const std::string where = path.string() + ": cam" + std::to_string(i) + ".";
    const cv::FileNode& n = nodes[i];
    const std::string cm = n["camera_model"].isString() ? std::string(n["camera_model"]) : "";
    const std::string dm = n["distortion_model"].isString() ? std::string(n["distortion_model"]) : "none";
    RigCamera cam;
    cam.name = cameraName(i, nodes.size());
    const auto res = numbers(n["resolution"], where, "resolution", 2);
    limits::checkImageSize(res[0], res[1], where + "resolution");
    cam.width = static_cast<int>(res[0]), cam.height = static_cast<int>(res[1]);
    CameraModel& m = cam.model;
    auto setK = [&](const std::vector<double>& v, size_t at) {
      m.fx = v[at], m.fy = v[at + 1], m.cx = v[at + 2], m.cy = v[at + 3];
    };
    if (cm == "pinhole" && dm == "equidistant") {
      m.type = ModelType::kKannalaBrandt;
      setK(numbers(n["intrinsics"], where, "intrinsics", 4), 0);
      m.coeffs = numbers(n["distortion_coeffs"], where, "distortion_coeffs", 4);
    } else if (cm == "omni" && dm == "radtan") {
      m.type = ModelType::kMei;
      const auto v = numbers(n["intrinsics"], where, "intrinsics", 5);
      m.xi = v[0];
      setK(v, 1);
      m.coeffs = numbers(n["distortion_coeffs"], where, "distortion_coeffs", 4);
    } else if ((cm == "ds" || cm == "eucm") && dm == "none") {
      m.type = cm == "ds" ? ModelType::kDoubleSphere : ModelType::kEucm;
      const auto v = numbers(n["intrinsics"], where, "intrinsics", 6);
      if (cm == "ds") {
        m.xi = v[0], m.alpha = v[1];
      } else {
        m.alpha = v[0], m.beta = v[1];
      }
      setK(v, 2);
      if (!n["distortion_coeffs"].empty() && !flatNumbers(n["distortion_coeffs"], where + "distortion_coeffs").empty()) {
        throw InputError(where + "distortion_coeffs: must be empty for " + cm + "-none");
      }
    } else {
      throw InputError(where + "camera_model: " + cm + "-" + dm +
                       " is not supported (pinhole-equidistant, omni-radtan, ds-none, eucm-none)");
    }
    finishImportedCamera(&cam, where);
    if (i > 0) {
      const auto T = numbers(n["T_cn_cnm1"], where, "T_cn_cnm1", 16);
      Eigen::Matrix4d M = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T.data());
      Eigen::Isometry3d cur_from_prev(M);
      const Eigen::Matrix3d R = cur_from_prev.linear();
      if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-5 || R.determinant() < 0) {
        throw InputError(where + "T_cn_cnm1: not a rigid transform");
      }
      world_from_prev = world_from_prev * cur_from_prev.inverse();
    }
    cam.pose = poseFromWorldFromCam(world_from_prev);
    rig.cameras.push_back(std::move(cam));
  }
  return rig;
}

void writeKalibr(const fs::path& path, const Rig& rig) {
  std::ostringstream out;
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    const RigCamera& cam = rig.cameras[i];
    const CameraModel& m = cam.model;
    std::string cm, dm;
    std::vector<double> intr, dist;
    const std::vector<double> K = {m.fx, m.fy, m.cx, m.cy};
    switch (m.type) {
      case ModelType::kKannalaBrandt:
        cm = "pinhole", dm = "equidistant", intr = K, dist = m.coeffs;
        break;
      case ModelType::kMei:
        cm = "omni", dm = "radtan", intr = {m.xi}, dist = m.coeffs;
        intr.insert(intr.end(), K.begin(), K.end());
        break;
      case ModelType::kDoubleSphere:
        cm = "ds", dm = "none", intr = {m.xi, m.alpha};
        intr.insert(intr.end(), K.begin(), K.end());
        break;
      case ModelType::kEucm:
        cm = "eucm", dm = "none", intr = {m.alpha, m.beta};
        intr.insert(intr.end(), K.begin(), K.end());
        break;
      case ModelType::kEquidistant:
      case ModelType::kEquisolid:
      case ModelType::kStereographic:
      case ModelType::kOrthographic:
      case ModelType::kPolynomial:
      case ModelType::kOcam:
        throw InputError("cameras[" + std::to_string(i) + "].model: " + std::string(modelTypeName(m.type)) +
                         " has no Kalibr form (pinhole-equi, omni-radtan, ds, eucm)");
    }
    out << "cam" << i << ":\n";
    if (i > 0) {
      const Eigen::Matrix4d T =
          (camFromWorld(cam) * camFromWorld(rig.cameras[i - 1]).inverse()).matrix();
      out << "  T_cn_cnm1:\n";
      for (int r = 0; r < 4; ++r) out << "  - " << listText({T(r, 0), T(r, 1), T(r, 2), T(r, 3)}) << "\n";
    }
    out << "  cam_overlaps: []\n";
    out << "  camera_model: " << cm << "\n";
    out << "  distortion_coeffs: " << listText(dist) << "\n";
    out << "  distortion_model: " << dm << "\n";
    out << "  intrinsics: " << listText(intr) << "\n";
    out << "  resolution: [" << cam.width << ", " << cam.height << "]\n";
    out << "  rostopic: /" << cam.name << "/image_raw\n";
  }
  writeFileAtomic(path, out.str());
}

}  // namespace

void setFovFromImage(CameraModel* model, int width, int height) {
  model->max_fov_deg = 359.0;
  model->max_fov_deg = std::min(359.0, 2.0 * maxThetaInImage(*model, width, height) * 180.0 / M_PI);
}

namespace {

// What each format is and can do. max_cameras 0: no limit.
struct FormatInfo {
  CalibFileFormat format;
  const char* name;
  const char* title;  // for messages: "a ros file holds one camera"
  bool reads, writes;
  size_t max_cameras;
};

constexpr FormatInfo kFormats[] = {
    {CalibFileFormat::kRig, "rig", "fslab rig JSON", true, true, 0},
    {CalibFileFormat::kOpenCv, "opencv", "OpenCV FileStorage", true, true, 2},
    {CalibFileFormat::kKalibr, "kalibr", "Kalibr camchain", true, true, 0},
    {CalibFileFormat::kOcam, "ocam", "OCamCalib calib_results.txt", true, false, 1},
    {CalibFileFormat::kRos, "ros", "ROS camera_info", true, true, 1},
    {CalibFileFormat::kMrcal, "mrcal", "mrcal .cameramodel", true, true, 1},
    {CalibFileFormat::kOrbSlam3, "orbslam3", "ORB-SLAM3 settings", true, true, 2},
    {CalibFileFormat::kBasalt, "basalt", "basalt calibration", true, true, 0},
    {CalibFileFormat::kColmap, "colmap", "COLMAP cameras.txt", true, true, 0},
};

const FormatInfo& info(CalibFileFormat f) {
  for (const FormatInfo& i : kFormats) {
    if (i.format == f) return i;
  }
  throw std::logic_error("calibration file format without an entry");
}

bool hasLineStarting(const std::string& text, const std::vector<std::string>& prefixes) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    for (const std::string& p : prefixes) {
      if (line.rfind(p, 0) == 0) return true;
    }
  }
  return false;
}

bool isOrbSlam3(const std::string& text) { return hasLineStarting(text, {"Camera.type:", "Camera1.fx:"}); }

// A basalt calibration: a JSON object with value0 and T_imu_cam, not an fslab rig.
bool isBasalt(const std::string& text) {
  return text.find("\"value0\"") != std::string::npos && text.find("\"T_imu_cam\"") != std::string::npos &&
         text.find("\"fslab.rig.v1\"") == std::string::npos;
}

// YAML of the tools we know, told apart by their top-level keys.
CalibFileFormat yamlFormat(const std::string& text) {
  if (hasLineStarting(text, {"cam0:"})) return CalibFileFormat::kKalibr;
  if (hasLineStarting(text, {"camera_matrix:"}) && hasLineStarting(text, {"distortion_model:"})) {
    return CalibFileFormat::kRos;
  }
  if (isOrbSlam3(text)) return CalibFileFormat::kOrbSlam3;
  return CalibFileFormat::kOpenCv;
}

// A COLMAP camera list: comment lines, then "ID MODEL W H params" lines.
bool looksLikeColmap(const std::string& text) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# Camera list", 0) == 0) return true;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    long id = 0;
    std::string model;
    return static_cast<bool>(words >> id >> model) && !model.empty() && std::isupper(static_cast<unsigned char>(model[0]));
  }
  return false;
}

}  // namespace

std::string formatName(CalibFileFormat f) { return info(f).name; }

std::optional<CalibFileFormat> formatFromName(const std::string& name) {
  for (const FormatInfo& i : kFormats) {
    if (i.name == name) return i.format;
  }
  return std::nullopt;
}

std::string formatNames(bool writable) {
  std::string s;
  for (const FormatInfo& i : kFormats) {
    if (writable ? i.writes : i.reads) s += (s.empty() ? "" : ", ") + std::string(i.name);
  }
  return s;
}

bool canRead(CalibFileFormat f) { return info(f).reads; }
bool canWrite(CalibFileFormat f) { return info(f).writes; }
size_t maxCameras(CalibFileFormat f) { return info(f).max_cameras; }

CalibFileFormat detectInputFormat(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".xml") return CalibFileFormat::kOpenCv;
  if (ext == ".cameramodel") return CalibFileFormat::kMrcal;
  const bool known = ext == ".json" || ext == ".txt" || ext == ".yaml" || ext == ".yml";
  limits::checkFileSize(path, limits::kMaxTextFileBytes);
  const std::string text = readFile(path);
  if (ext == ".json") {
    return isBasalt(text) ? CalibFileFormat::kBasalt : CalibFileFormat::kRig;
  }
  if (ext == ".txt") {
    return looksLikeColmap(text) ? CalibFileFormat::kColmap : CalibFileFormat::kOcam;
  }
  if (ext == ".yaml" || ext == ".yml") {
    if (text.rfind("%YAML", 0) == 0 && !isOrbSlam3(text)) {
      return CalibFileFormat::kOpenCv;
    }
    return yamlFormat(text);
  }
  // No extension that says: the first characters that are not blank or a comment.
  size_t at = 0;
  while (at < text.size()) {
    if (std::isspace(static_cast<unsigned char>(text[at]))) {
      ++at;
    } else if (text[at] == '#') {
      at = text.find('\n', at);
      if (at == std::string::npos) break;
    } else {
      break;
    }
  }
  if (!known && at < text.size()) {
    if (text[at] == '{' && text.find("'lensmodel'") != std::string::npos) return CalibFileFormat::kMrcal;
    if (text[at] == '{' && text.find("\"fslab.rig.v1\"") != std::string::npos) return CalibFileFormat::kRig;
    if (text[at] == '{' && isBasalt(text)) return CalibFileFormat::kBasalt;
    if (text.compare(at, 5, "%YAML") == 0 || text.compare(at, 5, "<?xml") == 0) {
      return text.compare(at, 5, "<?xml") == 0 ? CalibFileFormat::kOpenCv : yamlFormat(text);
    }
    if (hasLineStarting(text, {"cam0:", "camera_matrix:"}) || isOrbSlam3(text)) return yamlFormat(text);
    if (hasLineStarting(text, {"# Camera list"})) return CalibFileFormat::kColmap;
  }
  throw InputError(path.string() + ": unknown calibration file type (.json rig, .xml/.yaml OpenCV, "
                   "camchain .yaml Kalibr, camera_info .yaml ROS, .cameramodel mrcal, .txt OCamCalib, "
                   "ORB-SLAM3 settings .yaml, basalt calibration .json, COLMAP cameras.txt; "
                   "or name it with --in-format)");
}

CalibFileFormat outputFormatFor(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".json") return CalibFileFormat::kRig;
  if (ext == ".xml") return CalibFileFormat::kOpenCv;
  if (ext == ".cameramodel") return CalibFileFormat::kMrcal;
  if (ext == ".yaml" || ext == ".yml") {
    return lower(path.filename().string()).find("camchain") != std::string::npos ? CalibFileFormat::kKalibr
                                                                                 : CalibFileFormat::kOpenCv;
  }
  if (lower(path.filename().string()) == "cameras.txt") return CalibFileFormat::kColmap;
  if (ext == ".txt") throw InputError(path.string() + ": OCamCalib files are import-only");
  throw InputError(path.string() + ": unknown output type (.json rig, .xml/.yaml OpenCV, *camchain*.yaml Kalibr, "
                   ".cameramodel mrcal, cameras.txt COLMAP; ros, orbslam3 and basalt with --out-format)");
}

Rig readCalibrationFile(const fs::path& path, CalibFileFormat format, std::vector<Warning>* warnings) {
  switch (format) {
    case CalibFileFormat::kRig:
      return readRig(path);
    case CalibFileFormat::kOpenCv:
      return readStorage(path, [&] { return readOpenCv(path); });
    case CalibFileFormat::kKalibr:
      return readStorage(path, [&] { return readKalibr(path); });
    case CalibFileFormat::kOcam: {
      Eigen::Vector2i size;
      RigCamera cam;
      cam.name = "left";
      cam.model = readOcamCalibTxt(path, &size);
      cam.width = size.x(), cam.height = size.y();
      cam.pose = Pose();
      Rig rig;
      rig.cameras.push_back(std::move(cam));
      return rig;
    }
    case CalibFileFormat::kRos:
      return readRosCameraInfo({path}, warnings);
    case CalibFileFormat::kMrcal:
      return readMrcalCameraModel(path);
    case CalibFileFormat::kOrbSlam3:
      return readOrbSlam3Settings(path);
    case CalibFileFormat::kBasalt:
      return readBasaltCalibration(path);
    case CalibFileFormat::kColmap:
      return readColmapCameras(path, warnings);
  }
  throw InputError(path.string() + ": unknown format");
}

Rig readCalibrationFiles(const std::vector<fs::path>& paths, CalibFileFormat format, std::vector<Warning>* warnings) {
  if (paths.size() == 1) return readCalibrationFile(paths[0], format, warnings);
  if (format == CalibFileFormat::kRos && paths.size() == 2) return readRosCameraInfo(paths, warnings);
  throw InputError("--in: " + std::to_string(paths.size()) + " files; two are read only as a ROS camera_info "
                   "pair (left, right), one otherwise");
}

Rig readDetectedFiles(const std::vector<fs::path>& paths, std::vector<Warning>* warnings, CalibFileFormat* format) {
  if (paths.empty()) throw InputError("no calibration file given");
  const CalibFileFormat first = detectInputFormat(paths[0]);
  for (size_t i = 1; i < paths.size(); ++i) {
    const CalibFileFormat f = detectInputFormat(paths[i]);
    if (f != first) {
      throw InputError(paths[0].string() + " is " + formatName(first) + ", " + paths[i].string() + " is " +
                       formatName(f) + ": two files are read only as a ROS camera_info pair (left, right)");
    }
  }
  if (format) *format = first;
  return readCalibrationFiles(paths, first, warnings);
}

void writeCalibrationFile(const fs::path& path, const Rig& rig, CalibFileFormat format,
                          std::vector<Warning>* warnings) {
  switch (format) {
    case CalibFileFormat::kRig:
      writeRig(path, rig);
      return;
    case CalibFileFormat::kOpenCv:
      writeOpenCv(path, rig);
      return;
    case CalibFileFormat::kKalibr:
      writeKalibr(path, rig);
      return;
    case CalibFileFormat::kOcam:
      throw InputError(path.string() + ": OCamCalib files are import-only");
    case CalibFileFormat::kRos:
      writeRosCameraInfo(path, rig);
      return;
    case CalibFileFormat::kMrcal:
      writeMrcalCameraModel(path, rig);
      return;
    case CalibFileFormat::kOrbSlam3:
      writeOrbSlam3Settings(path, rig, warnings);
      return;
    case CalibFileFormat::kBasalt:
      writeBasaltCalibration(path, rig);
      return;
    case CalibFileFormat::kColmap:
      writeColmapCameras(path, rig);
      return;
  }
}

Rig selectCameras(const Rig& rig, const std::string& camera, CalibFileFormat format) {
  if (!camera.empty()) {
    const RigCamera* c = rig.find(camera);
    if (!c) throw InputError("--camera: no camera '" + camera + "' in the rig (" + cameraNames(rig) + ")");
    Rig one;
    one.cameras.push_back(*c);
    return one;
  }
  const size_t max = maxCameras(format);
  if (max != 0 && rig.cameras.size() > max) {
    const std::string holds = max == 1 ? "one camera" : std::to_string(max) + " cameras";
    const std::string name = formatName(format);
    const std::string article = std::string("aeiou").find(name[0]) != std::string::npos ? "an " : "a ";
    throw InputError("--camera: " + article + name + " file (" + info(format).title + ") holds " + holds +
                     ", the rig has " + std::to_string(rig.cameras.size()) + " (" + cameraNames(rig) +
                     "): name one with --camera");
  }
  return rig;
}

}  // namespace fslab
