// fslab-cli map: every frame of a recording measured as `floor` measures it and fused into
// one world-fixed map (core/tasks/map_run.h), each frame's pose from POSES.csv or tracked
// from the landmarks; the files are written through the map's exports table
// (core/tasks/exports.h).
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/io/floor_params.h"
#include "core/io/landmarks.h"
#include "core/io/poses.h"
#include "core/io/recording.h"
#include "core/io/report.h"
#include "core/io/rig.h"
#include "core/pose/pose_estimator.h"
#include "core/tasks/exports.h"
#include "core/tasks/map_run.h"
#include "core/util/error.h"
#include "core/util/output_set.h"

namespace fslab::cli {
namespace {

struct MapArgs {
  std::string rig, recording, poses, landmarks, params, report, frames;
  std::map<std::string, std::string> exports;  // mapExports()' CLI flag -> path
  double cell = 0;
  double gate = HeightMapOptions().gate_k;
  int min_count = HeightMapOptions().min_count;
  bool z_up = false;
};

int runMap(const MapArgs& a) {
  if (a.poses.empty() == a.landmarks.empty()) throw InputError("give either --poses or --landmarks (one of them)");
  const std::string& raster = a.exports.at("--raster");
  if (a.z_up && raster.empty()) throw InputError("--z-up changes the frame of --raster only: give it");
  const std::optional<FrameRange> range = frameRangeOption(a.frames, a.recording);
  MapRunOptions options;
  options.map.cell = a.cell;
  options.map.gate_k = a.gate;
  options.map.min_count = a.min_count;
  try {
    options.check();
  } catch (const InputError& e) {
    // The options' names as the command line spells them.
    const std::string m = e.what();
    throw InputError((m.rfind("cell", 0) == 0 ? "--cell" : m.rfind("gate", 0) == 0 ? "--gate" : "--min-count") +
                     m.substr(m.find(':')));
  }

  std::vector<std::filesystem::path> inputs{a.rig, a.poses, a.landmarks, a.params};
  for (const auto& p : recordingInputs(a.recording)) inputs.push_back(p);
  std::vector<OutputSet::Output> declared;
  for (const auto& e : mapExports()) {
    const std::string& path = a.exports.at(e.cli_flag);
    if (const std::string problem = e.pathProblem(path); !problem.empty())
      throw InputError(e.cli_flag + " " + path + ": " + problem);
    for (OutputSet::Output& o : e.outputs(path)) declared.push_back(std::move(o));
  }
  declared.push_back({"--report", a.report});
  OutputSet outputs(declared, inputs);

  Report report("map");
  const Rig rig = readRig(a.rig);
  report.addInput("rig", a.rig);
  checkStereoRig(rig, a.rig);
  FloorParams params;
  if (!a.params.empty()) {
    params = readFloorParams(a.params);
    report.addInput("params", a.params);
  } else {
    params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};  // as `floor`'s default
  }
  params.check();
  options.configure_context =
      (a.params.empty() ? std::string("the default parameters") : a.params) + " with " + a.rig + ": ";

  Recording rec = readRecording(a.recording);
  const std::vector<Warning> recording_warnings = recordingWarnings(rec);
  for (const Warning& w : recording_warnings) std::cerr << warningLine(w) << "\n";
  report.addInput("recording", std::filesystem::path(a.recording) / "frames.csv");
  if (rec.frames.empty()) throw InputError(a.recording + ": the recording has no frames");
  if (range) selectFrames(&rec, *range, "--frames");
  const bool swap = rec.mixed && recordingSwapFields(rec);

  PoseTrack poses;
  std::optional<PoseTracker> tracker;
  if (!a.poses.empty()) {
    poses = readPoses(a.poses);
    report.addInput("poses", a.poses);
    // Every frame's pose before any frame is measured: a missing one is named at once.
    for (const RecordingFrame& f : rec.frames)
      if (!poses.count(f.index)) throw InputError(a.poses + ": no pose for frame " + std::to_string(f.index));
  } else {
    tracker.emplace(rig, readLandmarks(a.landmarks));
    report.addInput("landmarks", a.landmarks);
  }

  MapRun run(rig, params, options, tracker ? &*tracker : nullptr);
  std::vector<Warning> warnings = recording_warnings;
  nlohmann::json per_frame = nlohmann::json::array();
  double floor_ms = 0, pose_ms = 0, fuse_ms = 0;
  std::size_t samples = 0, valid = 0;
  for (const RecordingFrame& f : rec.frames) {
    const FloorFrame frame = readFloorFrame(rig, f.left, f.right, f.mixed, swap, f.index);
    MapRunFrame r;
    try {
      r = run.addFrame(frame, tracker ? nullptr : &poses.at(f.index));
    } catch (const PoseRejected& e) {
      throw InputError("frame " + std::to_string(f.index) + ": " + e.what());
    }
    for (const Warning& w : r.warnings) std::cerr << warningLine(w) << "\n";
    warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
    samples += r.samples;
    valid += r.valid;
    floor_ms += r.floor_ms;
    pose_ms += r.pose_ms;
    fuse_ms += r.fuse_ms;
    nlohmann::json fr{{"frame", f.index},
                      {"valid_fraction", r.valid_fraction},
                      {"cells", r.fused.cells},
                      {"new_cells", r.fused.new_cells},
                      {"gated", r.fused.gated},
                      {"matched_fraction", r.fused.matched_fraction}};
    if (r.pose) fr["pose_rms_px"] = r.pose->rms_px;
    per_frame.push_back(fr);
    info() << "frame " << f.index << ": " << r.valid << "/" << r.samples << " matched, " << r.fused.cells
           << " cells (" << r.fused.new_cells << " new, " << r.fused.gated << " gated)\n";
  }

  const HeightMap& map = run.map();
  const MapExportSource source{map, a.z_up ? OutputFrame::kRosZUp : OutputFrame::kFslab};
  for (const auto& e : mapExports()) e.stage(outputs, source);

  std::size_t reliable = 0;
  for (const MapCell& c : map.cells()) reliable += c.reliable;
  info() << "map: " << map.size() << " cells (" << reliable << " seen >= " << options.map.min_count
         << " times), " << map.gatedTotal() << " observations gated, " << valid << "/" << samples
         << " samples matched over " << rec.frames.size() << " frame(s)\n";

  nlohmann::json p = floorParamsToJson(params);
  p["map"] = {{"cell", options.map.cell}, {"gate", options.map.gate_k}, {"min_count", options.map.min_count}};
  report.setParameters(p);
  report.addWarnings(warnings);
  if (tracker) report.addTiming("pose", pose_ms);
  report.addTiming("floor", floor_ms);
  report.addTiming("fuse", fuse_ms);
  report.addTiming("total", floor_ms + pose_ms + fuse_ms);
  auto& res = report.results();
  res["frames"] = rec.frames.size();
  res["cells"] = map.size();
  res["reliable_cells"] = reliable;
  res["gated_observations"] = map.gatedTotal();
  res["samples"] = samples;
  res["valid_samples"] = valid;
  res["per_frame"] = per_frame;
  if (range) res["frame_range"] = range->text();
  report.write(outputs, "--report");
  outputs.commit();
  printReportDetail(report, "map: ");
  return 0;
}

const bool registered = registerCommand(
    "map", "A fused floor map: every frame of a recording's heights in one world-fixed grid", [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<MapArgs>();
      sub.add_option("--rig", a->rig, "rig file (fslab.rig.v1): its poses are where the target area lies")->required();
      sub.add_option("--recording", a->recording, "recording folder")->required();
      addFrameRangeOption(sub, &a->frames);
      sub.add_option("--poses", a->poses, "POSES.csv: the left camera's world_from_camera per frame");
      sub.add_option("--landmarks", a->landmarks, "landmarks: track each frame's pose from them instead");
      sub.add_option("--params", a->params, "floor parameters (fslab.floor.v1)");
      sub.add_option("--cell", a->cell, "the map's cell (m)")->required();
      sub.add_option("--gate", a->gate, "gate observations further than this many combined sigmas from a cell")
          ->capture_default_str();
      sub.add_option("--min-count", a->min_count, "frames a cell needs to be reliable (and in --raster)")
          ->capture_default_str();
      for (const auto& e : mapExports()) {
        CLI::Option* o = sub.add_option(e.cli_flag, a->exports[e.cli_flag], e.cli_help)->check(outputPath());
        if (e.id == "map") o->required();
      }
      sub.add_flag("--z-up", a->z_up, "write --raster in ROS's z-up frame (x = Z, y = X, z = Y)");
      sub.add_option("--report", a->report, "report JSON")->check(outputPath());
      return [a] { return runMap(*a); };
    });

}  // namespace
}  // namespace fslab::cli
