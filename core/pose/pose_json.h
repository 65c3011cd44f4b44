// JSON views of the pose options and results, for --report files and the GUI's session
// (the same keys everywhere). Poses are written as in rig files:
//   {"position": [x, y, z], "orientation": [w, x, y, z]}.
#pragma once

#include <nlohmann/json.hpp>

#include "core/camera/pose.h"
#include "core/pose/detect_and_refine.h"
#include "core/pose/pose_estimator.h"

namespace fslab {

nlohmann::json poseToJson(const Pose& pose);
nlohmann::json poseOptionsToJson(const PoseOptions& options);
nlohmann::json detectOptionsToJson(const DetectOptions& options);
// rms_px, iterations, converged, per-camera fits and per-landmark residuals
// (camera, landmark, observed, predicted, residual, norm_px, projects, outlier).
nlohmann::json poseResultToJson(const PoseResult& result);

}  // namespace fslab
