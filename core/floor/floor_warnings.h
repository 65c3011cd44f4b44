// Warnings on one floor frame (docs/quality.md, "Floor heights and objects"): a result
// out of the ordinary is said on stderr, in the report's `warnings` and in the app, and
// the run still exits 0. The limits are the floor parameters' `warnings` object.
//   low_match       fewer than min_valid_fraction of the samples matched (0 % always
//                   warns: no heights at all)
//   high_pose_rms   the refined pose's rms over its landmarks is above max_pose_rms_px
//   at_search_range more than max_at_range_fraction of the matches sit at the ends of the
//                   disparity search: heights beyond +-max_height were cut off there
#pragma once

#include <optional>
#include <vector>

#include "core/floor/floor_pipeline.h"
#include "core/io/floor_params.h"
#include "core/io/report.h"

namespace fslab {

// Valid samples whose disparity is at +-search range (the search's ends).
size_t matchesAtSearchRange(const std::vector<FloorSample>& samples, int search_range);

// The warnings of one frame: `pose_rms_px` when the pose was refined, `frame` for a
// recording's frame.
std::vector<Warning> floorWarnings(const FloorResult& result, const FloorParams& params,
                                   std::optional<double> pose_rms_px, std::optional<long> frame);

}  // namespace fslab
