// Scene files, "fslab.synth-scene.v1" (docs/synthetic-scenes.md). Strict like every
// fslab reader: unknown keys, wrong types and values outside their domain are errors
// naming the key path ("boxes[2].height: must be > 0"). Every key except `format` and
// `rig` may be left out; the defaults are Scene's.
#include <cmath>
#include <string>

#include "core/io/json_reader.h"
#include "core/synth/scene.h"
#include "core/util/error.h"

namespace fslab {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "fslab.synth-scene.v1";

void readOptional(const JsonReader& r, std::string_view key, double* v) {
  if (auto m = r.optionalMember(key)) *v = m->asNumber();
}

std::string readLabel(const JsonReader& r) {
  auto m = r.optionalMember("label");
  return m ? m->asString() : std::string();
}

Box readBox(const JsonReader& r) {
  r.allowKeys({"x", "z", "width", "length", "height", "yaw_deg", "label"});
  Box b;
  b.x = r.number("x");
  b.z = r.number("z");
  b.width = r.number("width");
  b.length = r.number("length");
  b.height = r.number("height");
  readOptional(r, "yaw_deg", &b.yaw_deg);
  b.label = readLabel(r);
  return b;
}

Cylinder readCylinder(const JsonReader& r) {
  r.allowKeys({"x", "z", "radius", "height", "label"});
  Cylinder c;
  c.x = r.number("x");
  c.z = r.number("z");
  c.radius = r.number("radius");
  c.height = r.number("height");
  c.label = readLabel(r);
  return c;
}

Ramp readRamp(const JsonReader& r) {
  r.allowKeys({"x", "z", "width", "length", "height", "yaw_deg", "label"});
  Ramp p;
  p.x = r.number("x");
  p.z = r.number("z");
  p.width = r.number("width");
  p.length = r.number("length");
  p.height = r.number("height");
  readOptional(r, "yaw_deg", &p.yaw_deg);
  p.label = readLabel(r);
  return p;
}

Shadow readShadow(const JsonReader& r) {
  r.allowKeys({"x", "z", "width", "length", "yaw_deg", "factor"});
  Shadow s;
  s.x = r.number("x");
  s.z = r.number("z");
  s.width = r.number("width");
  s.length = r.number("length");
  readOptional(r, "yaw_deg", &s.yaw_deg);
  readOptional(r, "factor", &s.factor);
  return s;
}

MarkerBoard readMarker(const JsonReader& r) {
  r.allowKeys({"landmark_id", "center", "normal", "size", "aruco_id"});
  MarkerBoard m;
  m.landmark_id = r.string("landmark_id");
  m.center = r.vector<3>("center");
  m.normal = r.vector<3>("normal");
  readOptional(r, "size", &m.size);
  m.aruco_id = r.integer("aruco_id");
  return m;
}

template <typename T, typename ReadFn>
void readList(const JsonReader& r, std::string_view key, ReadFn read, std::vector<T>* out) {
  auto list = r.optionalMember(key);
  if (!list) return;
  list->expectArray();
  for (std::size_t i = 0; i < list->size(); ++i) out->push_back(read((*list)[i]));
}

json labelled(json j, const std::string& label) {
  if (!label.empty()) j["label"] = label;
  return j;
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

Scene sceneFromJson(const json& j) {
  const JsonReader r(j);
  r.allowKeys({"format", "name", "rig", "boxes", "cylinders", "ramps", "shadows", "markers",
               "texture_scale", "seed", "gain_left", "gain_right", "noise_sigma", "rig_in_view",
               "supersample", "truth_area"});
  const std::string format = r.string("format");
  if (format != kFormat) {
    r.member("format").fail("must be \"" + std::string(kFormat) + "\", got \"" + format + "\"");
  }
  Scene s;
  if (auto m = r.optionalMember("name")) s.name = m->asString();
  {
    const JsonReader rig = r.member("rig");
    rig.expectObject();
    try {
      s.rig = rigFromJson(rig.value(), {}, /*load_masks=*/false);
    } catch (const InputError& e) {
      throw InputError(std::string("rig.") + e.what());
    }
  }
  readList(r, "boxes", readBox, &s.boxes);
  readList(r, "cylinders", readCylinder, &s.cylinders);
  readList(r, "ramps", readRamp, &s.ramps);
  readList(r, "shadows", readShadow, &s.shadows);
  readList(r, "markers", readMarker, &s.markers);
  readOptional(r, "texture_scale", &s.texture_scale);
  if (auto m = r.optionalMember("seed")) {
    const double seed = m->asNumber();
    if (seed < 0 || seed > 4294967295.0 || seed != std::floor(seed)) {
      m->fail("must be an integer in 0..4294967295");
    }
    s.seed = static_cast<unsigned>(seed);
  }
  readOptional(r, "gain_left", &s.gain_left);
  readOptional(r, "gain_right", &s.gain_right);
  readOptional(r, "noise_sigma", &s.noise_sigma);
  if (auto m = r.optionalMember("rig_in_view")) s.rig_in_view = m->asBool();
  if (auto m = r.optionalMember("supersample")) s.supersample = m->asInt();
  if (auto m = r.optionalMember("truth_area")) {
    m->allowKeys({"center", "width", "length", "cell"});
    const auto c = m->numbers("center", 2);
    s.truth_area.x = c[0];
    s.truth_area.z = c[1];
    s.truth_area.width = m->number("width");
    s.truth_area.length = m->number("length");
    if (auto cell = m->optionalMember("cell")) s.truth_area.cell = cell->asNumber();
  }
  s.validate();
  return s;
}

json sceneToJson(const Scene& s) {
  json j;
  j["format"] = kFormat;
  j["name"] = s.name;
  j["rig"] = rigToJson(s.rig);
  j["boxes"] = json::array();
  for (const Box& b : s.boxes) {
    j["boxes"].push_back(labelled({{"x", b.x}, {"z", b.z}, {"width", b.width}, {"length", b.length},
                                   {"height", b.height}, {"yaw_deg", b.yaw_deg}},
                                  b.label));
  }
  j["cylinders"] = json::array();
  for (const Cylinder& c : s.cylinders) {
    j["cylinders"].push_back(
        labelled({{"x", c.x}, {"z", c.z}, {"radius", c.radius}, {"height", c.height}}, c.label));
  }
  j["ramps"] = json::array();
  for (const Ramp& p : s.ramps) {
    j["ramps"].push_back(labelled({{"x", p.x}, {"z", p.z}, {"width", p.width}, {"length", p.length},
                                   {"height", p.height}, {"yaw_deg", p.yaw_deg}},
                                  p.label));
  }
  j["shadows"] = json::array();
  for (const Shadow& h : s.shadows) {
    j["shadows"].push_back({{"x", h.x}, {"z", h.z}, {"width", h.width}, {"length", h.length},
                            {"yaw_deg", h.yaw_deg}, {"factor", h.factor}});
  }
  j["markers"] = json::array();
  for (const MarkerBoard& m : s.markers) {
    j["markers"].push_back({{"landmark_id", m.landmark_id}, {"center", vec(m.center)},
                            {"normal", vec(m.normal)}, {"size", m.size}, {"aruco_id", m.aruco_id}});
  }
  j["texture_scale"] = s.texture_scale;
  j["seed"] = s.seed;
  j["gain_left"] = s.gain_left;
  j["gain_right"] = s.gain_right;
  j["noise_sigma"] = s.noise_sigma;
  j["rig_in_view"] = s.rig_in_view;
  j["supersample"] = s.supersample;
  j["truth_area"] = {{"center", {s.truth_area.x, s.truth_area.z}},
                     {"width", s.truth_area.width},
                     {"length", s.truth_area.length},
                     {"cell", s.truth_area.cell}};
  return j;
}

}  // namespace fslab
