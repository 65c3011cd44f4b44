// The calibration report's "parameters" and "results" (spec, "Command line", calibrate:
// rms as OpenCV reports it, per-camera fits, stereo R and T, per-view errors, dropped
// views, detection). Shared by `fslab-cli calibrate` and the app's calibration page, so
// both write the same document for the same input.
#pragma once

#include <nlohmann/json.hpp>

#include "core/calib/board.h"
#include "core/calib/calibrate.h"
#include "core/calib/views.h"
#include "core/io/rig.h"

namespace fslab {

// The options after defaults; the board when the views came from images.
nlohmann::json calibParametersJson(const CalibOptions& options, const BoardSpec* board);

// What the calibration found. `rig` is result.toRig(); `detection` is given when the
// views came from images (nullptr for point files).
nlohmann::json calibResultsJson(const CalibData& data, const CalibResult& result, const Rig& rig,
                                const DetectionReport* detection);

}  // namespace fslab
