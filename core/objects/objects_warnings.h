// Warnings on one objects frame (docs/quality.md, "Floor heights and objects"): a result
// out of the ordinary is said on stderr, in the report's `warnings` and in the app, and
// the run still exits 0. The limits are the objects parameters' `warnings` object.
//   low_match              fewer than min_matched_fraction of the left correction
//                          image's seen pixels matched (0 % always warns)
//   no_points              the frame gave no 3D points at all
//   points_without_objects at least min_points points (strays dropped) stand above the
//                          background but no object was kept: clusters under min_points
//   sparse_background      (not per frame) fewer than min_background_filled of the
//                          background grid's cells were measured: heights above it are
//                          interpolated over large gaps
#pragma once

#include <optional>
#include <vector>

#include "core/io/report.h"
#include "core/objects/objects_pipeline.h"

namespace fslab {

std::vector<Warning> objectsWarnings(const ObjectsResult& result, const ObjectsParams& params,
                                     std::optional<long> frame);
// The background's warning, if any.
std::vector<Warning> backgroundWarnings(const BackgroundSurface& background, const ObjectsParams& params);

}  // namespace fslab
