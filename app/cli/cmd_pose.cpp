// fslab-cli pose: refine the rig's poses from known landmarks (the floor-plane
// rectification paper, section II), from given observations or by detecting the
// landmarks' markers in a stereo pair near their predicted pixels. A fit the
// observations do not bear out exits 2 (PoseRejected), after its per-camera numbers.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/io/report.h"
#include "core/io/image_io.h"
#include "core/io/landmarks.h"
#include "core/io/rig.h"
#include "core/pose/detect_and_refine.h"
#include "core/pose/pose_json.h"
#include "core/util/error.h"
#include "core/util/output_set.h"
#include "core/util/timing.h"

namespace fslab::cli {
namespace {

struct PoseArgs {
  std::string rig, landmarks, observations, left, right, out, report;
  bool joint = false, independent = false;
  double max_rms_px = PoseOptions().max_rms_px;
};

nlohmann::json posesOf(const Rig& rig) {
  nlohmann::json poses = nlohmann::json::object();
  for (const RigCamera& cam : rig.cameras)
    if (cam.pose) poses[cam.name] = poseToJson(*cam.pose);
  return poses;
}

void printSummary(const PoseResult& r) {
  info() << std::fixed;
  for (const RigCamera& cam : r.rig.cameras) {
    info() << "pose: " << cam.name << " position " << std::setprecision(4) << cam.pose->position.transpose()
              << " m\n";
  }
  for (const LandmarkResidual& res : r.residuals) {
    if (!res.outlier) continue;
    info() << "pose: outlier " << res.camera << " " << res.landmark_id;
    if (res.projects) {
      info() << " (" << std::setprecision(1) << res.norm_px << " px)\n";
    } else {
      info() << " (outside the view)\n";
    }
  }
  std::cerr << poseText(r, "pose: ");
}

int runPose(const PoseArgs& a) {
  const bool have_images = !a.left.empty() || !a.right.empty();
  if (a.observations.empty() == !have_images) {
    throw InputError("give either --observations or --left and --right");
  }
  if (have_images && (a.left.empty() || a.right.empty())) {
    throw InputError("--left and --right go together");
  }
  // Every output is checked before anything is read, and all are written together at the end.
  OutputSet outputs({{"--out", a.out}, {"--report", a.report}}, {a.rig, a.landmarks, a.observations, a.left, a.right});
  const auto t_start = std::chrono::steady_clock::now();
  Report report("pose");

  auto t0 = std::chrono::steady_clock::now();
  const Rig rig = readRig(a.rig);
  report.addInput("rig", a.rig);
  const Landmarks landmarks = readLandmarks(a.landmarks);
  report.addInput("landmarks", a.landmarks);
  DetectOptions options;
  options.pose.joint = !a.independent;
  options.pose.max_rms_px = a.max_rms_px;
  options.check();

  PoseResult result;
  nlohmann::json detection;
  if (!have_images) {
    const Observations obs = readObservations(a.observations);
    report.addInput("observations", a.observations);
    if (obs.cameras.empty() && !obs.frames.empty()) {
      throw InputError(a.observations + ": holds the frames of a recording; pose takes the " +
                       "observations of one image pair (\"cameras\")");
    }
    report.addTiming("read", msSince(t0));
    t0 = std::chrono::steady_clock::now();
    try {
      result = refineRigPose(rig, landmarks, obs.cameras, options.pose);
    } catch (const PoseRejected& e) {
      printSummary(e.result());
      throw;
    }
    report.addTiming("refine", msSince(t0));
    report.setParameters(poseOptionsToJson(options.pose));
  } else {
    checkStereoRig(rig, a.rig);  // marker detection here is for a stereo pair
    CameraImages images;
    images["left"] = readGreyImage(a.left);
    images["right"] = readGreyImage(a.right);
    report.addInput("left", a.left);
    report.addInput("right", a.right);
    report.addTiming("read", msSince(t0));
    t0 = std::chrono::steady_clock::now();
    DetectResult detected;
    try {
      detected = detectAndRefine(rig, landmarks, images, options);
    } catch (const PoseRejected& e) {
      printSummary(e.result());
      throw;
    }
    report.addTiming("detect_and_refine", msSince(t0));
    result = detected.pose;
    report.setParameters(detectOptionsToJson(options));
    Observations found;
    found.cameras = detected.observations;
    detection = {{"loop_iterations", detected.loop_iterations},
                 {"converged", detected.converged},
                 {"observations", observationsToJson(found)}};
    info() << "pose: " << detected.loop_iterations << " detection rounds"
              << (detected.converged ? "" : " (not converged)") << "\n";
  }

  // Everything is computed: now write.
  t0 = std::chrono::steady_clock::now();
  outputs.write("--out", [&](const std::filesystem::path& tmp) { writeRig(tmp, result.rig); });
  report.setPoses(result.rig);
  report.results() = poseResultToJson(result);
  report.results()["start_poses"] = posesOf(rig);
  report.doc()["warnings"] = poseWarningsToJson(result.warnings);
  if (!detection.is_null()) report.results()["detection"] = detection;
  report.addTiming("write", msSince(t0));
  report.addTiming("total", msSince(t_start));
  report.write(outputs, "--report");
  outputs.commit();
  printSummary(result);
  info() << "pose: " << (options.pose.joint ? "joint" : "independent") << ", rms " << std::setprecision(3)
            << result.rms_px << " px over inliers, " << result.rms_all_px << " px over all"
            << (result.converged ? "" : " (solver did not converge)") << "\n";
  printReportDetail(report, "pose: ");
  return 0;
}

const bool registered = registerCommand(
    "pose", "Refine the rig's poses from known landmarks (floor-plane rectification paper, section II)",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<PoseArgs>();
      sub.add_option("--rig", a->rig, "rig file (fslab.rig.v1); its poses are the start")->required();
      sub.add_option("--landmarks", a->landmarks, "landmarks (fslab.landmarks.v1)")->required();
      sub.add_option("--observations", a->observations, "observations (fslab.observations.v1)");
      sub.add_option("--left", a->left, "left fisheye image: detect the markers");
      sub.add_option("--right", a->right, "right fisheye image");
      auto* joint = sub.add_flag("--joint", a->joint, "keep the rig's left-right relation fixed (the default)");
      sub.add_flag("--independent", a->independent, "solve each camera's pose on its own")->excludes(joint);
      sub.add_option("--max-rms-px", a->max_rms_px,
                     "reject the solve when a camera's rms over all its observations exceeds this (px)")
          ->capture_default_str();
      sub.add_option("--out", a->out, "rig file with the refined poses")->check(outputPath())->required();
      sub.add_option("--report", a->report, "report JSON")->check(outputPath());
      return [a] { return runPose(*a); };
    });

}  // namespace
}  // namespace fslab::cli
