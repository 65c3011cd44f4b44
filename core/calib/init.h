// Starting values for calibration, valid for any field of view (also past 180 degrees):
// a board pose from back-projected rays, and an equidistant camera found by a search over
// focal lengths.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/calib/bundle.h"

namespace fslab {

// cam_from_board of a planar board (z = 0) from unit rays towards its corners: the
// homography H with ray ~ H (X, Y, 1), from the direct linear transform on
// ray x (H p) = 0 (so rays at any angle, also behind the image plane, count), scaled so
// that its first two columns are unit and the board lies in front of the rays, then the
// nearest rotation. nullopt for fewer than 4 points or a degenerate configuration.
std::optional<PoseVec> poseFromRays(const std::vector<Eigen::Vector3d>& board_points,
                                    const std::vector<Eigen::Vector3d>& rays);

struct EquidistantStart {
  std::vector<double> intrinsics;  // [f, f, cx, cy]
  std::vector<PoseVec> poses;      // per observation
  double median_view_rms_px = 0.0;
};

// Tries focal lengths f = max(w, h) / pi * 2^(k/4), k = -8..12, with the principal point
// at `centre`, keeps the one whose homography poses reproject best (median over views),
// then refines the poses of that f. Throws InputError if no focal length gives a pose.
EquidistantStart initEquidistant(const std::vector<const BoardObservation*>& obs,
                                 const Eigen::Vector2i& image_size, const Eigen::Vector2d& centre);

// The board normal of cam_from_board in the camera frame.
Eigen::Vector3d boardNormal(const PoseVec& cam_from_board);

}  // namespace fslab
