#include "core/capture/source_spec.h"

#include "core/util/error.h"

namespace fslab::capture {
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

}  // namespace fslab::capture
