// What the app measures and shows: one stereo pair with its rig and landmarks. Plain
// data, built by whoever loads it (a built-in scene, image files, a recording's frame, a
// live source's frame or a session file; the loaders below run in the app's jobs, and
// tests call them directly) and handed to the window in one piece on the GUI thread.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include <filesystem>

#include "core/io/floor_params.h"
#include "core/io/landmarks.h"
#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/objects/objects_params.h"
#include "core/session/session.h"

namespace fslab {
struct Scene;
}

namespace fslab {

struct Workspace {
  std::string title;          // shown in the window title, e.g. "demo: floor"
  cv::Mat left, right;        // CV_8UC1 (or BGR) images of the cameras "left" and "right"
  // left and right are the two fields of one camera's mixed frame (core/io/mixed_frame.h:
  // half the rig's rows each); the views show them at full size (fullFrameView) and the
  // floor job measures them as fields. swap_fields: the left camera is in the odd rows.
  bool fields = false;
  bool swap_fields = false;
  Rig rig;
  Landmarks landmarks;
  Observations observations;  // picked or detected pixels; `cameras` only for now
  std::optional<TargetArea> target_area;
  SessionSource source;                    // where the pair came from (saved in sessions)
  std::optional<FloorParams> floor_params;  // a session's parameters, applied on show
  std::optional<ObjectsParams> objects_params;
  long recording_frames = 0;               // a recording: its number of frames
  // What the source says of itself: a recording's recordingWarnings (a camera lost, a
  // gap, a clock step; core/io/recording.h), as `fslab-cli floor --recording` prints them.
  std::vector<Warning> source_warnings;
  std::shared_ptr<const Scene> scene;  // a built-in scene: its truth (heightAt)
};

// Renders the built-in synthetic scene `name` (core/synth) into a workspace. Slow (a
// second or more): call it in a job. `progress` may be null; throws InputError for an
// unknown name, or whatever the progress callback throws (Cancelled).
Workspace builtinSceneWorkspace(const std::string& name,
                                const std::function<void(double)>& progress);

// The scene's truth area as a target area (the floor-plane rectification paper's, axis-aligned: width along X,
// length along Z).
TargetArea sceneTargetArea(const Scene& scene);

// A stereo pair of image files measured with `rig` (cameras "left" and "right"). Throws
// InputError naming the file: unreadable, not an image, or not the rig camera's size.
Workspace imagesWorkspace(const std::filesystem::path& left, const std::filesystem::path& right,
                          const Rig& rig, const Landmarks& landmarks = {});

// Frame `frame` (a frames.csv index) of a recording; the rig is `rig` if given, else the
// one the recording's session.json holds. A mixed recording's frame gives the two fields
// (Workspace::fields). InputError for an index the recording does not have, images that
// are not the rig's size, or no rig anywhere.
Workspace recordingWorkspace(const std::filesystem::path& dir, long frame,
                             const std::optional<Rig>& rig, const Landmarks& landmarks = {});

// Everything a session file names: its source loaded as above (a live source's session
// gives no images: the window opens the source), then the session's rig, landmarks,
// picks and parameters on top.
Workspace sessionWorkspace(const Session& session, const std::function<void(double)>& progress);

// The session that reopens `w`, with the floor parameters in use (nullopt: none yet).
Session sessionOf(const Workspace& w, const std::optional<FloorParams>& floor);

// Image and rig sizes agree: InputError "left.png is 640x480 px, the rig's camera 'left'
// is 1536x1536 px".
void checkImageMatchesRig(const cv::Mat& image, const RigCamera& cam, const std::string& name);
// A frame's two images against the rig; fields must have their field's rows.
void checkFrameMatchesRig(const cv::Mat& left, const cv::Mat& right, bool fields, bool swap_fields,
                          const Rig& rig);

// What the views show and picking uses for the left (or right) camera: its image, or its
// field at the full frame's size (fieldToFullFrame), so that pixels are full-frame pixels.
cv::Mat fullFrameView(const cv::Mat& image, bool fields, bool left, bool swap_fields, const Rig& rig);
inline cv::Mat fullFrameView(const Workspace& w, bool left) {
  return fullFrameView(left ? w.left : w.right, w.fields, left, w.swap_fields, w.rig);
}

}  // namespace fslab
