// fslab-cli objects: 3D measurement of the objects above the background (Yamaguchi, "Three
// Dimensional Measurement Using Fisheye Stereo Vision") for one stereo pair, one mixed
// frame or every frame of a recording: the arguments are parsed, the frames run
// core/tasks/objects_frame.h, and the files are written through the exports table.
#include <iostream>
#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/io/report.h"
#include "core/io/image_io.h"
#include "core/io/json_reader.h"
#include "core/io/recording.h"
#include "core/io/rig.h"
#include "core/objects/objects_output.h"
#include "core/objects/objects_pipeline.h"
#include "core/tasks/exports.h"
#include "core/tasks/objects_frame.h"
#include "core/util/error.h"
#include "core/util/output_set.h"

namespace fslab::cli {
namespace {

struct ObjectsArgs {
  std::string rig, left, right, mixed, recording, params, report, frames_out, frames;
  std::map<std::string, std::string> exports;  // objectsExports()' CLI flag -> path
  std::vector<std::string> background_left, background_right, background_mixed;
  bool swap_fields = false;
};

// Images are checked against the rig's image sizes before they are decoded.
FrameImages readPair(const Rig& rig, const std::string& left, const std::string& right, Report* report,
                     const std::string& role) {
  FrameImages f = FrameImages::pair(readImage(left, rig.left()), readImage(right, rig.right()), left + " / " + right);
  report->addInput(role + "_left", left);
  report->addInput(role + "_right", right);
  return f;
}

FrameImages readMixed(const Rig& rig, const std::string& path, Report* report, const std::string& role) {
  FrameImages f = FrameImages::mixedFrame(readImage(path, rig.left()), path);
  report->addInput(role + "_mixed", path);
  return f;
}

void addTimings(Report* report, const ObjectsTimings& t, const std::string& prefix) {
  report->addTiming(prefix + "maps", t.maps_ms);
  report->addTiming(prefix + "rectify", t.rectify_ms);
  report->addTiming(prefix + "match", t.match_ms);
  report->addTiming(prefix + "triangulate", t.triangulate_ms);
  report->addTiming(prefix + "extract", t.extract_ms);
  report->addTiming(prefix + "total", t.total_ms);
}

nlohmann::json objectsJson(const std::vector<ObjectModel>& objects) {
  nlohmann::json a = nlohmann::json::array();
  for (const ObjectModel& o : objects) {
    a.push_back({{"id", o.id}, {"X", o.x}, {"Z", o.z}, {"angle_deg", o.angle_deg}, {"major", o.major},
                 {"minor", o.minor}, {"height", o.height}, {"points", o.points}, {"area", o.area}, {"volume", o.volume}});
  }
  return a;
}

int runObjects(const ObjectsArgs& a) {
  const bool pair = !a.left.empty() || !a.right.empty();
  if (int(pair) + int(!a.mixed.empty()) + int(!a.recording.empty()) != 1) {
    throw InputError("give exactly one of --left/--right, --mixed or --recording");
  }
  if (a.left.empty() != a.right.empty()) throw InputError("--left and --right go together");
  if (!a.frames_out.empty() && a.recording.empty()) throw InputError("--frames-out is for --recording");
  const std::optional<FrameRange> range = frameRangeOption(a.frames, a.recording);
  if (a.background_left.size() != a.background_right.size()) {
    throw InputError("--background-left and --background-right must be given the same number of times (" +
                     std::to_string(a.background_left.size()) + " vs " + std::to_string(a.background_right.size()) + ")");
  }
  if (a.background_left.empty() && a.background_mixed.empty()) {
    throw InputError("no background: give --background-left/--background-right or --background-mixed "
                     "(one or more frames of the empty scene)");
  }

  // Every output is checked before anything is read, and all are written together at the end.
  std::vector<std::filesystem::path> inputs{a.rig, a.left, a.right, a.mixed, a.params};
  for (const auto* list : {&a.background_left, &a.background_right, &a.background_mixed})
    inputs.insert(inputs.end(), list->begin(), list->end());
  for (const auto& p : recordingInputs(a.recording)) inputs.push_back(p);
  std::vector<OutputSet::Output> declared;
  for (const auto& e : objectsExports())
    for (OutputSet::Output& o : e.outputs(a.exports.at(e.cli_flag))) declared.push_back(std::move(o));
  declared.push_back({"--frames-out", a.frames_out});
  declared.push_back({"--report", a.report});
  OutputSet outputs(declared, inputs);

  Report report("objects");
  const Rig rig = readRig(a.rig);
  report.addInput("rig", a.rig);
  ObjectsParams params;
  if (!a.params.empty()) {
    params = readObjectsParams(a.params);
    report.addInput("params", a.params);
  }
  params.check();
  // A recording is read first: a mixed one says whether it was recorded with swapped fields.
  std::optional<Recording> rec;
  if (!a.recording.empty()) rec = readRecording(a.recording);
  const bool swap_fields = a.swap_fields || (rec && rec->mixed && recordingSwapFields(*rec));
  checkStereoRig(rig, a.rig);
  // The parameters and the rig together: a message names both.
  ObjectsFrameTask task(rig, params, swap_fields,
                        (a.params.empty() ? std::string("the default parameters") : a.params) + " with " + a.rig + ": ");

  std::vector<FrameImages> background;
  for (std::size_t i = 0; i < a.background_left.size(); ++i) {
    background.push_back(readPair(rig, a.background_left[i], a.background_right[i], &report,
                                  "background[" + std::to_string(i) + "]"));
  }
  for (std::size_t i = 0; i < a.background_mixed.size(); ++i) {
    background.push_back(readMixed(rig, a.background_mixed[i], &report,
                                   "background[" + std::to_string(a.background_left.size() + i) + "]"));
  }
  task.setBackground(background);
  background.clear();
  // What the recording lost or where its clock stepped, then the background's.
  std::vector<Warning> warnings = rec ? recordingWarnings(*rec) : std::vector<Warning>{};
  const std::vector<Warning> background_warnings = task.backgroundWarnings();
  warnings.insert(warnings.end(), background_warnings.begin(), background_warnings.end());
  for (const Warning& w : warnings) std::cerr << warningLine(w) << "\n";
  // Each frame's warnings: on stderr at once, kept for the report.
  auto frameWarnings = [&](const ObjectsFrameResult& r) {
    for (const Warning& w : r.warnings) std::cerr << warningLine(w) << "\n";
    warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
    return r.warnings;
  };

  // Every frame is computed before anything is written.
  std::string csv, frames_csv = objectsFramesCsvHeader();
  nlohmann::json per_frame = nlohmann::json::array();
  std::unique_ptr<ObjectsFrameResult> last;
  std::size_t frames = 0;
  if (rec) {
    report.addInput("recording_frames", recordingInputs(rec->dir.string()).front());  // frames.csv, or cam0/data.csv
    if (rec->frames.empty()) throw InputError(a.recording + ": the recording holds no frames");
    if (range) selectFrames(&*rec, *range, "--frames");
    csv = objectsCsvHeader(true);
    for (const RecordingFrame& rf : rec->frames) {
      const FrameImages f = rec->mixed ? FrameImages::mixedFrame(readImage(rf.mixed, rig.left()), rf.mixed.string())
                                      : FrameImages::pair(readImage(rf.left, rig.left()), readImage(rf.right, rig.right()),
                                                          rf.left.string() + " / " + rf.right.string());
      ObjectsFrameResult fr = task.run(f, rf.index);
      const ObjectsResult& r = fr.result;
      appendObjectsCsvRows(&csv, r.objects, rf.index);
      appendObjectsFramesCsvRow(&frames_csv, rf.index, rec->mixed ? rf.t_ns : rf.t_left_ns, r, frameWarnings(fr));
      per_frame.push_back({{"frame", rf.index}, {"objects", r.objects.size()},
                           {"points", r.measurement.cloud.size()},
                           {"matched_fraction", r.measurement.matched_fraction}, {"total_ms", r.timings.total_ms}});
      info() << "objects: frame " << rf.index << ": " << r.objects.size() << " objects, "
                << r.timings.total_ms << " ms\n";
      last = std::make_unique<ObjectsFrameResult>(std::move(fr));
      ++frames;
    }
  } else {
    const FrameImages f = !a.mixed.empty() ? readMixed(rig, a.mixed, &report, "frame")
                                           : readPair(rig, a.left, a.right, &report, "frame");
    last = std::make_unique<ObjectsFrameResult>(task.run(f, std::nullopt));
    frameWarnings(*last);
    csv = objectsCsv(last->result.objects);
    frames = 1;
  }

  const ObjectsExportSource source{last->result, csv};
  for (const auto& e : objectsExports()) e.stage(outputs, source);
  outputs.write("--frames-out", frames_csv);

  const ObjectsResult& r = last->result;
  info() << "objects: " << r.objects.size() << " objects";
  for (const ObjectModel& o : r.objects) {
    info() << "\n  " << o.id << ": X " << o.x << " Z " << o.z << ", " << o.major << " x " << o.minor
              << " m at " << o.angle_deg << " deg, height " << o.height << " m, volume " << o.volume << " m3, "
              << o.points << " points";
  }
  info() << "\n  rectified " << last->rectified_width << "x" << last->rectified_height << " px, " << r.measurement.cloud.size() << " points, " << r.timings.total_ms << " ms\n";

  report.setParameters(objectsParamsToJson(params));
  report.setPoses(rig);
  report.addWarnings(warnings);
  addTimings(&report, r.timings, frames > 1 ? "last_frame_" : "");
  auto& res = report.results();
  res["rectified_size"] = {last->rectified_width, last->rectified_height};
  res["rect_step_deg"] = last->rect_step_deg;
  res["background_filled_fraction"] = last->background_filled_fraction;
  res["frames"] = frames;
  res["points"] = r.measurement.cloud.size();
  res["matched_fraction"] = r.measurement.matched_fraction;
  res["objects"] = objectsJson(r.objects);
  if (!per_frame.empty()) res["per_frame"] = per_frame;
  if (range) res["frame_range"] = range->text();
  report.write(outputs, "--report");
  outputs.commit();
  printReportDetail(report, "objects: ");
  return 0;
}

const bool registered = registerCommand(
    "objects", "Objects above the background from a fisheye stereo pair or mixed frame (Yamaguchi's chapter)",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<ObjectsArgs>();
      sub.add_option("--rig", a->rig, "rig file (fslab.rig.v1)")->required();
      sub.add_option("--left", a->left, "left fisheye image");
      sub.add_option("--right", a->right, "right fisheye image");
      sub.add_option("--mixed", a->mixed, "mixed frame: left camera in even rows, right in odd rows");
      sub.add_option("--recording", a->recording, "recording folder: objects per frame");
      addFrameRangeOption(sub, &a->frames);
      sub.add_option("--background-left", a->background_left, "empty-scene left image (repeatable)");
      sub.add_option("--background-right", a->background_right, "empty-scene right image (repeatable)");
      sub.add_option("--background-mixed", a->background_mixed, "empty-scene mixed frame (repeatable)");
      sub.add_flag("--swap-fields", a->swap_fields, "mixed frames: left camera in the odd rows");
      sub.add_option("--params", a->params, "objects parameters (fslab.objects.v1)");
      // The frame's files, from the exports table (core/tasks/exports.h); --out is required.
      for (const auto& e : objectsExports()) {
        CLI::Option* o = sub.add_option(e.cli_flag, a->exports[e.cli_flag], e.cli_help)->check(outputPath());
        if (e.id == "objects") o->required();
      }
      sub.add_option("--report", a->report, "report JSON")->check(outputPath());
      sub.add_option("--frames-out", a->frames_out, "per-frame CSV of a recording (matched, points, objects, warnings)")
          ->check(outputPath());
      return [a] { return runObjects(*a); };
    });

}  // namespace
}  // namespace fslab::cli
