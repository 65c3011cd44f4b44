// fslab-cli floor: floor heights around the foothold (the floor-plane rectification
// paper) for one stereo pair or every frame of a recording (stereo, or one camera's mixed
// frames): the arguments are parsed, each frame runs core/tasks/floor_frame.h, and the
// files are written through the exports table (core/tasks/exports.h).
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/io/report.h"
#include "core/floor/floor_output.h"
#include "core/floor/floor_pipeline.h"
#include "core/io/floor_params.h"
#include "core/io/image_io.h"
#include "core/io/json_reader.h"
#include "core/io/landmarks.h"
#include "core/io/mixed_frame.h"
#include "core/io/recording.h"
#include "core/pose/detect_and_refine.h"
#include "core/io/rig.h"
#include "core/pose/pose_estimator.h"
#include "core/pose/pose_json.h"
#include "core/util/error.h"
#include "core/tasks/exports.h"
#include "core/tasks/floor_frame.h"
#include "core/util/output_set.h"

namespace fslab::cli {
namespace {

struct FloorArgs {
  std::string rig, left, right, recording, params, landmarks, observations;
  std::string rig_out, report, frames_out, frames;
  std::map<std::string, std::string> exports;  // floorExports()' CLI flag -> path
  bool joint = false, independent = false;
  bool z_up = false;  // points and raster in ROS's frame (core/io/output_frame.h)
  double max_rms_px = PoseOptions().max_rms_px;

  const std::string& exportPath(const std::string& id) const { return exports.at(exportSpec(floorExports(), id).cli_flag); }
};

struct FramePaths {
  std::optional<long> index;  // set for recordings
  std::int64_t t_ns = 0;      // a recording's time (the left camera's for a pair)
  std::filesystem::path left, right;
  std::filesystem::path mixed;  // a mixed recording's frame (then left, right are empty)
};

std::string framePrefix(const std::optional<long>& frame) {
  return frame ? "frame " + std::to_string(*frame) + ": pose: " : "pose: ";
}

int runFloor(const FloorArgs& a) {
  const bool from_recording = !a.recording.empty();
  if (from_recording && (!a.left.empty() || !a.right.empty()))
    throw InputError("give either --left/--right or --recording, not both");
  if (!from_recording && (a.left.empty() || a.right.empty()))
    throw InputError("give --left and --right (or --recording)");
  if (!a.observations.empty() && a.landmarks.empty())
    throw InputError("--observations needs --landmarks");
  // Only the cloud and the raster have a frame to change: said, rather than ignored.
  if (a.z_up && a.exportPath("points").empty() && a.exportPath("raster").empty())
    throw InputError("--z-up changes the frame of --points-out and --raster only: give one of them");
  const std::optional<FrameRange> range = frameRangeOption(a.frames, a.recording);
  if (from_recording) {
    std::string single;  // "--grid-out/--rectified-left/--rectified-right/--disparity"
    bool asked = false;
    for (const auto& e : floorExports()) {
      if (!e.single_frame) continue;
      single += (single.empty() ? "" : "/") + e.cli_flag;
      asked = asked || !a.exports.at(e.cli_flag).empty();
    }
    if (asked) throw InputError(single + " are for a single pair, not --recording");
  }
  // Every output is checked before anything is read, and all are written together at the end.
  std::vector<std::filesystem::path> inputs{a.rig, a.left, a.right, a.params, a.landmarks, a.observations};
  for (const auto& p : recordingInputs(a.recording)) inputs.push_back(p);
  if (!from_recording && !a.frames_out.empty()) throw InputError("--frames-out is for --recording");
  // Declared in the order their messages have always been checked in: --frames-out
  // after --grid-out.
  std::vector<OutputSet::Output> declared;
  for (const auto& e : floorExports()) {
    const std::string& path = a.exports.at(e.cli_flag);
    if (const std::string problem = e.pathProblem(path); !problem.empty())
      throw InputError(e.cli_flag + " " + path + ": " + problem);
    for (OutputSet::Output& o : e.outputs(path)) declared.push_back(std::move(o));
    if (e.id == "grid") declared.push_back({"--frames-out", a.frames_out});
  }
  declared.push_back({"--rig-out", a.rig_out});
  declared.push_back({"--report", a.report});
  OutputSet outputs(declared, inputs);

  Report report("floor");
  Rig rig = readRig(a.rig);
  report.addInput("rig", a.rig);
  checkStereoRig(rig, a.rig);
  FloorParams params;
  if (!a.params.empty()) {
    params = readFloorParams(a.params);
    report.addInput("params", a.params);
  } else {
    // The spec's example: the floor-plane rectification paper's target area.
    params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  }
  params.check();

  std::vector<FramePaths> frames;
  bool mixed_swap = false;
  // What the recording lost or where its clock stepped: said before measuring, kept for
  // the report.
  std::vector<Warning> recording_warnings;
  if (from_recording) {
    Recording rec = readRecording(a.recording);
    recording_warnings = recordingWarnings(rec);
    for (const Warning& w : recording_warnings) std::cerr << warningLine(w) << "\n";
    report.addInput("recording", recordingInputs(a.recording).front());  // frames.csv, or cam0/data.csv
    if (rec.frames.empty()) throw InputError(a.recording + ": the recording has no frames");
    if (range) selectFrames(&rec, *range, "--frames");
    if (rec.mixed) mixed_swap = recordingSwapFields(rec);
    for (const RecordingFrame& f : rec.frames) {
      if (rec.mixed) frames.push_back({f.index, f.t_ns, {}, {}, f.mixed});
      else frames.push_back({f.index, f.t_left_ns, f.left, f.right, {}});
    }
  } else {
    frames.push_back({std::nullopt, 0, a.left, a.right, {}});
    report.addInput("left", a.left);
    report.addInput("right", a.right);
  }

  // Section II: the rig's poses are the approximate start, refined from the landmarks;
  // on a recording each frame starts from the previous frame's pose.
  std::optional<PoseTracker> tracker;
  std::optional<Observations> observations;
  if (!a.landmarks.empty()) {
    Landmarks landmarks = readLandmarks(a.landmarks);
    report.addInput("landmarks", a.landmarks);
    if (!a.observations.empty()) {
      observations = readObservations(a.observations);
      report.addInput("observations", a.observations);
    }
    DetectOptions detect;
    detect.pose.joint = !a.independent;
    detect.pose.max_rms_px = a.max_rms_px;
    tracker.emplace(rig, std::move(landmarks), detect);
  }

  FloorPipeline pipeline;
  FloorFrameOptions options;
  options.run.dense = !a.exportPath("disparity").empty();
  options.run.grid = (!a.exportPath("grid").empty() || !a.exportPath("raster").empty()) && !from_recording;
  // A recording's cloud holds every frame's points (a pair's are the result's own).
  const bool recording_points = from_recording && !a.exportPath("points").empty();
  FloorPoints points;
  // The parameters and the rig together: name both.
  options.configure_context =
      (a.params.empty() ? std::string("the default parameters") : a.params) + " with " + a.rig + ": ";
  std::string csv = floorCsvHeader(from_recording);
  std::string frames_csv = floorFramesCsvHeader();
  std::vector<Warning> warnings = recording_warnings;
  nlohmann::json per_frame = nlohmann::json::array();
  FloorResult result;
  double pose_ms = 0, total_ms = 0;
  size_t valid = 0, samples = 0;
  for (const FramePaths& f : frames) {
    // Checked against the rig here so that a message names the file.
    // A mixed frame is split into its fields once: the frame's left and right are them.
    FloorFrame frame = readFloorFrame(rig, f.left, f.right, f.mixed, mixed_swap, f.index);
    if (tracker && observations) {
      frame.observations = &observations->cameras;
      if (f.index) {
        const auto it = observations->frames.find(*f.index);
        if (it != observations->frames.end()) frame.observations = &it->second;
        else if (!observations->frames.empty())
          throw InputError(a.observations + ": no observations for frame " + std::to_string(*f.index));
      }
    }
    // A refined pose's fits go to stderr at once (with its warnings); a rejected one's
    // too, and the message names the frame.
    options.on_pose = [&](const PoseResult& pose) { std::cerr << poseText(pose, framePrefix(f.index)); };
    FloorFrameResult r;
    try {
      r = runFloorFrame(pipeline, tracker ? &*tracker : nullptr, rig, frame, params, options);
    } catch (const PoseRejected& e) {
      std::cerr << poseText(e.result(), framePrefix(f.index));
      if (!f.index) throw;
      throw InputError("frame " + std::to_string(*f.index) + ": " + e.what());
    }
    rig = r.rig;
    nlohmann::json frame_report;
    if (f.index) frame_report["frame"] = *f.index;
    if (r.pose) {
      frame_report["pose"] = poseFitsToJson(*r.pose);
      frame_report["pose_rms_px"] = r.pose->rms_px;
      if (r.landmarks_detected) frame_report["landmarks_detected"] = *r.landmarks_detected;
      pose_ms += r.pose_ms;
    }
    result = std::move(r.floor);
    appendFloorCsvRows(&csv, result.samples, f.index);
    if (recording_points) appendFloorPoints(&points, result.samples, *f.index);
    size_t frame_valid = 0;
    for (const FloorSample& s : result.samples) frame_valid += s.valid;
    valid += frame_valid;
    samples += result.samples.size();
    total_ms += result.timings.total_ms;
    frame_report["valid_fraction"] = result.valid_fraction;
    for (const Warning& w : r.floor_warnings) std::cerr << warningLine(w) << "\n";
    std::vector<Warning> frame_warnings = r.pose_warnings;
    frame_warnings.insert(frame_warnings.end(), r.floor_warnings.begin(), r.floor_warnings.end());
    warnings.insert(warnings.end(), frame_warnings.begin(), frame_warnings.end());
    if (from_recording) {
      appendFloorFramesCsvRow(&frames_csv, *f.index, f.t_ns, result.valid_fraction, r.poseRmsPx(), frame_warnings);
      per_frame.push_back(frame_report);
      info() << "frame " << *f.index << ": " << frame_valid << "/" << result.samples.size() << " matched\n";
    } else {
      for (auto& [k, v] : frame_report.items()) report.results()[k] = v;
    }
  }
  const FloorRectification& rect = *result.rect;

  // Everything is computed: now stage each output (renamed together by commit below).
  using Tmp = const std::filesystem::path&;
  const FloorExportSource source{result, params, csv, recording_points ? &points : nullptr,
                                 a.z_up ? OutputFrame::kRosZUp : OutputFrame::kFslab};
  for (const auto& e : floorExports()) e.stage(outputs, source);
  outputs.write("--rig-out", [&](Tmp tmp) { writeRig(tmp, rig); });
  outputs.write("--frames-out", frames_csv);

  const double valid_fraction = samples ? double(valid) / samples : 0.0;
  info() << "floor: psize " << rect.psize() * 1000.0 << " mm, rectified " << rect.width() << "x"
            << rect.height() << " px, search +-" << params.searchRangePx() << " px, " << valid << "/" << samples
            << " samples matched (" << valid_fraction * 100.0 << "%) over " << frames.size() << " frame(s)\n";

  report.setParameters(floorParamsToJson(params));
  report.setPoses(rig);
  report.addWarnings(warnings);
  if (tracker) report.addTiming("pose", pose_ms);
  report.addTiming("maps", result.timings.maps_ms);
  report.addTiming("rectify", result.timings.rectify_ms);
  report.addTiming("match", result.timings.match_ms);
  report.addTiming("heights", result.timings.heights_ms);
  report.addTiming("total", total_ms + pose_ms);
  auto& res = report.results();
  res["psize"] = rect.psize();
  res["rectified_size"] = {rect.width(), rect.height()};
  res["search_range_px"] = params.searchRangePx();
  res["valid_fraction"] = valid_fraction;
  res["samples"] = samples;
  res["valid_samples"] = valid;
  res["frames"] = frames.size();
  if (from_recording) res["per_frame"] = per_frame;
  if (range) res["frame_range"] = range->text();
  report.write(outputs, "--report");
  outputs.commit();
  printReportDetail(report, "floor: ");
  return 0;
}

const bool registered = registerCommand(
    "floor", "Floor heights in the target area from a fisheye stereo pair (the floor-plane rectification paper)",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<FloorArgs>();
      sub.add_option("--rig", a->rig, "rig file (fslab.rig.v1)")->required();
      sub.add_option("--left", a->left, "left fisheye image");
      sub.add_option("--right", a->right, "right fisheye image");
      sub.add_option("--recording", a->recording, "recording folder instead of --left/--right");
      addFrameRangeOption(sub, &a->frames);
      sub.add_option("--params", a->params, "floor parameters (fslab.floor.v1)");
      sub.add_option("--landmarks", a->landmarks, "landmarks: refine the rig's poses first");
      sub.add_option("--observations", a->observations, "landmark observations (else detected)");
      auto* joint = sub.add_flag("--joint", a->joint, "keep the rig's left-right relation fixed while refining (the default)");
      sub.add_flag("--independent", a->independent, "refine each camera's pose on its own")->excludes(joint);
      sub.add_option("--max-rms-px", a->max_rms_px, "reject a pose whose rms over a camera's observations exceeds this (px)")
          ->capture_default_str();
      sub.add_option("--rig-out", a->rig_out, "write the rig with the poses used")->check(outputPath());
      // The frame's files, from the exports table (core/tasks/exports.h); --out is required.
      for (const auto& e : floorExports()) {
        CLI::Option* o = sub.add_option(e.cli_flag, a->exports[e.cli_flag], e.cli_help)->check(outputPath());
        if (e.id == "heights") o->required();
      }
      sub.add_flag("--z-up", a->z_up,
                   "write --points-out and --raster in ROS's z-up frame (x = Z, y = X, z = Y) instead of fslab's +Y up");
      sub.add_option("--report", a->report, "report JSON")->check(outputPath());
      sub.add_option("--frames-out", a->frames_out, "per-frame CSV of a recording (matched, pose rms, warnings)")
          ->check(outputPath());
      return [a] { return runFloor(*a); };
    });

}  // namespace
}  // namespace fslab::cli
