#include "core/tasks/workspace.h"

#include <algorithm>

#include "core/io/image_io.h"
#include "core/io/mixed_frame.h"
#include "core/io/recording.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;

TargetArea sceneTargetArea(const Scene& scene) {
  TargetArea area;
  area.center = Eigen::Vector3d(scene.truth_area.x, 0.0, scene.truth_area.z);
  area.width = scene.truth_area.width;    // along X
  area.length = scene.truth_area.length;  // along Z (direction 0)
  return area;
}

Workspace builtinSceneWorkspace(const std::string& name,
                                const std::function<void(double)>& progress) {
  const Scene scene = builtinScene(name);
  RenderedScene rendered = renderScene(scene, progress);
  Workspace w;
  w.title = "demo: " + name;
  w.left = rendered.left;
  w.right = rendered.right;
  w.rig = std::move(rendered.rig);
  w.landmarks = std::move(rendered.landmarks);
  w.observations = std::move(rendered.observations);
  w.target_area = sceneTargetArea(scene);
  w.source.kind = SessionSource::Kind::kBuiltin;
  w.source.scene = name;
  w.scene = std::make_shared<const Scene>(scene);
  return w;
}

void checkImageMatchesRig(const cv::Mat& image, const RigCamera& cam, const std::string& name) {
  if (image.cols != cam.width || image.rows != cam.height) {
    throw InputError(name + " is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                     " px, the rig's camera '" + cam.name + "' is " + std::to_string(cam.width) +
                     "x" + std::to_string(cam.height) + " px");
  }
}

void checkFrameMatchesRig(const cv::Mat& left, const cv::Mat& right, bool fields, bool swap_fields,
                          const Rig& rig) {
  if (!fields) {
    checkImageMatchesRig(left, rig.left(), "the left image");
    checkImageMatchesRig(right, rig.right(), "the right image");
    return;
  }
  checkImageMatchesRig(left, fieldCamera(rig.left(), fieldLayout(true, swap_fields)), "the left field of the mixed frame");
  checkImageMatchesRig(right, fieldCamera(rig.right(), fieldLayout(false, swap_fields)),
                       "the right field of the mixed frame");
}

cv::Mat fullFrameView(const cv::Mat& image, bool fields, bool left, bool swap_fields, const Rig& rig) {
  if (!fields || image.empty()) return image;
  const RigCamera* cam = rig.find(left ? "left" : "right");
  const int rows = cam ? cam->height : 2 * image.rows;
  return fieldToFullFrame(image, fieldLayout(left, swap_fields), rows);
}

namespace {

void setPair(Workspace& w, const fs::path& left, const fs::path& right, const Rig& rig) {
  w.left = readGreyImage(left);
  w.right = readGreyImage(right);
  checkImageMatchesRig(w.left, rig.left(), left.string());
  checkImageMatchesRig(w.right, rig.right(), right.string());
  w.rig = rig;
}

}  // namespace

Workspace imagesWorkspace(const fs::path& left, const fs::path& right, const Rig& rig,
                          const Landmarks& landmarks) {
  Workspace w;
  setPair(w, left, right, rig);
  w.landmarks = landmarks;
  w.title = left.filename().string() + " + " + right.filename().string();
  w.source.kind = SessionSource::Kind::kImages;
  w.source.left = fs::absolute(left);
  w.source.right = fs::absolute(right);
  return w;
}

Workspace recordingWorkspace(const fs::path& dir, long frame, const std::optional<Rig>& rig,
                             const Landmarks& landmarks) {
  const Recording rec = readRecording(dir);
  if (rec.frames.empty()) throw InputError(dir.string() + ": the recording holds no frames");
  const auto it = std::find_if(rec.frames.begin(), rec.frames.end(),
                               [&](const RecordingFrame& f) { return f.index == frame; });
  if (it == rec.frames.end()) {
    throw InputError(dir.string() + ": no frame " + std::to_string(frame) + " (frames " +
                     std::to_string(rec.frames.front().index) + " to " +
                     std::to_string(rec.frames.back().index) + ")");
  }
  Rig use;
  if (rig) {
    use = *rig;
  } else if (std::optional<Rig> own = recordingRig(rec)) {
    use = std::move(*own);
  } else {
    throw InputError(dir.string() + ": the recording's session.json holds no rig; open a rig file first");
  }
  Workspace w;
  if (rec.mixed) {
    const cv::Mat mixed = readGreyImage(it->mixed);
    checkImageMatchesRig(mixed, use.left(), it->mixed.string());
    checkMixedFrame(mixed, it->mixed.string());
    w.swap_fields = recordingSwapFields(rec);
    Fields f = splitMixedFrame(mixed, w.swap_fields);
    w.left = std::move(f.left);
    w.right = std::move(f.right);
    w.fields = true;
    w.rig = use;
    checkFrameMatchesRig(w.left, w.right, true, w.swap_fields, use);  // the right camera's size too
  } else {
    setPair(w, it->left, it->right, use);
  }
  w.landmarks = landmarks;
  w.title = dir.filename().string() + " frame " + std::to_string(frame) + (rec.mixed ? " (mixed)" : "");
  w.source.kind = SessionSource::Kind::kRecording;
  w.source.recording = fs::absolute(dir);
  w.source.frame = frame;
  w.recording_frames = static_cast<long>(rec.frames.size());
  w.source_warnings = recordingWarnings(rec);
  return w;
}

Workspace sessionWorkspace(const Session& s, const std::function<void(double)>& progress) {
  Workspace w;
  switch (s.source.kind) {
    case SessionSource::Kind::kBuiltin: {
      w = builtinSceneWorkspace(s.source.scene, progress);
      if (s.rig) {
        // The session's poses; the scene's rendered masks where the session names none.
        Rig rig = *s.rig;
        for (RigCamera& cam : rig.cameras) {
          const RigCamera* rendered = w.rig.find(cam.name);
          if (cam.mask.empty() && rendered && rendered->width == cam.width &&
              rendered->height == cam.height) {
            cam.mask = rendered->mask;
          }
        }
        w.rig = std::move(rig);
      }
      break;
    }
    case SessionSource::Kind::kImages:
      if (!s.rig) throw InputError("the session's source is image files but it holds no rig");
      w = imagesWorkspace(s.source.left, s.source.right, *s.rig);
      break;
    case SessionSource::Kind::kRecording:
      w = recordingWorkspace(s.source.recording, s.source.frame, s.rig);
      break;
    case SessionSource::Kind::kLive:
      if (s.rig) w.rig = *s.rig;
      w.source = s.source;
      w.title = "live: " + s.source.spec;
      break;
  }
  if (!s.landmarks.landmarks.empty()) w.landmarks = s.landmarks;
  if (!s.observations.cameras.empty()) w.observations = s.observations;
  if (s.floor) {
    w.floor_params = s.floor;
    w.target_area = s.floor->target_area;
  }
  w.objects_params = s.objects;
  return w;
}

Session sessionOf(const Workspace& w, const std::optional<FloorParams>& floor) {
  Session s;
  s.source = w.source;
  if (!w.rig.cameras.empty()) {
    s.rig = w.rig;
    // A built-in scene's masks are rendered, not files: reopening renders them again
    // (sessionWorkspace), so the session names none.
    if (w.source.kind == SessionSource::Kind::kBuiltin) {
      for (RigCamera& cam : s.rig->cameras) cam.mask_path.clear();
    }
  }
  s.landmarks = w.landmarks;
  s.observations = w.observations;
  s.floor = floor;
  s.objects = w.objects_params;
  return s;
}

}  // namespace fslab
