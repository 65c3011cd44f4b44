// What a pose solve is worth (docs/quality.md, "Pose"): each camera's fit over its
// observations, the check that rejects a fit the observations do not bear out, and how
// far the solve moves the rig's left-right relation. Used by refineRigPose
// (pose_estimator.cpp); the types are pose_estimator.h's.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/camera/pose.h"
#include "core/io/rig.h"
#include "core/pose/pose_estimator.h"

namespace fslab {

// Counts and rms of `camera`'s residuals (sigmas left at 0).
CameraFit cameraFit(const std::string& camera, const std::vector<LandmarkResidual>& residuals);

// The image noise a camera's inlier residuals show (px): the a-posteriori sigma of a
// 6-parameter fit, sqrt(sum r^2 / (2 n - 6)); 0 with fewer than 4 inliers.
double residualNoisePx(const std::vector<LandmarkResidual>& residuals, const std::string& camera);

// One camera solved on its own, with its pose's 1-sigma (largest axis) at the noise
// its residuals show.
struct SoloPose {
  Pose world_from_cam;
  double position_sigma_m = 0.0, orientation_sigma_deg = 0.0;
};

// For every camera but `reference` that has a pose in `calibrated` and a solo solve:
// how far the solo solves put it from the calibrated relation. `applied`: the result
// holds the solo poses (independent mode).
std::vector<RelationChange> relationChanges(const Rig& calibrated, int reference,
                                            const std::vector<std::optional<SoloPose>>& solo,
                                            bool applied);

// relation_changed (applied changes beyond the tolerance) and relation_disagrees (kept
// relations the landmarks would move beyond the tolerance and 3 sigma).
std::vector<PoseWarning> relationWarnings(const std::vector<RelationChange>& changes,
                                          const PoseOptions& options);

// The camera keeps fewer than options.min_landmarks inliers or its rms over all its
// observations exceeds options.max_rms_px.
bool fitRejected(const CameraFit& fit, const PoseOptions& options);
// The change is one relationWarnings() warns about.
bool relationWarns(const RelationChange& change, const PoseOptions& options);

// Throws PoseRejected (holding `result`) when a camera keeps fewer than
// options.min_landmarks inliers or its rms over all observations exceeds
// options.max_rms_px; the message names every camera, and what to do for the mode.
void checkFits(const PoseResult& result, const PoseOptions& options);

}  // namespace fslab
