// Rig files (spec, "Rig file"). Conventions of this reader:
// - Orientation is [w, x, y, z] in the file and Eigen::Quaterniond(w, x, y, z) in memory.
//   A norm of 0 is "zero quaternion"; |norm - 1| > kUnitQuaternionTolerance is "not a
//   unit quaternion"; within the tolerance the quaternion is normalised, except that one
//   already unit to a few ulp is kept as written so that write -> read is exact.
// - A mask is read greyscale and binarised at 128 (values above: 255 = sees the scene),
//   so that anti-aliased edges in a hand-painted mask do not leave grey values.
#include "core/io/rig.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "core/camera/camera_model_impl.h"
#include "core/io/image_io.h"
#include "core/io/json_reader.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr const char* kRigFormat = "fslab.rig.v1";
constexpr double kUnitQuaternionTolerance = 1e-3;

std::string knownModelNames() {
  std::string names;
  for (ModelType t : allModelTypes()) {
    names += (names.empty() ? "" : ", ") + std::string(modelTypeName(t));
  }
  return names;
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Eigen::Quaterniond readOrientation(const JsonReader& pose) {
  const JsonReader o = pose.member("orientation");
  const std::vector<double> wxyz = o.asNumbers(4);
  Eigen::Quaterniond q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
  const double norm = q.norm();
  if (norm == 0.0) o.fail("zero quaternion (expected a unit quaternion [w, x, y, z])");
  if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
    o.fail("not a unit quaternion (norm " + formatNumber(norm) + "; [w, x, y, z], w first)");
  }
  if (std::abs(q.squaredNorm() - 1.0) > 8 * std::numeric_limits<double>::epsilon()) {
    q.normalize();
  }
  return q;
}

Pose readPose(const JsonReader& r) {
  r.allowKeys({"position", "orientation"});
  Pose pose;
  pose.position = r.vector<3>("position");
  pose.orientation = readOrientation(r);
  return pose;
}

ordered_json poseToJson(const Pose& pose) {
  const Eigen::Quaterniond& q = pose.orientation;
  return ordered_json{{"position", {pose.position.x(), pose.position.y(), pose.position.z()}},
                      {"orientation", {q.w(), q.x(), q.y(), q.z()}}};
}

// The mask's size is checked from its header, before it is decoded.
cv::Mat loadMask(const JsonReader& r, const fs::path& base_dir, int width, int height) {
  const std::string rel = r.asString();
  if (rel.empty()) r.fail("must be a file name, got an empty string");
  const fs::path file = fs::path(rel).is_absolute() ? fs::path(rel) : base_dir / rel;
  if (!fs::exists(file)) r.fail("mask file '" + file.string() + "' does not exist");
  if (!fs::is_regular_file(file)) r.fail("mask file '" + file.string() + "' is " + fileKindName(fs::status(file)) + ", not a regular file");
  const std::string unreadable = "mask file '" + file.string() + "' cannot be read as an image";
  ImageHeader header;
  try {
    header = readImageFileHeader(file);
  } catch (const InputError& e) {
    const std::string what = e.what();
    // A size beyond the limits says so; anything else is "cannot be read".
    if (what.find("more than the limit") != std::string::npos) r.fail("mask file " + what);
    r.fail(unreadable);
  }
  if (header.width != width || header.height != height) {
    r.fail("mask file '" + file.string() + "' is " + std::to_string(header.width) + "x" +
           std::to_string(header.height) + " px, image_size is " + std::to_string(width) + "x" +
           std::to_string(height));
  }
  cv::Mat mask;
  try {
    mask = readGreyImage(file);
  } catch (const InputError&) {
    r.fail(unreadable);
  }
  if (mask.channels() != 1) r.fail(unreadable);
  cv::threshold(mask, mask, 127, 255, cv::THRESH_BINARY);
  return mask;
}

RigCamera readCamera(const JsonReader& r, const fs::path& base_dir, bool load_masks) {
  r.allowKeys({"name", "image_size", "model", "pose", "mask", "extra"});
  RigCamera cam;
  const JsonReader name = r.member("name");
  cam.name = name.asString();
  if (cam.name.empty()) name.fail("must not be empty");

  const JsonReader size = r.member("image_size");
  size.asNumbers(2);  // shape and type first: "must be an array of 2 numbers"
  cam.width = size[0].asInt();
  cam.height = size[1].asInt();
  if (cam.width <= 0 || cam.height <= 0) {
    size.fail("must be [width, height] > 0, got " + size.value().dump());
  }
  limits::checkImageSize(cam.width, cam.height, size.path());

  const JsonReader model = r.member("model");
  cam.model = cameraModelFromJson(model.value(), model.path());
  if (const auto pose = r.optionalMember("pose")) cam.pose = readPose(*pose);
  if (const auto mask = r.optionalMember("mask")) {
    cam.mask_path = mask->asString();
    if (load_masks) cam.mask = loadMask(*mask, base_dir, cam.width, cam.height);
  }
  cam.extra = r.extra();
  return cam;
}

}  // namespace

CameraModel cameraModelFromJson(const json& j, const std::string& key_path) {
  const JsonReader r(j, key_path);
  r.expectObject();
  const JsonReader type = r.member("type");
  const std::string type_name = type.asString();
  const std::optional<ModelType> t = modelTypeFromName(type_name);
  if (!t) type.fail("unknown model '" + type_name + "' (known: " + knownModelNames() + ")");

  CameraModel m;
  m.type = *t;
  // The model's own keys (its parameter list, camera_detail::Model::kParams), read in order.
  camera_detail::dispatch(m.type, [&](auto tag) {
    const auto& fields = decltype(tag)::Impl::kParams;
    std::vector<std::string_view> keys = {"type", "fx", "fy", "cx", "cy", "max_fov_deg"};
    for (const camera_detail::ParamField& f : fields) keys.push_back(f.key);
    r.allowKeys(keys);
    for (const camera_detail::ParamField& f : fields) {
      if (f.number) {
        m.*f.number = r.number(f.key);
      } else if (f.min_count == f.max_count) {
        m.*f.list = r.numbers(f.key, f.min_count);
      } else {
        m.*f.list = r.numbers(f.key);
        const size_t n = (m.*f.list).size();
        if (n < static_cast<size_t>(f.min_count) || n > static_cast<size_t>(f.max_count)) {
          r.member(f.key).fail(std::string(modelTypeName(m.type)) + " needs " + std::to_string(f.min_count) +
                               " to " + std::to_string(f.max_count) + " values " + f.form + ", got " +
                               std::to_string(n));
        }
      }
    }
  });
  m.fx = r.number("fx");
  m.fy = r.number("fy");
  m.cx = r.number("cx");
  m.cy = r.number("cy");
  m.max_fov_deg = r.number("max_fov_deg");
  try {
    m.validate();
  } catch (const InputError& e) {
    rethrowWithPrefix(e, key_path.empty() ? std::string() : key_path + ".");
  }
  return m;
}

namespace {

ordered_json cameraModelToOrderedJson(const CameraModel& m) {
  ordered_json j{{"type", std::string(modelTypeName(m.type))},
                 {"fx", m.fx}, {"fy", m.fy}, {"cx", m.cx}, {"cy", m.cy},
                 {"max_fov_deg", m.max_fov_deg}};
  camera_detail::dispatch(m.type, [&](auto tag) {
    for (const camera_detail::ParamField& f : decltype(tag)::Impl::kParams) {
      if (f.number) {
        j[f.key] = m.*f.number;
      } else {
        j[f.key] = m.*f.list;
      }
    }
  });
  return j;
}

ordered_json rigToOrderedJson(const Rig& rig) {
  ordered_json cameras = ordered_json::array();
  for (const RigCamera& cam : rig.cameras) {
    ordered_json c{{"name", cam.name},
                   {"image_size", {cam.width, cam.height}},
                   {"model", cameraModelToOrderedJson(cam.model)}};
    if (cam.pose) c["pose"] = poseToJson(*cam.pose);
    if (!cam.mask_path.empty()) c["mask"] = cam.mask_path;
    if (!cam.extra.is_null()) c["extra"] = ordered_json(cam.extra);
    cameras.push_back(std::move(c));
  }
  ordered_json j{{"format", kRigFormat}, {"cameras", std::move(cameras)}};
  if (!rig.extra.is_null()) j["extra"] = ordered_json(rig.extra);
  return j;
}

}  // namespace

json cameraModelToJson(const CameraModel& model) { return json(cameraModelToOrderedJson(model)); }

Rig rigFromJson(const json& j, const fs::path& base_dir, bool load_masks) {
  const JsonReader r(j);
  r.allowKeys({"format", "cameras", "extra"});
  const JsonReader format = r.member("format");
  if (format.asString() != kRigFormat) {
    format.fail(std::string("expected '") + kRigFormat + "', got '" + format.asString() + "'");
  }
  Rig rig;
  const JsonReader cameras = r.member("cameras");
  if (cameras.size() == 0) cameras.fail("must hold at least one camera");
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    RigCamera cam = readCamera(cameras[i], base_dir, load_masks);
    for (std::size_t k = 0; k < rig.cameras.size(); ++k) {
      if (rig.cameras[k].name == cam.name) {
        cameras[i].member("name").fail("duplicate camera name '" + cam.name + "' (also " +
                                       joinIndex("cameras", k) + ")");
      }
    }
    rig.cameras.push_back(std::move(cam));
  }
  rig.extra = r.extra();
  return rig;
}

json rigToJson(const Rig& rig) { return json(rigToOrderedJson(rig)); }

Rig readRig(const fs::path& path) {
  return readJsonFileAs(path, [&](const json& j) { return rigFromJson(j, path.parent_path(), true); });
}

void resolveMaskPaths(Rig& rig, const fs::path& base_dir) {
  for (RigCamera& cam : rig.cameras) {
    if (!cam.mask_path.empty() && fs::path(cam.mask_path).is_relative()) {
      cam.mask_path = (fs::absolute(base_dir) / cam.mask_path).lexically_normal().string();
    }
  }
}

void writeRig(const fs::path& path, const Rig& rig) {
  writeFileAtomic(path, dumpJsonPretty(rigToOrderedJson(rig)));
}

// ---- Rig ----

const RigCamera* Rig::find(const std::string& name) const {
  for (const RigCamera& cam : cameras) {
    if (cam.name == name) return &cam;
  }
  return nullptr;
}

RigCamera* Rig::find(const std::string& name) {
  return const_cast<RigCamera*>(static_cast<const Rig&>(*this).find(name));
}

namespace {

const RigCamera& stereoCamera(const Rig& rig, const std::string& name) {
  if (const RigCamera* cam = rig.find(name)) return *cam;
  std::string names;
  for (const RigCamera& cam : rig.cameras) names += (names.empty() ? "'" : ", '") + cam.name + "'";
  throw InputError("cameras: no camera named '" + name +
                   "' (a stereo rig has cameras 'left' and 'right'; this rig has " +
                   (names.empty() ? std::string("none") : names) + ")");
}

}  // namespace

void checkStereoRig(const Rig& rig, const fs::path& path) {
  try {
    stereoCamera(rig, "left");
    stereoCamera(rig, "right");
  } catch (const InputError& e) {
    rethrowWithPrefix(e, path.string() + ": ");
  }
}

const RigCamera& Rig::left() const { return stereoCamera(*this, "left"); }
const RigCamera& Rig::right() const { return stereoCamera(*this, "right"); }
RigCamera& Rig::left() { return const_cast<RigCamera&>(stereoCamera(*this, "left")); }
RigCamera& Rig::right() { return const_cast<RigCamera&>(stereoCamera(*this, "right")); }

}  // namespace fslab
