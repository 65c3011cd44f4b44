#include "core/io/json_reader.h"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/input_error.h"

#include "core/util/error.h"

namespace fslab {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

// The message of the InputError that `f` throws ("" if it throws none).
using fslab::testing::errorOf;

TEST(ParseJson, TruncatedTextNamesFileLineAndColumn) {
  const std::string msg = errorOf([] { (void)parseJsonText("{\"a\": [1, 2,\n  3", "x.json"); });
  EXPECT_THAT(msg, HasSubstr("x.json: not valid JSON: "));
  EXPECT_THAT(msg, HasSubstr("unexpected end of input"));
  EXPECT_THAT(msg, HasSubstr("at line 2, column 4"));
}

TEST(ParseJson, NumberOverflowIsAnErrorWithItsPosition) {
  const std::string msg = errorOf([] { (void)parseJsonText("{\n \"fx\": 1e999}", "r.json"); });
  EXPECT_THAT(msg, HasSubstr("r.json: not valid JSON: number overflow parsing '1e999' at line 2, column 8"));
}

TEST(ParseJson, RepeatedKeyNamesItsPath) {
  const std::string msg = errorOf(
      [] { (void)parseJsonText(R"({"cameras": [{"a": 1}, {"name": "l", "name": "r"}]})", "r.json"); });
  EXPECT_EQ(msg, "r.json: cameras[1].name: key appears twice in one object");
  // The same key in sibling objects is fine.
  EXPECT_NO_THROW((void)parseJsonText(R"({"a": [{"k": 1}, {"k": 2}], "b": {"k": 3}})", "ok.json"));
}

// {"a":{"a":...}} `levels` deep, as `extra` in the bad-input campaign.
std::string nested(int levels) {
  std::string text;
  for (int i = 0; i < levels; ++i) text += "{\"a\":";
  text += "1";
  for (int i = 0; i < levels; ++i) text += "}";
  return text;
}

TEST(ParseJson, NestingBeyondTheLimitIsRefusedWhileParsing) {
  // 160 000 levels (320 KB) overflowed the stack (exit 139) when the tree was copied.
  const std::string msg = errorOf([] { (void)parseJsonText(nested(160000), "deep.json"); });
  std::string path;  // the key path, cut at 60 characters
  for (int i = 0; i < 30; ++i) path += "a.";
  EXPECT_EQ(msg, "deep.json: objects and arrays nested more than 256 levels deep (the limit), at " + path + "...");
  EXPECT_THAT(errorOf([] { (void)parseJsonText(nested(257), "d.json"); }), HasSubstr("more than 256 levels"));
  EXPECT_THAT(errorOf([] { (void)parseJsonText(std::string(300, '[') + std::string(300, ']'), "arr.json"); }),
              HasSubstr("arr.json: objects and arrays nested more than 256 levels deep (the limit), at [0][0]"));
  const json ok = parseJsonText(nested(256), "ok.json");
  const json copy = ok;  // as deep as allowed: copied without trouble
  EXPECT_EQ(copy, ok);
}

TEST(ParseJson, MissingFile) {
  EXPECT_THAT(errorOf([] { (void)parseJsonFile("/nonexistent/rig.json"); }),
              HasSubstr("/nonexistent/rig.json: cannot open"));
}

TEST(JsonReader, TypesAndPaths) {
  const json j = {{"cam", {{"fx", "407"}, {"size", {640, 480.5}}, {"v", {1, 2}}, {"flag", 1}}}};
  const JsonReader r(j);
  const JsonReader cam = r.member("cam");
  EXPECT_EQ(errorOf([&] { cam.number("fx"); }), "cam.fx: must be a number, got string");
  EXPECT_EQ(errorOf([&] { cam.number("fy"); }), "cam.fy: missing");
  EXPECT_EQ(errorOf([&] { cam.member("size")[1].asInt(); }), "cam.size[1]: must be an integer, got 480.5");
  EXPECT_EQ(errorOf([&] { cam.vector<3>("v"); }), "cam.v: must be an array of 3 numbers, got 2 values");
  EXPECT_EQ(errorOf([&] { cam.boolean("flag"); }), "cam.flag: must be true or false, got number");
  EXPECT_EQ(errorOf([&] { cam.allowKeys({"fx", "size", "v"}); }),
            "cam: unknown key 'flag' (allowed: fx, size, v)");
  EXPECT_EQ(errorOf([&] { r.member("cam").member("fx").member("x"); }),
            "cam.fx: must be an object, got string");
  EXPECT_EQ(errorOf([&] { JsonReader(json::array()).member("format"); }),
            "top level: must be an object, got array");
}

TEST(JsonReader, NonFiniteNumbersBuiltInCode) {
  const json j = {{"a", std::nan("")},
                  {"b", std::numeric_limits<double>::infinity()},
                  {"c", {1.0, -std::numeric_limits<double>::infinity()}}};
  const JsonReader r(j);
  EXPECT_EQ(errorOf([&] { r.number("a"); }), "a: must be a finite number, got nan");
  EXPECT_EQ(errorOf([&] { r.number("b"); }), "b: must be a finite number, got inf");
  EXPECT_EQ(errorOf([&] { r.numbers("c"); }), "c[1]: must be a finite number, got -inf");
}

TEST(JsonReader, IntegersAcceptIntegralDoubles) {
  const json j = json::parse(R"({"a": 1536, "b": 1536.0, "c": -3, "d": 3000000000})");
  const JsonReader r(j);
  EXPECT_EQ(r.integer("a"), 1536);
  EXPECT_EQ(r.integer("b"), 1536);
  EXPECT_EQ(r.integer("c"), -3);
  EXPECT_THAT(errorOf([&] { r.integer("d"); }), HasSubstr("d: must be an integer within"));
}

TEST(JsonReader, ExtraMustBeAnObject) {
  EXPECT_TRUE(JsonReader(json::object()).extra().is_null());
  EXPECT_EQ(JsonReader(json{{"extra", {{"k", 1}}}}).extra(), (json{{"k", 1}}));
  EXPECT_EQ(errorOf([] { JsonReader(json{{"extra", 3}}, "cameras[0]").extra(); }),
            "cameras[0].extra: must be an object, got number");
}

TEST(DumpJsonPretty, LayoutAndExactNumbers) {
  nlohmann::ordered_json j;
  j["format"] = "x";
  j["q"] = {0.1 + 0.2, 1e-300, M_PI, 214.0};
  j["list"] = {{{"a", 1}}, json::object()};
  j["empty"] = json::array();
  const std::string text = dumpJsonPretty(j);
  EXPECT_EQ(text,
            "{\n"
            "  \"format\": \"x\",\n"
            "  \"q\": [0.30000000000000004, 1e-300, 3.141592653589793, 214.0],\n"
            "  \"list\": [\n"
            "    {\n"
            "      \"a\": 1\n"
            "    },\n"
            "    {}\n"
            "  ],\n"
            "  \"empty\": []\n"
            "}\n");
  const json back = json::parse(text);
  EXPECT_EQ(back["q"][0].get<double>(), 0.1 + 0.2);
  EXPECT_EQ(back["q"][1].get<double>(), 1e-300);
  EXPECT_EQ(back["q"][2].get<double>(), M_PI);
}

}  // namespace
}  // namespace fslab
