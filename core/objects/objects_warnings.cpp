#include "core/objects/objects_warnings.h"

#include <cstdio>
#include <string>

namespace fslab {

std::vector<Warning> objectsWarnings(const ObjectsResult& result, const ObjectsParams& params,
                                     std::optional<long> frame) {
  std::vector<Warning> out;
  const double matched = result.measurement.matched_fraction;
  if (matched == 0 || matched < params.warnings.min_matched_fraction) {
    out.push_back({"low_match",
                   percentText(matched) + " of the seen pixels matched (below " +
                       percentText(params.warnings.min_matched_fraction) +
                       "): check the exposure of both cameras, the rig and corr_thresh",
                   frame});
  }
  if (result.measurement.cloud.size() == 0) {
    out.push_back({"no_points", "no 3D points: nothing was measured in this frame", frame});
  }
  if (result.objects.empty() && result.candidate_points >= static_cast<std::size_t>(params.min_points)) {
    out.push_back({"points_without_objects",
                   std::to_string(result.candidate_points) +
                       " points stand above the background but no object was kept: they form clusters of "
                       "fewer than min_points (" + std::to_string(params.min_points) +
                       "); check the background frames or lower min_points",
                   frame});
  }
  return out;
}

std::vector<Warning> backgroundWarnings(const BackgroundSurface& background, const ObjectsParams& params) {
  if (background.filledFraction() >= params.warnings.min_background_filled) return {};
  return {{"sparse_background",
           "only " + percentText(background.filledFraction()) + " of the background grid's cells were measured (below " +
               percentText(params.warnings.min_background_filled) +
               "): heights above the background are interpolated over large gaps; add background frames",
           std::nullopt}};
}

}  // namespace fslab
