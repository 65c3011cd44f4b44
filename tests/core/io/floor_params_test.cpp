#include "core/io/floor_params.h"

#include <filesystem>
#include <functional>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/input_error.h"

#include "core/io/json_reader.h"
#include "core/util/error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kData = fs::path(FSLAB_TEST_DATA_DIR) / "io";

using fslab::testing::errorOf;

void expectSame(const FloorParams& a, const FloorParams& b) {
  EXPECT_EQ(a.target_area.center, b.target_area.center);
  EXPECT_EQ(a.target_area.width, b.target_area.width);
  EXPECT_EQ(a.target_area.length, b.target_area.length);
  EXPECT_EQ(a.target_area.direction_deg, b.target_area.direction_deg);
  EXPECT_EQ(a.height_resolution, b.height_resolution);
  EXPECT_EQ(a.max_height, b.max_height);
  EXPECT_EQ(a.patch_size, b.patch_size);
  EXPECT_EQ(a.corr_thresh, b.corr_thresh);
  EXPECT_EQ(a.sample, b.sample);
  EXPECT_EQ(a.subpixel, b.subpixel);
  EXPECT_EQ(a.subpixel_method, b.subpixel_method);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.grid_cell, b.grid_cell);
  EXPECT_EQ(a.extra, b.extra);
}

TEST(FloorParamsFile, ReadsTheSpecExample) {
  const FloorParams p = readFloorParams(kData / "floor_example.json");
  EXPECT_EQ(p.target_area.center, Eigen::Vector3d(-0.4, 0.0, -1.0));
  EXPECT_EQ(p.target_area.width, 1.6);
  EXPECT_EQ(p.target_area.length, 2.0);
  EXPECT_EQ(p.target_area.direction_deg, 0.0);
  EXPECT_EQ(p.height_resolution, 0.02);
  EXPECT_EQ(p.max_height, 0.2);
  EXPECT_EQ(p.patch_size, 31);
  EXPECT_EQ(p.corr_thresh, 50);
  EXPECT_EQ(p.sample, 20);
  EXPECT_TRUE(p.subpixel);
  EXPECT_EQ(p.subpixel_method, SubpixelMethod::kRefined);
  EXPECT_EQ(p.cost, MatchCost::kSsd);
  EXPECT_EQ(p.grid_cell, 0.02);
  EXPECT_EQ(p.searchRangePx(), 10);  // round(0.2 / 0.02)
}

// Files from before subpixel_method (issue 15) read as before, with the refined fit as
// their method (docs/formats.md); "parabola" asks for the paper's estimator.
TEST(FloorParamsFile, SubpixelMethod) {
  json j = parseJsonFile(kData / "floor_minimal.json");
  ASSERT_FALSE(j.contains("subpixel_method"));
  EXPECT_EQ(floorParamsFromJson(j).subpixel_method, SubpixelMethod::kRefined);
  j["subpixel_method"] = "parabola";
  EXPECT_EQ(floorParamsFromJson(j).subpixel_method, SubpixelMethod::kParabola);
  EXPECT_EQ(floorParamsToJson(floorParamsFromJson(j))["subpixel_method"], "parabola");
  EXPECT_EQ(subpixelMethodFromName("refined"), SubpixelMethod::kRefined);
  EXPECT_EQ(subpixelMethodFromName("lk"), std::nullopt);
}

TEST(FloorParamsFile, DefaultsAreTheSpecsValues) {
  const FloorParams p = readFloorParams(kData / "floor_minimal.json");
  const FloorParams example = readFloorParams(kData / "floor_example.json");
  EXPECT_EQ(p.target_area.center, Eigen::Vector3d(0.3, 0.0, 1.5));
  EXPECT_EQ(p.target_area.direction_deg, 0.0);
  FloorParams expected = example;
  expected.target_area = p.target_area;
  expectSame(p, expected);
}

TEST(FloorParamsFile, ZnccDefaultThreshold) {
  json j = parseJsonFile(kData / "floor_minimal.json");
  j["cost"] = "zncc";
  EXPECT_EQ(floorParamsFromJson(j).corr_thresh, kZnccDefaultCorrThresh);
  EXPECT_EQ(kZnccDefaultCorrThresh, 0.8);
  j["corr_thresh"] = 0.9;
  EXPECT_EQ(floorParamsFromJson(j).corr_thresh, 0.9);
  j["cost"] = "zssd";
  EXPECT_EQ(floorParamsFromJson(j).cost, MatchCost::kZssd);
}

TEST(FloorParams, SearchRangeRounds) {
  FloorParams p;
  p.height_resolution = 0.03;
  p.max_height = 0.2;  // 6.67 px
  EXPECT_EQ(p.searchRangePx(), 7);
  p.max_height = 0.0449;  // 1.497 px
  EXPECT_EQ(p.searchRangePx(), 1);
}

struct BadDoc {
  const char* what;
  std::function<void(json&)> edit;
  const char* expected;  // the whole message
};

class FloorParamsBadInput : public ::testing::TestWithParam<BadDoc> {};

TEST_P(FloorParamsBadInput, NamesTheKey) {
  json j = parseJsonFile(kData / "floor_example.json");
  GetParam().edit(j);
  EXPECT_EQ(errorOf([&] { floorParamsFromJson(j); }), GetParam().expected) << GetParam().what;
}

const double kNan = std::numeric_limits<double>::quiet_NaN();

INSTANTIATE_TEST_SUITE_P(
    Cases, FloorParamsBadInput,
    ::testing::Values(
        BadDoc{"missing format", [](json& j) { j.erase("format"); }, "format: missing"},
        BadDoc{"wrong format", [](json& j) { j["format"] = "fslab.rig.v1"; },
               "format: expected 'fslab.floor.v1', got 'fslab.rig.v1'"},
        BadDoc{"missing target_area", [](json& j) { j.erase("target_area"); }, "target_area: missing"},
        BadDoc{"missing width", [](json& j) { j["target_area"].erase("width"); }, "target_area.width: missing"},
        BadDoc{"zero width", [](json& j) { j["target_area"]["width"] = 0; },
               "target_area.width: must be > 0 and finite, got 0"},
        BadDoc{"negative length", [](json& j) { j["target_area"]["length"] = -2; },
               "target_area.length: must be > 0 and finite, got -2"},
        BadDoc{"center above the floor", [](json& j) { j["target_area"]["center"][1] = 0.1; },
               "target_area.center: Y must be 0 (the target area lies on the base plane), got 0.1"},
        BadDoc{"center NaN", [](json& j) { j["target_area"]["center"][2] = kNan; },
               "target_area.center[2]: must be a finite number, got nan"},
        BadDoc{"unknown target_area key", [](json& j) { j["target_area"]["angle_deg"] = 3; },
               "target_area: unknown key 'angle_deg' (allowed: center, width, length, direction_deg)"},
        BadDoc{"even patch_size", [](json& j) { j["patch_size"] = 30; },
               "patch_size: must be odd and >= 3, got 30"},
        BadDoc{"patch_size 1", [](json& j) { j["patch_size"] = 1; }, "patch_size: must be odd and >= 3, got 1"},
        BadDoc{"fractional patch_size", [](json& j) { j["patch_size"] = 31.5; },
               "patch_size: must be an integer, got 31.5"},
        BadDoc{"zero height_resolution", [](json& j) { j["height_resolution"] = 0.0; },
               "height_resolution: must be > 0 and finite, got 0"},
        BadDoc{"NaN height_resolution", [](json& j) { j["height_resolution"] = kNan; },
               "height_resolution: must be a finite number, got nan"},
        BadDoc{"max_height below resolution", [](json& j) { j["max_height"] = 0.01; },
               "max_height: must be >= height_resolution (0.02) and finite, got 0.01"},
        BadDoc{"sample 0", [](json& j) { j["sample"] = 0; }, "sample: must be >= 1, got 0"},
        BadDoc{"corr_thresh 0", [](json& j) { j["corr_thresh"] = 0; },
               "corr_thresh: must be > 0 and finite, got 0"},
        BadDoc{"zncc threshold above 1",
               [](json& j) {
                 j["cost"] = "zncc";
                 j["corr_thresh"] = 50;
               },
               "corr_thresh: for cost zncc must be a correlation in (0, 1], got 50"},
        BadDoc{"unknown cost", [](json& j) { j["cost"] = "sad"; },
               "cost: unknown cost 'sad' (known: ssd, zssd, zncc)"},
        BadDoc{"subpixel as a string", [](json& j) { j["subpixel"] = "yes"; },
               "subpixel: must be true or false, got string"},
        BadDoc{"unknown subpixel_method", [](json& j) { j["subpixel_method"] = "spline"; },
               "subpixel_method: unknown subpixel method 'spline' (known: refined, parabola)"},
        BadDoc{"subpixel_method as a boolean", [](json& j) { j["subpixel_method"] = true; },
               "subpixel_method: must be a string, got boolean"},
        BadDoc{"zero grid_cell", [](json& j) { j["grid_cell"] = 0; }, "grid_cell: must be > 0 and finite, got 0"},
        // Limits (core/util/limits.h), each naming its own key, refused before memory is spent.
        BadDoc{"grid_cell too fine for the cell limit", [](json& j) { j["grid_cell"] = 2.5e-4; },
               "grid_cell: 0.00025 m makes 6400 x 8000 = 51200000 cells over the target area, more than "
               "the limit of 16777216"},
        BadDoc{"grid_cell within the cell limit", [](json& j) { j["grid_cell"] = 5.0e-4; }, ""},
        BadDoc{"direction_deg 1e308", [](json& j) { j["target_area"]["direction_deg"] = 1e308; },
               "target_area.direction_deg: must be in [-360, 360], got 1e+308"},
        BadDoc{"direction_deg -361", [](json& j) { j["target_area"]["direction_deg"] = -361; },
               "target_area.direction_deg: must be in [-360, 360], got -361"},
        BadDoc{"direction_deg -360", [](json& j) { j["target_area"]["direction_deg"] = -360; }, ""},
        BadDoc{"patch_size 100001", [](json& j) { j["patch_size"] = 100001; },
               "patch_size: must be <= 255 (the limit), got 100001"},
        BadDoc{"patch_size 255", [](json& j) { j["patch_size"] = 255; }, ""},
        BadDoc{"width 1e6", [](json& j) { j["target_area"]["width"] = 1e6; },
               "target_area.width: must be <= 10000 m, got 1e+06"},
        BadDoc{"center far away", [](json& j) { j["target_area"]["center"][0] = -2e4; },
               "target_area.center: X and Z must be within +-10000 m"},
        BadDoc{"max_height searching too far", [](json& j) { j["height_resolution"] = 1e-6; },
               "max_height: searches +-200000 px of disparity (max_height / height_resolution), more than "
               "the limit of 20000"},
        BadDoc{"max_height 1e5", [](json& j) { j["max_height"] = 1e5; }, "max_height: must be <= 10000 m, got 100000"},
        BadDoc{"ssd threshold above 255^2", [](json& j) { j["corr_thresh"] = 70000; },
               "corr_thresh: for cost ssd must be <= 65025 (255^2, 8-bit grey), got 70000"},
        BadDoc{"sample beyond a rectified image", [](json& j) { j["sample"] = 20001; },
               "sample: must be <= 20000 px, got 20001"},
        BadDoc{"unknown key", [](json& j) { j["patchsize"] = 31; },
               "top level: unknown key 'patchsize' (allowed: format, target_area, height_resolution, "
               "max_height, patch_size, corr_thresh, sample, subpixel, subpixel_method, cost, grid_cell, warnings, "
               "extra)"}));

TEST(FloorParamsFile, BadFilesNameTheFileAndKey) {
  const fs::path bad = kData / "bad";
  EXPECT_EQ(errorOf([&] { readFloorParams(bad / "floor_even_patch.json"); }),
            (bad / "floor_even_patch.json").string() + ": patch_size: must be odd and >= 3, got 30");
  EXPECT_EQ(errorOf([&] { readFloorParams(bad / "floor_zero_resolution.json"); }),
            (bad / "floor_zero_resolution.json").string() +
                ": height_resolution: must be > 0 and finite, got 0");
}

TEST(FloorParamsFile, RoundTrip) {
  FloorParams p;
  p.target_area.center = Eigen::Vector3d(-0.4 + 1e-12, 0.0, -1.0 / 3.0);
  p.target_area.width = 1.6;
  p.target_area.length = 2.0 / 7.0;
  p.target_area.direction_deg = -33.3;
  p.height_resolution = 0.015;
  p.max_height = 0.31;
  p.patch_size = 21;
  p.corr_thresh = 0.75;
  p.sample = 7;
  p.subpixel = false;
  p.subpixel_method = SubpixelMethod::kParabola;
  p.cost = MatchCost::kZncc;
  p.grid_cell = 0.05;
  p.extra = {{"comment", "wet floor"}};
  const fs::path dir = fs::path(FSLAB_BINARY_DIR) / "io_floor_params_test";
  fs::create_directories(dir);
  writeFloorParams(dir / "floor.json", p);
  expectSame(readFloorParams(dir / "floor.json"), p);
  // Every key is written, defaults included, so a report shows the parameters used.
  const json j = floorParamsToJson(readFloorParams(kData / "floor_minimal.json"));
  EXPECT_EQ(j.size(), 12u);  // with the warnings' limits and subpixel_method
  EXPECT_EQ(j["cost"], "ssd");
  // The spec's example survives a rewrite unchanged.
  const json example = parseJsonFile(kData / "floor_example.json");
  json rewritten = floorParamsToJson(floorParamsFromJson(example));
  rewritten.erase("warnings");  // the example leaves the warnings' limits at their defaults
  EXPECT_EQ(rewritten, example);
  // Parameters that fail check() are never written.
  p.patch_size = 4;
  EXPECT_EQ(errorOf([&] { writeFloorParams(dir / "floor.json", p); }), "patch_size: must be odd and >= 3, got 4");
  EXPECT_EQ(readFloorParams(dir / "floor.json").patch_size, 21);
}

}  // namespace
}  // namespace fslab
