// The floor frame's warnings (floor_warnings.h) on results made to sit just inside and
// just outside each limit.
#include "core/floor/floor_warnings.h"

#include <gtest/gtest.h>

namespace fslab {
namespace {

// `n` samples, the first `valid` matched at disparity 0 except `at_range` of them at
// +search range.
FloorResult result(int n, int valid, int at_range, int range) {
  FloorResult r;
  for (int i = 0; i < n; ++i) {
    FloorSample s;
    s.valid = i < valid;
    s.disparity = s.valid && i < at_range ? range : 0.0;
    r.samples.push_back(s);
  }
  r.valid_fraction = n ? double(valid) / n : 0;
  return r;
}

std::vector<std::string> codes(const std::vector<Warning>& w) {
  std::vector<std::string> out;
  for (const Warning& x : w) out.push_back(x.code);
  return out;
}

TEST(FloorWarnings, OrdinaryFrameHasNone) {
  FloorParams p;  // limits: 50 % matched, 2 px pose rms, 5 % at the range's end
  const int range = p.searchRangePx();
  EXPECT_TRUE(floorWarnings(result(100, 50, 2, range), p, 2.0, std::nullopt).empty());
  EXPECT_TRUE(floorWarnings(result(100, 90, 0, range), p, std::nullopt, 3).empty());
}

TEST(FloorWarnings, EachLimitWarnsJustPastIt) {
  FloorParams p;
  const int range = p.searchRangePx();
  EXPECT_EQ(codes(floorWarnings(result(100, 49, 0, range), p, std::nullopt, std::nullopt)),
            std::vector<std::string>{"low_match"});
  EXPECT_EQ(codes(floorWarnings(result(100, 90, 0, range), p, 2.01, std::nullopt)),
            std::vector<std::string>{"high_pose_rms"});
  EXPECT_EQ(codes(floorWarnings(result(100, 100, 6, range), p, std::nullopt, std::nullopt)),
            std::vector<std::string>{"at_search_range"});
  // Negative disparities at -range count too.
  FloorResult below = result(100, 100, 0, range);
  for (int i = 0; i < 6; ++i) below.samples[i].disparity = -range;
  EXPECT_EQ(codes(floorWarnings(below, p, std::nullopt, std::nullopt)), std::vector<std::string>{"at_search_range"});
}

TEST(FloorWarnings, NothingMatchedAlwaysWarnsWithTheFrame) {
  FloorParams p;
  p.warnings.min_valid_fraction = 0;  // even with the limit off, 0 % is not silent
  const std::vector<Warning> w = floorWarnings(result(812, 0, 0, p.searchRangePx()), p, std::nullopt, 7);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].code, "low_match");
  EXPECT_EQ(w[0].frame, 7);
  EXPECT_NE(w[0].message.find("0/812 samples matched"), std::string::npos) << w[0].message;
  EXPECT_EQ(warningLine(w[0]).rfind("frame 7: warning low_match: 0/812", 0), 0u) << warningLine(w[0]);
  EXPECT_EQ(warningToJson(w[0])["frame"], 7);
}

TEST(FloorWarnings, LimitsComeFromTheParamsFile) {
  nlohmann::json j = floorParamsToJson(FloorParams{});
  j["target_area"] = {{"center", {0, 0, 1}}, {"width", 1}, {"length", 1}};
  j.erase("warnings");  // an old file: the defaults
  EXPECT_EQ(floorParamsFromJson(j).warnings.min_valid_fraction, 0.5);
  j["warnings"] = {{"max_pose_rms_px", 1.0}};
  const FloorParams p = floorParamsFromJson(j);
  EXPECT_EQ(p.warnings.max_pose_rms_px, 1.0);
  EXPECT_EQ(p.warnings.max_at_range_fraction, 0.05);
  EXPECT_EQ(floorParamsFromJson(floorParamsToJson(p)).warnings.max_pose_rms_px, 1.0);
  j["warnings"] = {{"min_valid_fraction", 1.5}};
  EXPECT_THROW(floorParamsFromJson(j), std::exception);
  j["warnings"] = {{"max_pose", 1.0}};
  EXPECT_THROW(floorParamsFromJson(j), std::exception);
}

}  // namespace
}  // namespace fslab
