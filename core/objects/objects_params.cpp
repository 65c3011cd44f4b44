#include "core/objects/objects_params.h"

#include <cmath>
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

constexpr const char* kObjectsFormat = "fslab.objects.v1";

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

[[noreturn]] void fail(const std::string& key, const std::string& problem) {
  throw InputError(key + ": " + problem);
}

// A length in metres: > 0 (or >= 0) and at most limits::kMaxDistanceM.
void positive(const char* key, double v) {
  if (!std::isfinite(v) || v <= 0) fail(key, "must be > 0 and finite, got " + str(v));
  if (v > limits::kMaxDistanceM) fail(key, "must be <= " + str(limits::kMaxDistanceM) + " m, got " + str(v));
}
void nonNegative(const char* key, double v) {
  if (!std::isfinite(v) || v < 0) fail(key, "must be >= 0 and finite, got " + str(v));
  if (v > limits::kMaxDistanceM) fail(key, "must be <= " + str(limits::kMaxDistanceM) + " m, got " + str(v));
}

void atLeast(const char* key, int v, int least) {
  if (v < least) fail(key, "must be >= " + std::to_string(least) + ", got " + std::to_string(v));
}
void atMost(const char* key, int v, int most) {
  if (v > most) fail(key, "must be <= " + std::to_string(most) + " (the limit), got " + std::to_string(v));
}

}  // namespace

void ObjectsParams::check() const {
  positive("rect_scale", rect_scale);
  if (rect_scale > 4) fail("rect_scale", "must be <= 4, got " + str(rect_scale));
  if (!std::isfinite(rect_fov_deg) || rect_fov_deg < 0 || rect_fov_deg > 360) {
    fail("rect_fov_deg", "must be 0 (the lenses' field of view) or in (0, 360], got " + str(rect_fov_deg));
  }
  if (patch_size < 3 || patch_size % 2 == 0) {
    fail("patch_size", "must be odd and >= 3, got " + std::to_string(patch_size));
  }
  atMost("patch_size", patch_size, limits::kMaxPatchSize);
  atLeast("max_disparity", max_disparity, 1);
  atMost("max_disparity", max_disparity, limits::kMaxRectifiedSide);
  if (cost == MatchCost::kZncc) {
    if (!(corr_thresh > -1 && corr_thresh <= 1)) {
      fail("corr_thresh", "for cost zncc must be a correlation in (-1, 1], got " + str(corr_thresh));
    }
  } else {
    if (!std::isfinite(corr_thresh) || corr_thresh <= 0) {
      fail("corr_thresh", "must be > 0 and finite, got " + str(corr_thresh));
    }
    if (corr_thresh > 255.0 * 255.0) {
      fail("corr_thresh", "for cost " + std::string(matchCostName(cost)) +
                              " must be <= 65025 (255^2, 8-bit grey), got " + str(corr_thresh));
    }
  }
  if (!std::isfinite(lr_tolerance) || lr_tolerance < 0) {
    fail("lr_tolerance", "must be >= 0 and finite, got " + str(lr_tolerance));
  }
  if (lr_tolerance > limits::kMaxRectifiedSide) {
    fail("lr_tolerance", "must be <= " + std::to_string(limits::kMaxRectifiedSide) + " px, got " + str(lr_tolerance));
  }
  atLeast("sample", sample, 1);
  atMost("sample", sample, limits::kMaxRectifiedSide);
  nonNegative("min_range", min_range);
  positive("background_cell", background_cell);
  positive("min_height", min_height);
  if (!std::isfinite(max_height) || max_height <= min_height) {
    fail("max_height", "must be > min_height (" + str(min_height) + ") and finite, got " + str(max_height));
  }
  positive("max_height", max_height);
  positive("max_range", max_range);
  positive("support_radius", support_radius);
  atLeast("min_support", min_support, 0);
  positive("cluster_distance", cluster_distance);
  atLeast("min_points", min_points, 1);
  positive("footprint_cell", footprint_cell);
  atLeast("footprint_min_points", footprint_min_points, 1);
  if (!std::isfinite(footprint_close) || footprint_close < 0 || footprint_close > 50 * footprint_cell) {
    fail("footprint_close", "must be in 0 .. 50 footprint cells, got " + str(footprint_close));
  }
  nonNegative("top_band", top_band);
  if (!(height_percentile > 0 && height_percentile <= 100)) {
    fail("height_percentile", "must be in (0, 100], got " + str(height_percentile));
  }
  // The background grid spans 2 max_range a side; an object's footprint at most as much.
  const double across = std::ceil(2 * max_range / std::min(background_cell, footprint_cell) - 1e-9);
  if (across * across > static_cast<double>(limits::kMaxGridCells)) {
    fail("max_range", "too large for the grid cells (" + limits::countText(across) + " x " +
                          limits::countText(across) + " cells of " +
                          str(std::min(background_cell, footprint_cell)) + " m, more than the limit of " +
                          limits::countText(static_cast<double>(limits::kMaxGridCells)) + ")");
  }
  if (!(warnings.min_matched_fraction >= 0 && warnings.min_matched_fraction <= 1))
    fail("warnings.min_matched_fraction", "must be in [0, 1], got " + str(warnings.min_matched_fraction));
  if (!(warnings.min_background_filled >= 0 && warnings.min_background_filled <= 1))
    fail("warnings.min_background_filled", "must be in [0, 1], got " + str(warnings.min_background_filled));
}

ObjectsParams objectsParamsFromJson(const json& j) {
  const JsonReader r(j);
  r.expectObject();
  r.allowKeys({"format", "rect_scale", "rect_fov_deg", "patch_size", "max_disparity", "cost",
               "corr_thresh", "subpixel", "lr_tolerance", "sample", "min_range", "background_cell", "min_height",
               "max_height", "max_range", "support_radius", "min_support", "cluster_distance", "min_points", "footprint_cell",
               "footprint_min_points", "footprint_close", "height_percentile", "top_band", "warnings", "extra"});
  const JsonReader format = r.member("format");
  if (format.asString() != kObjectsFormat) {
    format.fail(std::string("expected '") + kObjectsFormat + "', got '" + format.asString() + "'");
  }
  ObjectsParams p;
  auto num = [&](const char* key, double* v) { if (r.has(key)) *v = r.number(key); };
  auto integer = [&](const char* key, int* v) { if (r.has(key)) *v = r.integer(key); };
  num("rect_scale", &p.rect_scale);
  num("rect_fov_deg", &p.rect_fov_deg);
  integer("patch_size", &p.patch_size);
  integer("max_disparity", &p.max_disparity);
  if (r.has("cost")) {
    const JsonReader cost = r.member("cost");
    const std::optional<MatchCost> c = matchCostFromName(cost.asString());
    if (!c) cost.fail("unknown cost '" + cost.asString() + "' (known: ssd, zssd, zncc)");
    p.cost = *c;
    // The default threshold is a correlation; the squared-difference costs need their own.
    if (p.cost != MatchCost::kZncc) p.corr_thresh = 400;
  }
  num("corr_thresh", &p.corr_thresh);
  if (r.has("subpixel")) p.subpixel = r.boolean("subpixel");
  num("lr_tolerance", &p.lr_tolerance);
  integer("sample", &p.sample);
  num("min_range", &p.min_range);
  num("background_cell", &p.background_cell);
  num("min_height", &p.min_height);
  num("max_height", &p.max_height);
  num("max_range", &p.max_range);
  num("support_radius", &p.support_radius);
  integer("min_support", &p.min_support);
  num("cluster_distance", &p.cluster_distance);
  integer("min_points", &p.min_points);
  num("footprint_cell", &p.footprint_cell);
  integer("footprint_min_points", &p.footprint_min_points);
  num("footprint_close", &p.footprint_close);
  num("height_percentile", &p.height_percentile);
  num("top_band", &p.top_band);
  if (r.has("warnings")) {
    const JsonReader w = r.member("warnings");
    w.allowKeys({"min_matched_fraction", "min_background_filled"});
    if (w.has("min_matched_fraction")) p.warnings.min_matched_fraction = w.number("min_matched_fraction");
    if (w.has("min_background_filled")) p.warnings.min_background_filled = w.number("min_background_filled");
  }
  p.extra = r.extra();
  p.check();
  return p;
}

namespace {

ordered_json toOrdered(const ObjectsParams& p) {
  ordered_json j{{"format", kObjectsFormat},
                 {"rect_scale", p.rect_scale},
                 {"rect_fov_deg", p.rect_fov_deg},
                 {"patch_size", p.patch_size},
                 {"max_disparity", p.max_disparity},
                 {"cost", std::string(matchCostName(p.cost))},
                 {"corr_thresh", p.corr_thresh},
                 {"subpixel", p.subpixel},
                 {"lr_tolerance", p.lr_tolerance},
                 {"sample", p.sample},
                 {"min_range", p.min_range},
                 {"background_cell", p.background_cell},
                 {"min_height", p.min_height},
                 {"max_height", p.max_height},
                 {"max_range", p.max_range},
                 {"support_radius", p.support_radius},
                 {"min_support", p.min_support},
                 {"cluster_distance", p.cluster_distance},
                 {"min_points", p.min_points},
                 {"footprint_cell", p.footprint_cell},
                 {"footprint_min_points", p.footprint_min_points},
                 {"footprint_close", p.footprint_close},
                 {"height_percentile", p.height_percentile},
                 {"top_band", p.top_band},
                 {"warnings", {{"min_matched_fraction", p.warnings.min_matched_fraction},
                               {"min_background_filled", p.warnings.min_background_filled}}}};
  if (!p.extra.is_null()) j["extra"] = ordered_json(p.extra);
  return j;
}

}  // namespace

json objectsParamsToJson(const ObjectsParams& params) { return json(toOrdered(params)); }

ObjectsParams readObjectsParams(const fs::path& path) { return readJsonFileAs(path, objectsParamsFromJson); }

void writeObjectsParams(const fs::path& path, const ObjectsParams& params) {
  params.check();
  writeFileAtomic(path, dumpJsonPretty(toOrdered(params)));
}

}  // namespace fslab
