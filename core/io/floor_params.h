// Floor-height parameters — fslab.floor.v1 (spec, "Floor-height parameters").
//
// World frame: +Y up, base plane Y = 0. The target area is a rectangle on Y = 0 centred
// at `center` (its Y is 0); its length axis is (sin θf, 0, cos θf), θf = direction_deg
// (0: along +Z), its width is across it.
//
// Every key except `format` and `target_area` may be left out; the defaults below are
// the spec's. Inside `target_area`, `direction_deg` may be left out (default 0, as the
// spec's example); `center`, `width` and `length` are required.
// corr_thresh: for ssd/zssd the mean squared difference per patch pixel of 8-bit grey
// values (default 50); for zncc the least correlation in (0, 1]. The spec gives no zncc
// default: when cost is zncc and corr_thresh is absent, it is kZnccDefaultCorrThresh.
#pragma once

#include <cmath>
#include <filesystem>
#include <optional>
#include <string_view>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace fslab {

struct TargetArea {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // world, m; Y = 0
  double width = 0.0;                                // m, across the length axis
  double length = 0.0;                               // m, along (sin θf, 0, cos θf)
  double direction_deg = 0.0;                        // θf, from +Z toward +X
};

enum class MatchCost { kSsd, kZssd, kZncc };

std::string_view matchCostName(MatchCost cost);  // "ssd", "zssd", "zncc"
std::optional<MatchCost> matchCostFromName(std::string_view name);

constexpr double kZnccDefaultCorrThresh = 0.8;

// How `subpixel` refines a disparity below a pixel (docs/algorithms.md, "Subpixel
// refinement"): "refined" (the default) fits the right patch's shift, gain and offset to
// the left patch by least squares (one Lucas-Kanade step on the rectified pair);
// "parabola" puts a parabola through the costs at d* - 1, d*, d* + 1.
enum class SubpixelMethod { kRefined, kParabola };

std::string_view subpixelMethodName(SubpixelMethod method);  // "refined", "parabola"
std::optional<SubpixelMethod> subpixelMethodFromName(std::string_view name);

// When a frame's result is out of the ordinary and gets a warning (docs/quality.md).
// The `warnings` object of the file; every key may be left out.
struct FloorWarningLimits {
  double min_valid_fraction = 0.5;     // fewer samples matched (0 % always warns)
  double max_pose_rms_px = 2.0;        // the refined pose's rms over its landmarks
  double max_at_range_fraction = 0.05; // more matches at +-search range: heights beyond max_height
};

struct FloorParams {
  TargetArea target_area;
  double height_resolution = 0.02;  // m of height per px of disparity (fixes psize)
  double max_height = 0.2;          // m; heights searched are +-max_height
  int patch_size = 31;              // px, odd
  double corr_thresh = 50;          // see the top of this file
  int sample = 20;                  // px, step of the output grid
  bool subpixel = true;             // false: integer disparities, as the floor-plane rectification paper
  SubpixelMethod subpixel_method = SubpixelMethod::kRefined;  // with subpixel: how
  MatchCost cost = MatchCost::kSsd;
  double grid_cell = 0.02;          // m, cell of the world-grid height map
  FloorWarningLimits warnings;
  nlohmann::json extra;             // the top-level `extra` object; null when absent

  // Throws InputError naming the key: "patch_size: must be odd and >= 3, got 30".
  void check() const;

  // The disparity search range ±round(max_height / height_resolution) px.
  int searchRangePx() const { return static_cast<int>(std::lround(max_height / height_resolution)); }
};

// The document (with "format"); floorParamsFromJson applies the defaults, then check().
// Errors name the key path ("target_area.width: missing").
FloorParams floorParamsFromJson(const nlohmann::json& j);
nlohmann::json floorParamsToJson(const FloorParams& params);  // every key, defaults included

// Files. Errors are prefixed with the file's path. Writing is atomic.
FloorParams readFloorParams(const std::filesystem::path& path);
void writeFloorParams(const std::filesystem::path& path, const FloorParams& params);

}  // namespace fslab
