// JSON and text views of the pose options and results, for --report files, stderr and
// the GUI's session (the same keys everywhere; docs/formats.md). Poses are written as in rig files:
//   {"position": [x, y, z], "orientation": [w, x, y, z]}.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/camera/pose.h"
#include "core/pose/detect_and_refine.h"
#include "core/pose/pose_estimator.h"

namespace fslab {

nlohmann::json poseToJson(const Pose& pose);
nlohmann::json poseOptionsToJson(const PoseOptions& options);
nlohmann::json detectOptionsToJson(const DetectOptions& options);
// joint, rms_px, rms_all_px, converged, per-camera fits (camera, observations, inliers,
// outside_view, rms_px, rms_all_px, sigmas, from_initial_pose) and relation_changes.
nlohmann::json poseFitsToJson(const PoseResult& result);
// poseFitsToJson plus iterations and per-landmark residuals (camera, landmark,
// observed, predicted, residual, norm_px, projects, outlier).
nlohmann::json poseResultToJson(const PoseResult& result);
// [{"code": ..., "message": ...}], as a report's `warnings` array holds them.
nlohmann::json poseWarningsToJson(const std::vector<PoseWarning>& warnings);
// One line per camera fit, relation change and warning, each starting with `prefix`.
std::string poseFitsText(const PoseResult& result, const std::string& prefix);
// Its warnings alone ("<prefix>warning CODE: message" lines), the last part of poseFitsText.
std::string poseWarningsText(const PoseResult& result, const std::string& prefix);

}  // namespace fslab
