// fslab.objects.v1: defaults, round trip, strict reading with key names in messages.
#include "core/objects/objects_params.h"

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace fslab {
namespace {

std::string errorOf(const nlohmann::json& j) {
  try {
    objectsParamsFromJson(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ObjectsParams, DefaultsRoundTripAndAreValid) {
  const ObjectsParams d;
  EXPECT_NO_THROW(d.check());
  const nlohmann::json j = objectsParamsToJson(d);
  EXPECT_EQ(j["format"], "fslab.objects.v1");
  EXPECT_EQ(objectsParamsToJson(objectsParamsFromJson(j)), j);
  const ObjectsParams minimal = objectsParamsFromJson({{"format", "fslab.objects.v1"}});
  EXPECT_EQ(objectsParamsToJson(minimal), j);
  const ObjectsParams ssd = objectsParamsFromJson({{"format", "fslab.objects.v1"}, {"cost", "ssd"}});
  EXPECT_EQ(ssd.cost, MatchCost::kSsd);
  EXPECT_GT(ssd.corr_thresh, 1);  // a squared difference, not a correlation
}

TEST(ObjectsParams, StrictReadingNamesTheKey) {
  const nlohmann::json f = {{"format", "fslab.objects.v1"}};
  auto with = [&](const char* k, nlohmann::json v) {
    nlohmann::json j = f;
    j[k] = v;
    return j;
  };
  EXPECT_NE(errorOf(with("patch_size", 8)).find("patch_size"), std::string::npos);
  EXPECT_NE(errorOf(with("pach_size", 9)).find("unknown key"), std::string::npos);
  EXPECT_NE(errorOf(with("cost", "sad")).find("cost"), std::string::npos);
  EXPECT_NE(errorOf(with("min_height", -1)).find("min_height"), std::string::npos);
  EXPECT_NE(errorOf(with("max_height", 0.1)).find("max_height"), std::string::npos);
  EXPECT_NE(errorOf(with("subpixel", "yes")).find("subpixel"), std::string::npos);
  EXPECT_NE(errorOf({{"format", "fslab.floor.v1"}}).find("format"), std::string::npos);
  EXPECT_NE(errorOf(nlohmann::json::object()).find("format"), std::string::npos);
}

// Every number has a range, each message naming its own key and the limit
// (core/util/limits.h), checked before any grid or image is allocated.
TEST(ObjectsParams, NumbersBeyondTheLimitsNameTheirKey) {
  auto with = [](const char* k, nlohmann::json v) {
    nlohmann::json j = {{"format", "fslab.objects.v1"}};
    j[k] = v;
    return j;
  };
  EXPECT_EQ(errorOf(with("patch_size", 100001)), "patch_size: must be <= 255 (the limit), got 100001");
  EXPECT_EQ(errorOf(with("patch_size", 255)), "");
  EXPECT_EQ(errorOf(with("max_disparity", 20001)), "max_disparity: must be <= 20000 (the limit), got 20001");
  EXPECT_EQ(errorOf(with("sample", 1 << 30)), "sample: must be <= 20000 (the limit), got 1073741824");
  EXPECT_EQ(errorOf(with("lr_tolerance", 1e308)), "lr_tolerance: must be <= 20000 px, got 1e+308");
  EXPECT_EQ(errorOf(with("min_range", 1e6)), "min_range: must be <= 10000 m, got 1e+06");
  EXPECT_EQ(errorOf(with("top_band", 1e300)), "top_band: must be <= 10000 m, got 1e+300");
  EXPECT_EQ(errorOf(with("max_height", 1e300)), "max_height: must be <= 10000 m, got 1e+300");
  nlohmann::json ssd = with("cost", "ssd");
  ssd["corr_thresh"] = 1e9;
  EXPECT_EQ(errorOf(ssd), "corr_thresh: for cost ssd must be <= 65025 (255^2, 8-bit grey), got 1e+09");
  // Grid cells: 2 max_range / the finer cell, squared. 12 m at 0.02 m: 1200 x 1200, kept;
  // 12 m at 0.005 m: 4800 x 4800 = 23 M cells, refused.
  EXPECT_EQ(errorOf(with("footprint_cell", 0.0072)), "");
  EXPECT_EQ(errorOf(with("footprint_cell", 0.005)),
            "max_range: too large for the grid cells (4800 x 4800 cells of 0.005 m, more than the limit of "
            "16777216)");
}

}  // namespace
}  // namespace fslab
