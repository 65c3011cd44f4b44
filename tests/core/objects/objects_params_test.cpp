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

}  // namespace
}  // namespace fslab
