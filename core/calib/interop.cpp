#include "core/calib/interop.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/calib/file_storage.h"
#include "core/camera/ocam_import.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;
namespace {

std::string cameraName(size_t i, size_t n) {
  if (i == 0) return "left";
  if (i == 1 && n == 2) return "right";
  return i == 1 ? "right" : "cam" + std::to_string(i);
}

// right_from_left of two rig cameras (world_from_camera poses; absent = identity).
Eigen::Isometry3d camFromWorld(const RigCamera& c) {
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  if (c.pose) {
    w.linear() = c.pose->orientation.toRotationMatrix();
    w.translation() = c.pose->position;
  }
  return w.inverse();
}

Pose poseFromWorldFromCam(const Eigen::Isometry3d& w) {
  Pose p;
  p.orientation = Eigen::Quaterniond(w.linear()).normalized();
  p.position = w.translation();
  return p;
}

// The numbers of a node: a number, a sequence (nested), or an opencv-matrix. `what` names
// the file and key for messages.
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

void finish(RigCamera* cam, const std::string& where) {
  try {
    cam->model.max_fov_deg = 359.0;
    cam->model.validate();
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  setFovFromImage(&cam->model, cam->width, cam->height);
}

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
    finish(&cam, where);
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
    finish(&cam, where);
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

std::string list(const std::vector<double>& v) {
  std::string s = "[";
  char buf[40];
  for (size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", v[i]);
    s += (i ? ", " : "") + std::string(buf);
  }
  return s + "]";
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
      for (int r = 0; r < 4; ++r) out << "  - " << list({T(r, 0), T(r, 1), T(r, 2), T(r, 3)}) << "\n";
    }
    out << "  cam_overlaps: []\n";
    out << "  camera_model: " << cm << "\n";
    out << "  distortion_coeffs: " << list(dist) << "\n";
    out << "  distortion_model: " << dm << "\n";
    out << "  intrinsics: " << list(intr) << "\n";
    out << "  resolution: [" << cam.width << ", " << cam.height << "]\n";
    out << "  rostopic: /" << cam.name << "/image_raw\n";
  }
  writeFileAtomic(path, out.str());
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

void setFovFromImage(CameraModel* model, int width, int height) {
  model->max_fov_deg = 359.0;
  model->max_fov_deg = std::min(359.0, 2.0 * maxThetaInImage(*model, width, height) * 180.0 / M_PI);
}

std::string formatName(CalibFileFormat f) {
  switch (f) {
    case CalibFileFormat::kRig: return "rig";
    case CalibFileFormat::kOpenCv: return "opencv";
    case CalibFileFormat::kKalibr: return "kalibr";
    case CalibFileFormat::kOcam: return "ocam";
  }
  return "?";
}

std::optional<CalibFileFormat> formatFromName(const std::string& name) {
  for (auto f : {CalibFileFormat::kRig, CalibFileFormat::kOpenCv, CalibFileFormat::kKalibr, CalibFileFormat::kOcam}) {
    if (formatName(f) == name) return f;
  }
  return std::nullopt;
}

CalibFileFormat detectInputFormat(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".json") return CalibFileFormat::kRig;
  if (ext == ".txt") return CalibFileFormat::kOcam;
  if (ext == ".xml") return CalibFileFormat::kOpenCv;
  if (ext == ".yaml" || ext == ".yml") {
    const std::string text = readFile(path);
    if (text.rfind("%YAML", 0) == 0) return CalibFileFormat::kOpenCv;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("cam0:", 0) == 0) return CalibFileFormat::kKalibr;
    }
    return CalibFileFormat::kOpenCv;
  }
  throw InputError(path.string() + ": unknown calibration file type (.json rig, .xml/.yaml OpenCV, "
                   "camchain .yaml Kalibr, .txt OCamCalib)");
}

CalibFileFormat outputFormatFor(const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".json") return CalibFileFormat::kRig;
  if (ext == ".xml") return CalibFileFormat::kOpenCv;
  if (ext == ".yaml" || ext == ".yml") {
    return lower(path.filename().string()).find("camchain") != std::string::npos ? CalibFileFormat::kKalibr
                                                                                 : CalibFileFormat::kOpenCv;
  }
  if (ext == ".txt") throw InputError(path.string() + ": OCamCalib files are import-only");
  throw InputError(path.string() + ": unknown output type (.json rig, .xml/.yaml OpenCV, *camchain*.yaml Kalibr)");
}

Rig readCalibrationFile(const fs::path& path, CalibFileFormat format) {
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
  }
  throw InputError(path.string() + ": unknown format");
}

void writeCalibrationFile(const fs::path& path, const Rig& rig, CalibFileFormat format) {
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
  }
}

}  // namespace fslab
