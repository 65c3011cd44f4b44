#include "core/calib/mrcal_format.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/calib/interop_detail.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;
using namespace interop_detail;

namespace {

// The Python literals a .cameramodel holds (mrcal reads it with ast.literal_eval): dicts,
// lists, tuples, strings ('' or "", with a b/r/u prefix), numbers, True/False/None, and #
// comments. Anything else is an InputError naming the line.
class PyLiteral {
 public:
  PyLiteral(const std::string& text, const std::string& where) : s_(text), where_(where) {}

  nlohmann::json document() {
    nlohmann::json v = value(0);
    skip();
    if (at_ != s_.size()) fail("text after the end of the dict");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    const long line = 1 + std::count(s_.begin(), s_.begin() + static_cast<long>(std::min(at_, s_.size())), '\n');
    throw InputError(where_ + "cannot be parsed: line " + std::to_string(line) + ": " + what);
  }

  void skip() {
    while (at_ < s_.size()) {
      if (std::isspace(static_cast<unsigned char>(s_[at_]))) {
        ++at_;
      } else if (s_[at_] == '#') {
        while (at_ < s_.size() && s_[at_] != '\n') ++at_;
      } else {
        break;
      }
    }
  }

  nlohmann::json value(int depth) {
    if (depth > limits::kMaxJsonDepth) fail("nested too deeply");
    skip();
    if (at_ >= s_.size()) fail("unexpected end");
    const char c = s_[at_];
    if (c == '{') return container(depth, '}', true);
    if (c == '[' || c == '(') return container(depth, c == '[' ? ']' : ')', false);
    if (c == '\'' || c == '"') return string();
    // A bytes or raw literal (b'...', rb'...'): mrcal writes optimization_inputs as bytes.
    size_t prefix = 0;
    while (prefix < 2 && at_ + prefix < s_.size() && std::strchr("bBrRuU", s_[at_ + prefix])) ++prefix;
    if (prefix > 0 && at_ + prefix < s_.size() && (s_[at_ + prefix] == '\'' || s_[at_ + prefix] == '"')) {
      at_ += prefix;
      return string();
    }
    return scalar();
  }

  nlohmann::json container(int depth, char close, bool dict) {
    ++at_;
    nlohmann::json v = dict ? nlohmann::json::object() : nlohmann::json::array();
    for (;;) {
      skip();
      if (at_ < s_.size() && s_[at_] == close) {
        ++at_;
        return v;
      }
      if (dict) {
        skip();
        if (at_ >= s_.size() || (s_[at_] != '\'' && s_[at_] != '"')) fail("a dict key must be a string");
        const std::string key = string();
        skip();
        if (at_ >= s_.size() || s_[at_] != ':') fail("':' expected after '" + key + "'");
        ++at_;
        v[key] = value(depth + 1);
      } else {
        v.push_back(value(depth + 1));
      }
      skip();
      if (at_ < s_.size() && s_[at_] == ',') {
        ++at_;
      } else if (at_ >= s_.size() || s_[at_] != close) {
        fail(std::string("',' or '") + close + "' expected");
      }
    }
  }

  std::string string() {
    const char quote = s_[at_++];
    std::string out;
    while (at_ < s_.size() && s_[at_] != quote) {
      if (s_[at_] == '\n') fail("a string runs past the end of its line");
      if (s_[at_] == '\\' && at_ + 1 < s_.size()) ++at_;
      out += s_[at_++];
    }
    if (at_ >= s_.size()) fail("unterminated string");
    ++at_;
    return out;
  }

  nlohmann::json scalar() {
    const size_t begin = at_;
    while (at_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[at_])) || std::strchr("+-._", s_[at_]))) {
      ++at_;
    }
    const std::string word = s_.substr(begin, at_ - begin);
    if (word == "True") return true;
    if (word == "False") return false;
    if (word == "None") return nullptr;
    if (word.empty()) fail(std::string("unexpected '") + s_[at_] + "'");
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    if (end != word.c_str() + word.size()) fail("'" + word + "' is not a number");
    return x;
  }

  const std::string& s_;
  std::string where_;
  size_t at_ = 0;
};

std::vector<double> numberList(const nlohmann::json& doc, const std::string& where, const std::string& key) {
  if (!doc.contains(key)) throw InputError(where + key + ": missing");
  const nlohmann::json& a = doc[key];
  if (!a.is_array()) throw InputError(where + key + ": must be a list of numbers");
  std::vector<double> v;
  for (const nlohmann::json& x : a) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) throw InputError(where + key + ": must be finite numbers");
    v.push_back(x.get<double>());
  }
  return v;
}

constexpr const char* kModelsRead =
    "fslab reads LENSMODEL_STEREOGRAPHIC, LENSMODEL_PINHOLE, LENSMODEL_OPENCV4, and LENSMODEL_OPENCV5/8 whose "
    "k3..k6 are 0";

}  // namespace

Rig readMrcalCameraModel(const fs::path& path) {
  const std::string where = path.string() + ": ";
  limits::checkFileSize(path, limits::kMaxTextFileBytes);
  const std::string text = readFile(path);
  const nlohmann::json doc = PyLiteral(text, where).document();
  if (!doc.is_object()) throw InputError(where + "not a .cameramodel (a dict with lensmodel, intrinsics)");
  if (!doc.contains("lensmodel") || !doc["lensmodel"].is_string()) throw InputError(where + "lensmodel: missing");
  const std::string lens = doc["lensmodel"];
  const std::vector<double> in = numberList(doc, where, "intrinsics");
  RigCamera cam;
  cam.name = "left";
  const std::vector<double> size = numberList(doc, where, "imagersize");
  if (size.size() != 2) throw InputError(where + "imagersize: needs 2 numbers [w, h]");
  limits::checkImageSize(size[0], size[1], where + "imagersize");
  cam.width = static_cast<int>(size[0]), cam.height = static_cast<int>(size[1]);
  CameraModel& m = cam.model;
  auto expect = [&](size_t n) {
    if (in.size() != n) {
      throw InputError(where + "intrinsics: " + lens + " needs " + std::to_string(n) + " numbers, got " +
                       std::to_string(in.size()));
    }
    m.fx = in[0], m.fy = in[1], m.cx = in[2], m.cy = in[3];
  };
  if (lens == "LENSMODEL_STEREOGRAPHIC") {
    expect(4);
    m.type = ModelType::kStereographic;
  } else if (lens == "LENSMODEL_PINHOLE" || lens == "LENSMODEL_OPENCV4" || lens == "LENSMODEL_OPENCV5" ||
             lens == "LENSMODEL_OPENCV8") {
    const size_t n = lens == "LENSMODEL_PINHOLE" ? 4 : lens == "LENSMODEL_OPENCV4" ? 8 : lens == "LENSMODEL_OPENCV5" ? 9 : 12;
    expect(n);
    for (size_t i = 8; i < n; ++i) {
      if (in[i] != 0.0) {
        throw InputError(where + "intrinsics: " + lens + " with k" + std::to_string(i - 5) + " = " + numberText(in[i]) +
                         ": fslab's pinhole radial-tangential model (mei with xi = 0) has k1, k2, p1, p2 only (" +
                         kModelsRead + ")");
      }
    }
    m.type = ModelType::kMei;
    m.xi = 0.0;
    m.coeffs = n == 4 ? std::vector<double>{0, 0, 0, 0} : std::vector<double>{in[4], in[5], in[6], in[7]};
  } else {
    throw InputError(where + "lensmodel: " + lens + " has no exact fslab model (" + kModelsRead +
                     "; the splined model is not read yet)");
  }
  finishImportedCamera(&cam, where);
  Eigen::Isometry3d cam_from_ref = Eigen::Isometry3d::Identity();
  if (doc.contains("extrinsics")) {
    const std::vector<double> rt = numberList(doc, where, "extrinsics");
    if (rt.size() != 6) throw InputError(where + "extrinsics: needs 6 numbers (rt_cam_ref)");
    const Eigen::Vector3d r(rt[0], rt[1], rt[2]);
    if (r.norm() > 0.0) cam_from_ref.linear() = Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
    cam_from_ref.translation() = Eigen::Vector3d(rt[3], rt[4], rt[5]);
    if (!cam_from_ref.matrix().allFinite() || !cam_from_ref.inverse().matrix().allFinite()) {
      throw InputError(where + "extrinsics: not a finite rotation and translation");
    }
  }
  cam.pose = poseFromWorldFromCam(cam_from_ref.inverse());
  Rig rig;
  rig.cameras.push_back(std::move(cam));
  return rig;
}

void writeMrcalCameraModel(const fs::path& path, const Rig& rig) {
  if (rig.cameras.size() != 1) {
    throw InputError("an mrcal .cameramodel holds one camera, the rig has " + std::to_string(rig.cameras.size()));
  }
  const RigCamera& cam = rig.cameras[0];
  const CameraModel& m = cam.model;
  std::string lens;
  std::vector<double> intrinsics = {m.fx, m.fy, m.cx, m.cy};
  if (m.type == ModelType::kStereographic) {
    lens = "LENSMODEL_STEREOGRAPHIC";
  } else if (isPinholeRadtan(m)) {
    lens = "LENSMODEL_OPENCV4";
    intrinsics.insert(intrinsics.end(), m.coeffs.begin(), m.coeffs.end());
  } else {
    throwNoForm(rig, 0, "exact mrcal",
                "mrcal 2.2 has no Kannala-Brandt or other fisheye model of fslab's; fslab writes stereographic as "
                "LENSMODEL_STEREOGRAPHIC and mei with xi = 0 as LENSMODEL_OPENCV4; a fitted "
                "LENSMODEL_SPLINED_STEREOGRAPHIC is not written yet");
  }
  const Eigen::Isometry3d cam_from_ref = camFromWorld(cam);
  const Eigen::AngleAxisd aa(cam_from_ref.linear());
  const Eigen::Vector3d r = aa.axis() * aa.angle(), t = cam_from_ref.translation();
  std::ostringstream out;
  out << "{\n    'lensmodel':  '" << lens << "',\n\n";
  out << "    # intrinsics are fx,fy,cx,cy,distortion0,distortion1,....\n";
  out << "    'intrinsics': " << shortListText(intrinsics) << ",\n\n";
  out << "    # extrinsics are rt_fromref\n";
  out << "    'extrinsics': " << shortListText({r.x(), r.y(), r.z(), t.x(), t.y(), t.z()}) << ",\n\n";
  out << "    'imagersize': [" << cam.width << ", " << cam.height << "],\n}\n";
  writeFileAtomic(path, out.str());
}

}  // namespace fslab
