#include "core/io/floor_params.h"

#include <array>
#include <sstream>
#include <string>

#include "core/io/json_reader.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"

namespace fslab {
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr const char* kFloorFormat = "fslab.floor.v1";

constexpr std::array<std::pair<MatchCost, std::string_view>, 3> kCostNames = {{
    {MatchCost::kSsd, "ssd"}, {MatchCost::kZssd, "zssd"}, {MatchCost::kZncc, "zncc"}}};

constexpr std::array<std::pair<SubpixelMethod, std::string_view>, 2> kSubpixelMethodNames = {{
    {SubpixelMethod::kRefined, "refined"}, {SubpixelMethod::kParabola, "parabola"}}};

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

[[noreturn]] void fail(const std::string& key, const std::string& problem) {
  throw InputError(key + ": " + problem);
}

// A length in metres: > 0 and at most limits::kMaxDistanceM.
void requireLength(const std::string& key, double v) {
  if (!std::isfinite(v) || v <= 0) fail(key, "must be > 0 and finite, got " + str(v));
  if (v > limits::kMaxDistanceM) fail(key, "must be <= " + str(limits::kMaxDistanceM) + " m, got " + str(v));
}

// The largest mean squared difference of 8-bit grey values.
constexpr double kMaxMeanSquaredDifference = 255.0 * 255.0;

}  // namespace

std::string_view matchCostName(MatchCost cost) {
  for (const auto& [c, name] : kCostNames) {
    if (c == cost) return name;
  }
  return "?";
}

std::optional<MatchCost> matchCostFromName(std::string_view name) {
  for (const auto& [c, n] : kCostNames) {
    if (n == name) return c;
  }
  return std::nullopt;
}

std::string_view subpixelMethodName(SubpixelMethod method) {
  for (const auto& [m, name] : kSubpixelMethodNames) {
    if (m == method) return name;
  }
  return "?";
}

std::optional<SubpixelMethod> subpixelMethodFromName(std::string_view name) {
  for (const auto& [m, n] : kSubpixelMethodNames) {
    if (n == name) return m;
  }
  return std::nullopt;
}

void FloorParams::check() const {
  const TargetArea& a = target_area;
  if (!a.center.allFinite()) fail("target_area.center", "must be finite");
  if (std::abs(a.center.y()) > 1e-9) {
    fail("target_area.center", "Y must be 0 (the target area lies on the base plane), got " +
                                   str(a.center.y()));
  }
  if (a.center.cwiseAbs().maxCoeff() > limits::kMaxDistanceM) {
    fail("target_area.center", "X and Z must be within +-" + str(limits::kMaxDistanceM) + " m");
  }
  requireLength("target_area.width", a.width);
  requireLength("target_area.length", a.length);
  if (!(std::abs(a.direction_deg) <= limits::kMaxAngleDeg)) {
    fail("target_area.direction_deg", "must be in [-" + str(limits::kMaxAngleDeg) + ", " +
                                          str(limits::kMaxAngleDeg) + "], got " + str(a.direction_deg));
  }
  requireLength("height_resolution", height_resolution);
  if (!std::isfinite(max_height) || max_height < height_resolution) {
    fail("max_height", "must be >= height_resolution (" + str(height_resolution) + ") and finite, got " +
                           str(max_height));
  }
  requireLength("max_height", max_height);
  if (max_height / height_resolution > limits::kMaxRectifiedSide) {
    fail("max_height", "searches +-" + str(std::round(max_height / height_resolution)) +
                           " px of disparity (max_height / height_resolution), more than the limit of " +
                           std::to_string(limits::kMaxRectifiedSide));
  }
  if (patch_size < 3 || patch_size % 2 == 0) {
    fail("patch_size", "must be odd and >= 3, got " + std::to_string(patch_size));
  }
  if (patch_size > limits::kMaxPatchSize) {
    fail("patch_size", "must be <= " + std::to_string(limits::kMaxPatchSize) + " (the limit), got " +
                           std::to_string(patch_size));
  }
  if (cost == MatchCost::kZncc) {
    if (!(corr_thresh > 0 && corr_thresh <= 1)) {
      fail("corr_thresh", "for cost zncc must be a correlation in (0, 1], got " + str(corr_thresh));
    }
  } else {
    if (!std::isfinite(corr_thresh) || corr_thresh <= 0) {
      fail("corr_thresh", "must be > 0 and finite, got " + str(corr_thresh));
    }
    if (corr_thresh > kMaxMeanSquaredDifference) {
      fail("corr_thresh", "for cost " + std::string(matchCostName(cost)) + " must be <= " +
                              str(kMaxMeanSquaredDifference) + " (255^2, 8-bit grey), got " + str(corr_thresh));
    }
  }
  if (sample < 1) fail("sample", "must be >= 1, got " + std::to_string(sample));
  if (sample > limits::kMaxRectifiedSide) {
    fail("sample", "must be <= " + std::to_string(limits::kMaxRectifiedSide) + " px, got " + std::to_string(sample));
  }
  requireLength("grid_cell", grid_cell);
  const double cols = std::ceil(a.width / grid_cell - 1e-9), rows = std::ceil(a.length / grid_cell - 1e-9);
  if (cols * rows > static_cast<double>(limits::kMaxGridCells)) {
    fail("grid_cell", str(grid_cell) + " m makes " + limits::countText(cols) + " x " + limits::countText(rows) +
                          " = " + limits::countText(cols * rows) +
                          " cells over the target area, more than the limit of " +
                          limits::countText(static_cast<double>(limits::kMaxGridCells)));
  }
  const FloorWarningLimits& w = warnings;
  if (!(w.min_valid_fraction >= 0 && w.min_valid_fraction <= 1))
    fail("warnings.min_valid_fraction", "must be in [0, 1], got " + str(w.min_valid_fraction));
  if (!std::isfinite(w.max_pose_rms_px) || w.max_pose_rms_px <= 0)
    fail("warnings.max_pose_rms_px", "must be > 0 and finite, got " + str(w.max_pose_rms_px));
  if (!(w.max_at_range_fraction >= 0 && w.max_at_range_fraction <= 1))
    fail("warnings.max_at_range_fraction", "must be in [0, 1], got " + str(w.max_at_range_fraction));
}

FloorParams floorParamsFromJson(const json& j) {
  const JsonReader r(j);
  r.allowKeys({"format", "target_area", "height_resolution", "max_height", "patch_size",
               "corr_thresh", "sample", "subpixel", "subpixel_method", "cost", "grid_cell", "warnings", "extra"});
  const JsonReader format = r.member("format");
  if (format.asString() != kFloorFormat) {
    format.fail(std::string("expected '") + kFloorFormat + "', got '" + format.asString() + "'");
  }
  FloorParams p;
  const JsonReader area = r.member("target_area");
  area.allowKeys({"center", "width", "length", "direction_deg"});
  p.target_area.center = area.vector<3>("center");
  p.target_area.width = area.number("width");
  p.target_area.length = area.number("length");
  if (area.has("direction_deg")) p.target_area.direction_deg = area.number("direction_deg");

  if (r.has("height_resolution")) p.height_resolution = r.number("height_resolution");
  if (r.has("max_height")) p.max_height = r.number("max_height");
  if (r.has("patch_size")) p.patch_size = r.integer("patch_size");
  if (r.has("sample")) p.sample = r.integer("sample");
  if (r.has("subpixel")) p.subpixel = r.boolean("subpixel");
  if (r.has("subpixel_method")) {
    const JsonReader method = r.member("subpixel_method");
    const std::optional<SubpixelMethod> m = subpixelMethodFromName(method.asString());
    if (!m) method.fail("unknown subpixel method '" + method.asString() + "' (known: refined, parabola)");
    p.subpixel_method = *m;
  }
  if (r.has("grid_cell")) p.grid_cell = r.number("grid_cell");
  if (r.has("cost")) {
    const JsonReader cost = r.member("cost");
    const std::optional<MatchCost> c = matchCostFromName(cost.asString());
    if (!c) cost.fail("unknown cost '" + cost.asString() + "' (known: ssd, zssd, zncc)");
    p.cost = *c;
  }
  if (r.has("corr_thresh")) {
    p.corr_thresh = r.number("corr_thresh");
  } else if (p.cost == MatchCost::kZncc) {
    p.corr_thresh = kZnccDefaultCorrThresh;
  }
  if (r.has("warnings")) {
    const JsonReader w = r.member("warnings");
    w.allowKeys({"min_valid_fraction", "max_pose_rms_px", "max_at_range_fraction"});
    if (w.has("min_valid_fraction")) p.warnings.min_valid_fraction = w.number("min_valid_fraction");
    if (w.has("max_pose_rms_px")) p.warnings.max_pose_rms_px = w.number("max_pose_rms_px");
    if (w.has("max_at_range_fraction")) p.warnings.max_at_range_fraction = w.number("max_at_range_fraction");
  }
  p.extra = r.extra();
  p.check();
  return p;
}

namespace {

ordered_json floorParamsToOrderedJson(const FloorParams& p) {
  const TargetArea& a = p.target_area;
  ordered_json j{
      {"format", kFloorFormat},
      {"target_area", {{"center", {a.center.x(), a.center.y(), a.center.z()}},
                       {"width", a.width}, {"length", a.length},
                       {"direction_deg", a.direction_deg}}},
      {"height_resolution", p.height_resolution},
      {"max_height", p.max_height},
      {"patch_size", p.patch_size},
      {"corr_thresh", p.corr_thresh},
      {"sample", p.sample},
      {"subpixel", p.subpixel},
      {"subpixel_method", std::string(subpixelMethodName(p.subpixel_method))},
      {"cost", std::string(matchCostName(p.cost))},
      {"grid_cell", p.grid_cell},
      {"warnings", {{"min_valid_fraction", p.warnings.min_valid_fraction},
                    {"max_pose_rms_px", p.warnings.max_pose_rms_px},
                    {"max_at_range_fraction", p.warnings.max_at_range_fraction}}}};
  if (!p.extra.is_null()) j["extra"] = ordered_json(p.extra);
  return j;
}

}  // namespace

json floorParamsToJson(const FloorParams& params) { return json(floorParamsToOrderedJson(params)); }

FloorParams readFloorParams(const fs::path& path) { return readJsonFileAs(path, floorParamsFromJson); }

void writeFloorParams(const fs::path& path, const FloorParams& params) {
  params.check();  // never write a file that cannot be read back
  writeFileAtomic(path, dumpJsonPretty(floorParamsToOrderedJson(params)));
}

}  // namespace fslab
