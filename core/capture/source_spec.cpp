#include "core/capture/source_spec.h"

#include <cmath>

#include "core/util/error.h"

namespace fslab {
namespace {

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

SourceSpec parseSourceSpec(const std::string& text) {
  const std::string where = "--source '" + text + "'";
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw InputError(where + ": expected KIND:ARGS with KIND one of aravis, aravis-mixed, v4l2, v4l2-mixed, "
                     "recording, synthetic");
  const std::string kind = text.substr(0, colon), rest = text.substr(colon + 1);
  SourceSpec spec;
  spec.text = text;
  auto ids = [&](std::size_t n, const char* form) {
    auto v = splitComma(rest);
    bool ok = v.size() == n;
    for (auto& s : v) ok = ok && !s.empty();
    if (!ok) throw InputError(where + ": expected " + form);
    return v;
  };
  if (kind == "aravis") {
    spec.kind = SourceSpec::Kind::Aravis;
    spec.ids = ids(2, "aravis:LEFT_ID,RIGHT_ID");
  } else if (kind == "aravis-mixed") {
    spec.kind = SourceSpec::Kind::AravisMixed;
    spec.ids = ids(1, "aravis-mixed:ID");
  } else if (kind == "v4l2") {
    spec.kind = SourceSpec::Kind::V4l2;
    spec.ids = ids(2, "v4l2:/dev/videoA,/dev/videoB");
  } else if (kind == "v4l2-mixed") {
    spec.kind = SourceSpec::Kind::V4l2Mixed;
    spec.ids = ids(1, "v4l2-mixed:/dev/videoN");
  } else if (kind == "recording") {
    spec.kind = SourceSpec::Kind::Recording;
    if (rest.empty()) throw InputError(where + ": expected recording:DIR");
    spec.target = rest;
  } else if (kind == "synthetic") {
    spec.kind = SourceSpec::Kind::Synthetic;
    if (rest.empty()) throw InputError(where + ": expected synthetic:floor|road|SCENE.json");
    spec.target = rest;
  } else {
    throw InputError(where + ": unknown kind '" + kind +
                     "' (aravis, aravis-mixed, v4l2, v4l2-mixed, recording, synthetic)");
  }
  if (spec.ids.size() == 2 && spec.ids[0] == spec.ids[1])
    throw InputError(where + ": the left and right cameras are the same");
  return spec;
}

std::unique_ptr<FrameSource> openSource(const SourceSpec& spec, const SourceOptions& options) {
  CameraSourceOptions cam = options.camera;
  cam.source = spec.text;
  cam.swap_fields = options.swap_fields;
  if (options.aravis.software_trigger && cam.software_trigger_fps <= 0)
    cam.software_trigger_fps = options.aravis.fps > 0 ? options.aravis.fps : 10.0;
  switch (spec.kind) {
    case SourceSpec::Kind::Aravis:
      return makeStereoCameraSource(aravisCamera(spec.ids[0], options.aravis),
                                    aravisCamera(spec.ids[1], options.aravis), cam);
    case SourceSpec::Kind::AravisMixed:
      return makeMixedCameraSource(aravisCamera(spec.ids[0], options.aravis), cam);
    case SourceSpec::Kind::V4l2:
      cam.software_trigger_fps = 0;
      return makeStereoCameraSource(v4l2Camera(spec.ids[0], options.v4l2), v4l2Camera(spec.ids[1], options.v4l2),
                                    cam);
    case SourceSpec::Kind::V4l2Mixed:
      cam.software_trigger_fps = 0;
      return makeMixedCameraSource(v4l2Camera(spec.ids[0], options.v4l2), cam);
    case SourceSpec::Kind::Recording: {
      ReplayOptions r = options.replay;
      if (options.swap_fields) r.swap_fields = true;
      return makeReplaySource(spec.target, r);
    }
    case SourceSpec::Kind::Synthetic:
      return makeSyntheticSource(spec.target, options.synthetic);
  }
  throw InputError("--source '" + spec.text + "': not handled");
}

SourceSpec CaptureRequest::check() const {
  const SourceSpec spec = parseSourceSpec(source);
  auto nonNegative = [](const char* what, double v) {
    if (!std::isfinite(v) || v < 0) throw InputError(std::string(what) + ": " + std::to_string(v) + " (must be >= 0)");
  };
  nonNegative("width", width);
  nonNegative("height", height);
  nonNegative("offset x", x);
  nonNegative("offset y", y);
  nonNegative("fps", fps);
  nonNegative("exposure (us)", exposure_us);
  nonNegative("packet size", packet_size);
  nonNegative("pairing tolerance (ms)", tolerance_ms);
  if (!std::isfinite(gain)) throw InputError("gain: not a finite number");
  if (trigger != "free" && trigger != "software")
    throw InputError("trigger '" + trigger + "': expected free or software");
  return spec;
}

SourceOptions CaptureRequest::options() const {
  SourceOptions opt;
  opt.swap_fields = swap_fields;
  opt.aravis.pixel_format = pixel_format;
  opt.aravis.width = width;
  opt.aravis.height = height;
  opt.aravis.x = x;
  opt.aravis.y = y;
  opt.aravis.fps = fps;
  opt.aravis.exposure_us = exposure_us;
  opt.aravis.gain = gain;
  opt.aravis.packet_size = packet_size;
  opt.aravis.software_trigger = trigger == "software";
  opt.v4l2.fourcc = pixel_format;
  opt.v4l2.width = width;
  opt.v4l2.height = height;
  opt.v4l2.fps = fps;
  opt.camera.pairing_tolerance_ns = static_cast<std::int64_t>(tolerance_ms * 1e6);
  opt.replay.realtime = realtime;
  if (fps > 0) opt.synthetic.fps = fps;
  opt.synthetic.realtime = true;
  return opt;
}

nlohmann::json CaptureRequest::toJson() const {
  return {{"source", source},   {"swap_fields", swap_fields}, {"width", width},
          {"height", height},   {"x", x},                     {"y", y},
          {"fps", fps},         {"pixel_format", pixel_format}, {"exposure_us", exposure_us},
          {"gain", gain},       {"packet_size", packet_size}, {"trigger", trigger},
          {"tolerance_ms", tolerance_ms}, {"realtime", realtime}};
}

CaptureRequest CaptureRequest::fromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("capture settings: expected an object");
  CaptureRequest r;
  auto get = [&](const char* key, auto& value) {
    if (!j.contains(key)) return;
    try {
      j.at(key).get_to(value);
    } catch (const nlohmann::json::exception&) {
      throw InputError(std::string("capture settings: ") + key + ": wrong type");
    }
  };
  get("source", r.source);
  get("swap_fields", r.swap_fields);
  get("width", r.width);
  get("height", r.height);
  get("x", r.x);
  get("y", r.y);
  get("fps", r.fps);
  get("pixel_format", r.pixel_format);
  get("exposure_us", r.exposure_us);
  get("gain", r.gain);
  get("packet_size", r.packet_size);
  get("trigger", r.trigger);
  get("tolerance_ms", r.tolerance_ms);
  get("realtime", r.realtime);
  return r;
}

}  // namespace fslab
