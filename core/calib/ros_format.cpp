#include "core/calib/ros_format.h"

#include <cmath>
#include <sstream>

#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>

#include "core/calib/file_storage.h"
#include "core/calib/interop_detail.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;
using namespace interop_detail;

namespace {

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// A {rows, cols, data} matrix of camera_info, `rows` x `cols` as the key says.
std::vector<double> rosMatrix(const cv::FileNode& f, const std::string& where, const std::string& key, int rows,
                              int cols) {
  const cv::FileNode n = f[key];
  if (n.empty() || n.isNone()) throw InputError(where + key + ": missing");
  if (!n.isMap()) throw InputError(where + key + ": needs rows, cols and data");
  const std::vector<double> v = numbers(n["data"], where, key + ".data", static_cast<size_t>(rows * cols));
  for (const auto& [name, want] : {std::pair{"rows", rows}, {"cols", cols}}) {
    const cv::FileNode d = n[name];
    if (!d.empty() && !(d.isInt() && static_cast<int>(d) == want)) {
      throw InputError(where + key + "." + name + ": must be " + std::to_string(want));
    }
  }
  return v;
}

struct RosCamera {
  RigCamera camera;
  std::vector<double> R, P;  // 3x3, 3x4 row by row
};

RosCamera readOne(const fs::path& path, const std::string& name, std::vector<Warning>* warnings) {
  const std::string where = path.string() + ": ";
  cv::FileStorage storage = openStorage(path, StorageSyntax::kYaml);
  const cv::FileNode f = storage.root();
  if (!f.isMap()) throw InputError(where + "not a camera_info file (its top level is not a map)");
  RosCamera out;
  RigCamera& cam = out.camera;
  cam.name = name;
  const double w = numbers(f["image_width"], where, "image_width", 1)[0];
  const double h = numbers(f["image_height"], where, "image_height", 1)[0];
  limits::checkImageSize(w, h, where + "image_width, image_height");
  cam.width = static_cast<int>(w), cam.height = static_cast<int>(h);
  const std::vector<double> K = rosMatrix(f, where, "camera_matrix", 3, 3);
  if (K[1] != 0.0) throw InputError(where + "camera_matrix: skew is not supported (K[0][1] must be 0)");
  if (K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0) {
    throw InputError(where + "camera_matrix: must be [fx 0 cx; 0 fy cy; 0 0 1]");
  }
  CameraModel& m = cam.model;
  m.fx = K[0], m.cx = K[2], m.fy = K[4], m.cy = K[5];
  const cv::FileNode model_node = f["distortion_model"];
  if (!model_node.isString()) throw InputError(where + "distortion_model: missing (equidistant or plumb_bob)");
  const std::string model = model_node;
  const cv::FileNode dn = f["distortion_coefficients"];
  if (dn.empty() || !dn.isMap()) throw InputError(where + "distortion_coefficients: missing");
  const cv::FileNode cols = dn["cols"];
  if (!cols.isInt()) throw InputError(where + "distortion_coefficients.cols: missing");
  const int count = static_cast<int>(cols);
  if (count < 0 || count > 16) throw InputError(where + "distortion_coefficients.cols: " + std::to_string(count));
  const std::vector<double> D = rosMatrix(f, where, "distortion_coefficients", 1, count);
  if (model == "equidistant") {
    if (D.size() != 4) throw InputError(where + "distortion_coefficients: equidistant needs 4 (k1..k4), got " + std::to_string(D.size()));
    m.type = ModelType::kKannalaBrandt;
    m.coeffs = D;
  } else if (model == "plumb_bob" && D.size() == 4) {
    // camera_calibration_fisheye (image_pipeline pull request 439) wrote its
    // cv::fisheye result under this name; a pinhole calibration writes 5 numbers.
    m.type = ModelType::kKannalaBrandt;
    m.coeffs = D;
    if (warnings) {
      warnings->push_back({"ros_plumb_bob_fisheye",
                           path.string() + ": distortion_model is plumb_bob with 4 coefficients, as the ROS fisheye "
                           "calibrator (camera_calibration_fisheye) writes its cv::fisheye result: read as "
                           "equidistant (kannala_brandt k1..k4); a pinhole plumb_bob has 5 (k1, k2, p1, p2, k3)",
                           std::nullopt});
    }
  } else if (model == "plumb_bob") {
    if (D.size() != 5) throw InputError(where + "distortion_coefficients: plumb_bob needs 5 (k1, k2, p1, p2, k3), got " + std::to_string(D.size()));
    if (D[4] != 0.0) {
      throw InputError(where + "distortion_coefficients: plumb_bob with k3 = " + numberText(D[4]) +
                       ": fslab's pinhole radial-tangential model (mei with xi = 0) has k1, k2, p1, p2 only");
    }
    m.type = ModelType::kMei;
    m.xi = 0.0;
    m.coeffs = {D[0], D[1], D[2], D[3]};
  } else {
    throw InputError(where + "distortion_model: '" + model + "' is not read (equidistant, plumb_bob)");
  }
  finishImportedCamera(&cam, where);
  cam.pose = Pose();
  out.R = rosMatrix(f, where, "rectification_matrix", 3, 3);
  out.P = rosMatrix(f, where, "projection_matrix", 3, 4);
  return out;
}

// The rotation nearest to R, a rectification matrix written with a few decimals (the ROS
// calibrator writes 6: orthonormal to ~1e-6), so that the baseline keeps its length.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& R, const fs::path& path) {
  checkRotation(R, path.string() + ": rectification_matrix");
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

// right_from_left of a stereoRectify pair's camera_info (ros_format.h).
Eigen::Isometry3d rightFromLeft(const RosCamera& l, const RosCamera& r, const fs::path& lp, const fs::path& rp) {
  const Eigen::Matrix3d Rl = nearestRotation(Eigen::Map<const RowMajor3>(l.R.data()), lp);
  const Eigen::Matrix3d Rr = nearestRotation(Eigen::Map<const RowMajor3>(r.R.data()), rp);
  const std::vector<double>&Pl = l.P, &Pr = r.P;
  if (Pl[3] != 0.0 || Pl[7] != 0.0 || Pl[11] != 0.0 || Pr[11] != 0.0) {
    throw InputError(lp.string() + ": projection_matrix: the first camera of a pair has P[0][3] = P[1][3] = 0 "
                     "(give the left camera's file first)");
  }
  for (int i : {0, 2, 5, 6, 10}) {
    if (std::fabs(Pl[i] - Pr[i]) > 1e-9 * (1.0 + std::fabs(Pl[i]))) {
      throw InputError(rp.string() + ": projection_matrix: f' and c' differ from " + lp.string() +
                       "'s: not the two halves of one stereo rectification");
    }
  }
  if (!(Pl[0] > 0.0 && Pl[5] > 0.0)) throw InputError(lp.string() + ": projection_matrix: f' must be > 0");
  const Eigen::Vector3d centre(-Pr[3] / Pr[0], -Pr[7] / Pr[5], 0.0);  // right centre, left rectified frame
  if (centre.norm() == 0.0) {
    throw InputError(rp.string() + ": projection_matrix: P[0][3] = P[1][3] = 0, no baseline: these files are two "
                     "monocular calibrations, not a stereo pair (read them one by one)");
  }
  Eigen::Isometry3d right_from_left = Eigen::Isometry3d::Identity();
  right_from_left.linear() = Rr.transpose() * Rl;
  right_from_left.translation() = -(Rr.transpose() * centre);
  const Eigen::Vector3d right_in_left = right_from_left.inverse().translation();
  if (right_in_left.x() <= 0.0) {
    throw InputError(rp.string() + ": the second camera lies toward -x of the first: give the left camera's "
                     "file first (--in LEFT.yaml --in RIGHT.yaml)");
  }
  return right_from_left;
}

// A YAML scalar: plain when it is a simple name, else double-quoted.
std::string yamlScalar(const std::string& s) {
  bool plain = !s.empty();
  for (char c : s) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '/');
  if (plain) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string rosMatrixText(const char* key, int rows, int cols, const std::vector<double>& v) {
  std::ostringstream s;
  s << key << ":\n  rows: " << rows << "\n  cols: " << cols << "\n  data: " << shortListText(v) << "\n";
  return s.str();
}

}  // namespace

Rig readRosCameraInfo(const std::vector<fs::path>& paths, std::vector<Warning>* warnings) {
  if (paths.empty() || paths.size() > 2) throw InputError("ROS camera_info: one file, or two (left, right)");
  std::vector<RosCamera> cams;
  for (size_t i = 0; i < paths.size(); ++i) {
    cams.push_back(readStorage(paths[i], [&] { return readOne(paths[i], cameraName(i, paths.size()), warnings); }));
  }
  Rig rig;
  for (RosCamera& c : cams) rig.cameras.push_back(c.camera);
  if (paths.size() == 2) {
    rig.cameras[1].pose = poseFromWorldFromCam(rightFromLeft(cams[0], cams[1], paths[0], paths[1]).inverse());
  }
  return rig;
}

namespace {

// The distortion_model and D of camera i, or InputError naming the models ROS has.
std::pair<std::string, std::vector<double>> rosDistortion(const Rig& rig, size_t i) {
  const CameraModel& m = rig.cameras[i].model;
  if (const auto k = fisheyeCoeffs(m)) return {"equidistant", *k};
  if (isPinholeRadtan(m)) return {"plumb_bob", {m.coeffs[0], m.coeffs[1], m.coeffs[2], m.coeffs[3], 0.0}};
  throwNoForm(rig, i, "ROS camera_info", "equidistant is kannala_brandt or equidistant, plumb_bob is mei with xi = 0");
}

// camera_info of camera i with rectification R (3x3) and projection P (3x4), row by row.
std::string cameraInfoText(const Rig& rig, size_t i, const std::vector<double>& R, const std::vector<double>& P) {
  const RigCamera& cam = rig.cameras[i];
  const CameraModel& m = cam.model;
  const auto [model, D] = rosDistortion(rig, i);
  std::ostringstream out;
  out << "image_width: " << cam.width << "\nimage_height: " << cam.height << "\ncamera_name: " << yamlScalar(cam.name) << "\n";
  out << rosMatrixText("camera_matrix", 3, 3, {m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1});
  out << "distortion_model: " << model << "\n";
  out << rosMatrixText("distortion_coefficients", 1, static_cast<int>(D.size()), D);
  out << rosMatrixText("rectification_matrix", 3, 3, R);
  out << rosMatrixText("projection_matrix", 3, 4, P);
  return out.str();
}

std::vector<double> values(const cv::Mat& m) {
  cv::Mat d;
  m.convertTo(d, CV_64F);
  return std::vector<double>(d.begin<double>(), d.end<double>());
}

}  // namespace

void writeRosCameraInfo(const fs::path& path, const Rig& rig) {
  if (rig.cameras.size() != 1) {
    throw InputError("a ROS camera_info file holds one camera, the rig has " + std::to_string(rig.cameras.size()));
  }
  const CameraModel& m = rig.cameras[0].model;
  writeFileAtomic(path, cameraInfoText(rig, 0, {1, 0, 0, 0, 1, 0, 0, 0, 1},
                                       {m.fx, 0, m.cx, 0, 0, m.fy, m.cy, 0, 0, 0, 1, 0}));
}

std::array<std::string, 2> rosStereoCameraInfo(const Rig& rig) {
  if (rig.cameras.size() != 2) {
    throw InputError("a ROS camera_info pair holds two cameras (left, right), the rig has " +
                     std::to_string(rig.cameras.size()) + " (" + cameraNames(rig) + ")");
  }
  const RigCamera &l = rig.cameras[0], &r = rig.cameras[1];
  if (!r.pose || !l.pose) {
    throw InputError("cameras[" + std::string(l.pose ? "1" : "0") + "] (" + (l.pose ? r.name : l.name) +
                     "): no pose; a ROS camera_info pair needs the cameras' relation");
  }
  if (l.width != r.width || l.height != r.height) {
    throw InputError("cameras[1].image_size: stereoRectify has one image size for both cameras");
  }
  const auto dl = rosDistortion(rig, 0), dr = rosDistortion(rig, 1);
  if (dl.first != dr.first) {
    throw InputError("cameras[1].model (" + r.name + "): " + dr.first + " beside the left camera's " + dl.first +
                     ": a stereo rectification is of one model (cv::fisheye or the pinhole)");
  }
  const Eigen::Isometry3d rfl = bFromA(l, r);  // X_right = R X_left + T
  cv::Matx33d R;
  for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = rfl.linear()(i / 3, i % 3);
  const cv::Vec3d T(rfl.translation().x(), rfl.translation().y(), rfl.translation().z());
  if (cv::norm(T) == 0.0) throw InputError("cameras[1] (" + r.name + "): at the left camera's centre, no baseline");
  auto K = [](const CameraModel& m) { return cv::Matx33d(m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1); };
  const cv::Size size(l.width, l.height);
  cv::Mat R1, R2, P1, P2, Q;
  if (dl.first == "equidistant") {
    cv::fisheye::stereoRectify(K(l.model), cv::Mat(dl.second), K(r.model), cv::Mat(dr.second), size, R, T, R1, R2, P1, P2,
                               Q, cv::CALIB_ZERO_DISPARITY, size, 0.0, 1.0);
  } else {
    cv::stereoRectify(K(l.model), cv::Mat(dl.second), K(r.model), cv::Mat(dr.second), size, R, T, R1, R2, P1, P2, Q,
                      cv::CALIB_ZERO_DISPARITY, 0.0, size);
  }
  if (!cv::checkRange(P1) || !cv::checkRange(P2) || !cv::checkRange(R1) || !cv::checkRange(R2)) {
    throw InputError("stereoRectify of " + cameraNames(rig) + " gave a rectification that is not finite");
  }
  return {cameraInfoText(rig, 0, values(R1), values(P1)), cameraInfoText(rig, 1, values(R2), values(P2))};
}

void writeRosCameraInfoPair(const fs::path& left, const fs::path& right, const Rig& rig) {
  const std::array<std::string, 2> texts = rosStereoCameraInfo(rig);
  writeFileAtomic(left, texts[0]);
  writeFileAtomic(right, texts[1]);
}

}  // namespace fslab
