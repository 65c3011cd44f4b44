// Parameters of the 3D measurement of objects (Yamaguchi's chapter) — fslab.objects.v1 (JSON,
// documented key by key in docs/objects.md).
//
// Every key except `format` may be left out; the defaults below are tuned for the road
// scene of Yamaguchi's chapter, section 5.1 (170-degree equidistant pair, 0.5 m baseline, 4 m up,
// 960 x 960 px) and scale with the lens: the rectified pixel is the left lens's angular
// pixel at its centre times 1 / rect_scale.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/io/floor_params.h"  // MatchCost, matchCostName, matchCostFromName

namespace fslab {

// When a frame's result is out of the ordinary and gets a warning (objects_warnings.h,
// docs/quality.md): the `warnings` object of the file; every key may be left out.
struct ObjectsWarningLimits {
  double min_matched_fraction = 0.1;   // of the left correction image's seen pixels (0 % always warns)
  double min_background_filled = 0.3;  // of the background grid's cells measured directly
};

struct ObjectsParams {
  // --- correction image (Yamaguchi's chapter, section 3.1): latitude-longitude about the baseline
  double rect_scale = 1.0;      // rectified px per lens px at the left lens's centre
  double rect_fov_deg = 0.0;    // full angular extent of rows and columns; 0 = the lenses'
                                // field of view (columns capped at +-89 degrees)
  // --- template matching along rectified rows (section 3.2)
  int patch_size = 9;           // px, odd
  int max_disparity = 112;      // px; disparities searched are 0..max_disparity
  MatchCost cost = MatchCost::kZncc;  // zero-mean: a shadow's brightness change cancels
  double corr_thresh = 0.6;     // zncc: least correlation; ssd/zssd: max mean sq. difference
  bool subpixel = true;         // parabola through the costs around the best disparity
  double lr_tolerance = 1.0;    // px, left-right consistency
  int sample = 2;               // px step of the rectified pixels triangulated into points
                                // (object regions: every matched pixel)
  double min_range = 1.0;       // m, points nearer to an optical centre are dropped: along
                                // the baseline (the rectification's poles) any stray match
                                // triangulates next to the rig
  // --- background structure and extraction (section 4.2)
  double background_cell = 0.2;  // m, ground-grid cell of the background height map
  double min_height = 0.25;      // m, a point is an object point this far above background
  double max_height = 3.0;       // m, ... and at most this far (nothing is measured above:
                                 // near the rig only stray matches along the baseline)
  double max_range = 12.0;       // m, horizontal distance from the rig's centre measured
  // --- clustering (section 4.1)
  double support_radius = 0.06;   // m, a point needs min_support others this near ...
  int min_support = 4;            // ... or it is a stray match (dropped before clustering)
  double cluster_distance = 0.1;  // m, points closer than this join one cluster
  int min_points = 300;           // clusters with fewer points are dropped (small lumps)
  // --- models (section 4.2, Fig. 7)
  double footprint_cell = 0.02;     // m, ground-grid cell of the footprint
  int footprint_min_points = 2;     // points a footprint cell needs to count as occupied
  double footprint_close = 0.2;     // m, gaps narrower than twice this are closed
  double height_percentile = 98.0;  // the top: this percentile of the points' heights ...
  double top_band = 0.1;            // m, ... and the median of the points this far below it
  ObjectsWarningLimits warnings;
  nlohmann::json extra;             // the top-level `extra` object; null when absent

  // Throws InputError naming the key: "patch_size: must be odd and >= 3, got 8".
  void check() const;
};

// The document (with "format": "fslab.objects.v1"); unknown keys, wrong types and
// values out of range are errors naming the key.
ObjectsParams objectsParamsFromJson(const nlohmann::json& j);
nlohmann::json objectsParamsToJson(const ObjectsParams& params);  // every key
ObjectsParams readObjectsParams(const std::filesystem::path& path);
void writeObjectsParams(const std::filesystem::path& path, const ObjectsParams& params);

}  // namespace fslab
