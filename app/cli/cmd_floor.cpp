// fslab-cli floor: floor heights around the foothold (seed 000) for one stereo pair or
// every frame of a recording (stereo, or one camera's mixed frames).
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "app/cli/command.h"
#include "core/io/report.h"
#include "core/floor/floor_output.h"
#include "core/floor/floor_pipeline.h"
#include "core/floor/floor_warnings.h"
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
#include "core/util/output_set.h"

namespace fslab::cli {
namespace {

struct FloorArgs {
  std::string rig, left, right, recording, params, landmarks, observations;
  std::string rig_out, out, grid_out, report, frames_out;
  bool joint = false, independent = false;
  double max_rms_px = PoseOptions().max_rms_px;
  std::string rectified_left, rectified_right, disparity;
};

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct FramePaths {
  std::optional<long> index;  // set for recordings
  std::int64_t t_ns = 0;      // a recording's time (the left camera's for a pair)
  std::filesystem::path left, right;
  std::filesystem::path mixed;  // a mixed recording's frame (then left, right are empty)
};

// A refined pose's fits into the frame's report and stderr (with its warnings); the
// warnings are returned to join the frame's (report `warnings`, --frames-out).
std::vector<Warning> reportPose(const PoseResult& pose, const std::optional<long>& frame,
                                nlohmann::json* frame_report) {
  const std::string prefix = frame ? "frame " + std::to_string(*frame) + ": pose: " : "pose: ";
  std::cerr << poseFitsText(pose, prefix);
  (*frame_report)["pose"] = poseFitsToJson(pose);
  std::vector<Warning> warnings;
  for (const PoseWarning& w : pose.warnings) warnings.push_back({w.code, w.message, frame});
  return warnings;
}

// Runs one frame's pose update; a rejected pose names the frame and shows its fits.
template <typename Update>
auto trackPose(const std::optional<long>& frame, Update update) {
  try {
    return update();
  } catch (const PoseRejected& e) {
    std::cerr << poseFitsText(e.result(), frame ? "frame " + std::to_string(*frame) + ": pose: " : "pose: ");
    if (!frame) throw;
    throw InputError("frame " + std::to_string(*frame) + ": " + e.what());
  }
}

int runFloor(const FloorArgs& a) {
  const bool from_recording = !a.recording.empty();
  if (from_recording && (!a.left.empty() || !a.right.empty()))
    throw InputError("give either --left/--right or --recording, not both");
  if (!from_recording && (a.left.empty() || a.right.empty()))
    throw InputError("give --left and --right (or --recording)");
  if (!a.observations.empty() && a.landmarks.empty())
    throw InputError("--observations needs --landmarks");
  if (from_recording && (!a.rectified_left.empty() || !a.rectified_right.empty() || !a.disparity.empty() ||
                         !a.grid_out.empty()))
    throw InputError("--grid-out/--rectified-left/--rectified-right/--disparity are for a single pair, not --recording");
  // Every output is checked before anything is read, and all are written together at the end.
  std::vector<std::filesystem::path> inputs{a.rig, a.left, a.right, a.params, a.landmarks, a.observations};
  for (const auto& p : recordingInputs(a.recording)) inputs.push_back(p);
  if (!from_recording && !a.frames_out.empty()) throw InputError("--frames-out is for --recording");
  OutputSet outputs({{"--out", a.out}, {"--grid-out", a.grid_out}, {"--frames-out", a.frames_out}, {"--rectified-left", a.rectified_left},
                     {"--rectified-right", a.rectified_right}, {"--disparity", a.disparity},
                     {"--rig-out", a.rig_out}, {"--report", a.report}},
                    inputs);

  Report report("floor");
  Rig rig = readRig(a.rig);
  report.addInput("rig", a.rig);
  checkStereoRig(rig, a.rig);
  FloorParams params;
  if (!a.params.empty()) {
    params = readFloorParams(a.params);
    report.addInput("params", a.params);
  } else {
    // The spec's example: seed 000's target area.
    params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  }
  params.check();

  std::vector<FramePaths> frames;
  bool mixed_swap = false;
  if (from_recording) {
    const Recording rec = readRecording(a.recording);
    report.addInput("recording", std::filesystem::path(a.recording) / "frames.csv");
    if (rec.frames.empty()) throw InputError(a.recording + ": the recording has no frames");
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
  FloorRunOptions run;
  run.dense = !a.disparity.empty();
  run.grid = !a.grid_out.empty() && !from_recording;
  std::string csv = floorCsvHeader(from_recording);
  std::string frames_csv = floorFramesCsvHeader();
  std::vector<Warning> warnings;
  nlohmann::json per_frame = nlohmann::json::array();
  FloorResult result;
  double pose_ms = 0, total_ms = 0;
  size_t valid = 0, samples = 0;
  for (const FramePaths& f : frames) {
    // Checked against the rig here so that a message names the file.
    // A mixed frame is split into its fields once: left_image and right_image are them.
    cv::Mat left_image, right_image;
    const bool fields = !f.mixed.empty();
    if (fields) {
      const cv::Mat mixed = toGrey8(readImage(f.mixed, rig.left()), rig.left(), f.mixed.string());
      checkMixedFrame(mixed, f.mixed.string());
      Fields split = splitMixedFrame(mixed, mixed_swap);
      left_image = std::move(split.left);
      right_image = std::move(split.right);
    } else {
      left_image = toGrey8(readImage(f.left, rig.left()), rig.left(), f.left.string());
      right_image = toGrey8(readImage(f.right, rig.right()), rig.right(), f.right.string());
    }
    nlohmann::json frame_report;
    if (f.index) frame_report["frame"] = *f.index;
    std::optional<double> pose_rms_px;
    std::vector<Warning> pose_warnings;  // printed with the pose's fits
    if (tracker) {
      const auto t0 = std::chrono::steady_clock::now();
      if (observations) {
        const ObservationSet* obs = &observations->cameras;
        if (f.index) {
          const auto it = observations->frames.find(*f.index);
          if (it != observations->frames.end()) obs = &it->second;
          else if (!observations->frames.empty())
            throw InputError(a.observations + ": no observations for frame " + std::to_string(*f.index));
        }
        const PoseResult pose = trackPose(f.index, [&] { return tracker->update(*obs); });
        pose_warnings = reportPose(pose, f.index, &frame_report);
        pose_rms_px = pose.rms_px;
        frame_report["pose_rms_px"] = pose.rms_px;
      } else {
        CameraImages images{{"left", left_image}, {"right", right_image}};
        if (fields) {
          // Markers are looked for in each field shown at the full frame's size (as the
          // app's views show it), whose pixels are the rig's.
          images = {{"left", fieldToFullFrame(left_image, fieldLayout(true, mixed_swap), rig.left().height)},
                    {"right", fieldToFullFrame(right_image, fieldLayout(false, mixed_swap), rig.right().height)}};
        }
        const DetectResult det = trackPose(f.index, [&] { return tracker->update(images); });
        pose_warnings = reportPose(det.pose, f.index, &frame_report);
        pose_rms_px = det.pose.rms_px;
        frame_report["pose_rms_px"] = det.pose.rms_px;
        frame_report["landmarks_detected"] = det.observations.count("left") ? det.observations.at("left").size() : 0;
      }
      rig = tracker->rig();
      pose_ms += msSince(t0);
    }
    try {
      pipeline.configure(rig.left(), rig.right(), params);
    } catch (const InputError& e) {  // the parameters and the rig together: name both
      rethrowWithPrefix(e, (a.params.empty() ? std::string("the default parameters") : a.params) + " with " +
                               a.rig + ": ");
    }
    result = fields ? pipeline.processFields(left_image, right_image, mixed_swap, run)
                    : pipeline.process(left_image, right_image, run);
    appendFloorCsvRows(&csv, result.samples, f.index);
    size_t frame_valid = 0;
    for (const FloorSample& s : result.samples) frame_valid += s.valid;
    valid += frame_valid;
    samples += result.samples.size();
    total_ms += result.timings.total_ms;
    frame_report["valid_fraction"] = result.valid_fraction;
    std::vector<Warning> frame_warnings = floorWarnings(result, params, pose_rms_px, f.index);
    for (const Warning& w : frame_warnings) std::cerr << warningLine(w) << "\n";
    frame_warnings.insert(frame_warnings.begin(), pose_warnings.begin(), pose_warnings.end());
    warnings.insert(warnings.end(), frame_warnings.begin(), frame_warnings.end());
    if (from_recording) {
      appendFloorFramesCsvRow(&frames_csv, *f.index, f.t_ns, result.valid_fraction, pose_rms_px, frame_warnings);
      per_frame.push_back(frame_report);
      std::cerr << "frame " << *f.index << ": " << frame_valid << "/" << result.samples.size() << " matched\n";
    } else {
      for (auto& [k, v] : frame_report.items()) report.results()[k] = v;
    }
  }
  const FloorRectification& rect = *result.rect;

  // Everything is computed: now stage each output (renamed together by commit below).
  using Tmp = const std::filesystem::path&;
  outputs.write("--out", csv);
  if (result.grid) outputs.write("--grid-out", heightGridCsv(*result.grid));
  outputs.write("--rectified-left", [&](Tmp tmp) { writePngAtomic(tmp, result.rect_left); });
  outputs.write("--rectified-right", [&](Tmp tmp) { writePngAtomic(tmp, result.rect_right); });
  outputs.write("--disparity",
                [&](Tmp tmp) { writePngAtomic(tmp, disparityImage(result.disparity, params.searchRangePx())); });
  outputs.write("--rig-out", [&](Tmp tmp) { writeRig(tmp, rig); });
  outputs.write("--frames-out", frames_csv);

  const double valid_fraction = samples ? double(valid) / samples : 0.0;
  std::cerr << "floor: psize " << rect.psize() * 1000.0 << " mm, rectified " << rect.width() << "x"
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
  auto& r = report.results();
  r["psize"] = rect.psize();
  r["rectified_size"] = {rect.width(), rect.height()};
  r["search_range_px"] = params.searchRangePx();
  r["valid_fraction"] = valid_fraction;
  r["samples"] = samples;
  r["valid_samples"] = valid;
  r["frames"] = frames.size();
  if (from_recording) r["per_frame"] = per_frame;
  report.write(outputs, "--report");
  outputs.commit();
  return 0;
}

const bool registered = registerCommand(
    "floor", "Floor heights in the target area from a fisheye stereo pair (seed 000)",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<FloorArgs>();
      sub.add_option("--rig", a->rig, "rig file (fslab.rig.v1)")->required();
      sub.add_option("--left", a->left, "left fisheye image");
      sub.add_option("--right", a->right, "right fisheye image");
      sub.add_option("--recording", a->recording, "recording folder instead of --left/--right");
      sub.add_option("--params", a->params, "floor parameters (fslab.floor.v1)");
      sub.add_option("--landmarks", a->landmarks, "landmarks: refine the rig's poses first");
      sub.add_option("--observations", a->observations, "landmark observations (else detected)");
      auto* joint = sub.add_flag("--joint", a->joint, "keep the rig's left-right relation fixed while refining (the default)");
      sub.add_flag("--independent", a->independent, "refine each camera's pose on its own")->excludes(joint);
      sub.add_option("--max-rms-px", a->max_rms_px, "reject a pose whose rms over a camera's observations exceeds this (px)")
          ->capture_default_str();
      sub.add_option("--rig-out", a->rig_out, "write the rig with the poses used")->check(outputPath());
      sub.add_option("--out", a->out, "heights CSV")->check(outputPath())->required();
      sub.add_option("--grid-out", a->grid_out, "world-grid height map CSV")->check(outputPath());
      sub.add_option("--report", a->report, "report JSON")->check(outputPath());
      sub.add_option("--frames-out", a->frames_out, "per-frame CSV of a recording (matched, pose rms, warnings)")
          ->check(outputPath());
      sub.add_option("--rectified-left", a->rectified_left, "left rectified image PNG")->check(outputPath());
      sub.add_option("--rectified-right", a->rectified_right, "right rectified image PNG")->check(outputPath());
      sub.add_option("--disparity", a->disparity, "disparity image PNG (seed 000 Fig. 8(c))")->check(outputPath());
      return [a] { return runFloor(*a); };
    });

}  // namespace
}  // namespace fslab::cli
