#include "core/session/session.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/input_error.h"

#include "core/io/json_reader.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using fslab::testing::errorOf;
using nlohmann::json;
using ::testing::HasSubstr;

const fs::path kIoData = fs::path(FSLAB_TEST_DATA_DIR) / "io";

class SessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(FSLAB_BINARY_DIR) / "session_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "data");
    // The example rig references left-mask.png beside it: copy both into the data folder.
    fs::copy_file(kIoData / "rig_example.json", dir_ / "data" / "rig.json");
    fs::copy_file(kIoData / "left-mask.png", dir_ / "data" / "left-mask.png");
  }

  // A session as the GUI builds it: every path absolute.
  Session fullSession() const {
    Session s;
    s.source.kind = SessionSource::Kind::kImages;
    s.source.left = dir_ / "data" / "left.png";
    s.source.right = dir_ / "data" / "right.png";
    Rig rig = readRig(dir_ / "data" / "rig.json");
    for (RigCamera& cam : rig.cameras) {
      if (!cam.mask_path.empty()) cam.mask_path = (dir_ / "data" / cam.mask_path).string();
    }
    s.rig = rig;
    s.landmarks = readLandmarks(kIoData / "landmarks_example.json");
    s.observations = readObservations(kIoData / "observations_example.json");
    s.floor = readFloorParams(kIoData / "floor_example.json");
    ObjectsParams objects;
    objects.min_height = 0.3;
    objects.patch_size = 11;
    s.objects = objects;
    s.extra = json{{"note", "lab 3"}};
    return s;
  }

  fs::path dir_;
};

TEST_F(SessionTest, RoundTripsEveryPartExactly) {
  const Session s = fullSession();
  const fs::path path = dir_ / "a.fslab.json";
  writeSession(path, s);
  const Session r = readSession(path);

  EXPECT_EQ(r.source.kind, SessionSource::Kind::kImages);
  EXPECT_EQ(r.source.left, s.source.left);
  EXPECT_EQ(r.source.right, s.source.right);
  ASSERT_TRUE(r.rig.has_value());
  EXPECT_EQ(rigToJson(*r.rig).dump(), rigToJson(*s.rig).dump());
  ASSERT_FALSE(r.rig->left().mask.empty());
  EXPECT_EQ(cv::countNonZero(r.rig->left().mask != s.rig->left().mask), 0);
  EXPECT_EQ(landmarksToJson(r.landmarks), landmarksToJson(s.landmarks));
  EXPECT_EQ(observationsToJson(r.observations), observationsToJson(s.observations));
  ASSERT_TRUE(r.floor && r.objects);
  EXPECT_EQ(floorParamsToJson(*r.floor), floorParamsToJson(*s.floor));
  EXPECT_EQ(objectsParamsToJson(*r.objects), objectsParamsToJson(*s.objects));
  EXPECT_EQ(r.extra, s.extra);
  // Saving what was read gives the same bytes: nothing drifts through a reopen.
  const fs::path again = dir_ / "b.fslab.json";
  writeSession(again, r);
  EXPECT_EQ(readFile(path), readFile(again));
}

TEST_F(SessionTest, WritesPathsRelativeSoTheFolderCanMove) {
  const fs::path path = dir_ / "a.fslab.json";
  writeSession(path, fullSession());
  const json j = parseJsonFile(path);
  EXPECT_EQ(j["format"], "fslab.session.v1");
  EXPECT_EQ(j["source"]["left"], "data/left.png");
  EXPECT_EQ(j["rig"]["cameras"][0]["mask"], "data/left-mask.png");

  const fs::path moved = fs::path(FSLAB_BINARY_DIR) / "session_test" / "moved";
  fs::remove_all(moved);
  fs::rename(dir_, moved);
  const Session r = readSession(moved / "a.fslab.json");
  EXPECT_EQ(r.source.left, moved / "data" / "left.png");
  EXPECT_EQ(fs::path(r.rig->left().mask_path), moved / "data" / "left-mask.png");
  EXPECT_FALSE(r.rig->left().mask.empty());
  fs::rename(moved, dir_);
}

TEST_F(SessionTest, BuiltinAndRecordingSources) {
  Session s;
  s.source.kind = SessionSource::Kind::kBuiltin;
  s.source.scene = "road";
  const fs::path path = dir_ / "s.json";
  writeSession(path, s);
  Session r = readSession(path);
  EXPECT_EQ(r.source.kind, SessionSource::Kind::kBuiltin);
  EXPECT_EQ(r.source.scene, "road");
  EXPECT_FALSE(r.rig.has_value());
  EXPECT_FALSE(r.floor.has_value());

  s.source.kind = SessionSource::Kind::kRecording;
  s.source.recording = dir_ / "rec";
  s.source.frame = 17;
  writeSession(path, s);
  EXPECT_EQ(parseJsonFile(path)["source"]["path"], "rec");
  r = readSession(path);
  EXPECT_EQ(r.source.recording, dir_ / "rec");
  EXPECT_EQ(r.source.frame, 17);

  s.source.kind = SessionSource::Kind::kLive;
  s.source.spec = "aravis:Aravis-Fake-GV01,Aravis-Fake-GV02";
  writeSession(path, s);
  r = readSession(path);
  EXPECT_EQ(r.source.kind, SessionSource::Kind::kLive);
  EXPECT_EQ(r.source.spec, s.source.spec);
  EXPECT_TRUE(r.source.capture.is_null());  // the cameras' own settings
  s.source.capture = {{"width", 1280}, {"height", 1024}, {"fps", 30.0}, {"exposure_us", 8000.0}};
  writeSession(path, s);
  r = readSession(path);
  EXPECT_EQ(r.source.capture, s.source.capture);
}

TEST_F(SessionTest, BadFilesNameTheProblem) {
  auto write = [&](const std::string& text) {
    const fs::path p = dir_ / "bad.json";
    std::ofstream(p) << text;
    return p;
  };
  auto error = [&](const std::string& text) {
    const fs::path p = write(text);
    return errorOf([&] { readSession(p); });
  };
  const std::string builtin = R"("source": {"kind": "builtin", "scene": "floor"})";
  EXPECT_THAT(errorOf([&] { readSession(dir_ / "missing.json"); }), HasSubstr("missing.json"));
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", "sou)"), HasSubstr("not valid JSON"));
  EXPECT_THAT(error("\x89PNG\r\n\x1a\n"), HasSubstr("not valid JSON"));
  EXPECT_THAT(error("[1, 2]"), HasSubstr("must be an object"));
  EXPECT_THAT(error(R"({"format": "fslab.rig.v1", )" + builtin + "}"),
              HasSubstr("format: expected 'fslab.session.v1', got 'fslab.rig.v1'"));
  EXPECT_THAT(error(R"({"format": "fslab.session.v1"})"), HasSubstr("source: missing"));
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", "source": {"kind": "webcam"}})"),
              HasSubstr("source.kind: unknown source kind 'webcam'"));
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", "source": {"kind": "images", "left": "a.png"}})"),
              HasSubstr("source.right: missing"));
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", "source": {"kind": "recording", "path": "r", "frame": -2}})"),
              HasSubstr("source.frame: must be >= 0"));
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", "source": {"kind": "live", "spec": "synthetic:floor", )"
                    R"("capture": 30}})"),
              HasSubstr("source.capture"));
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", )" + builtin + R"(, "flor": {}})"),
              HasSubstr("unknown key 'flor'"));
  // Nested documents: the key path goes through the session's key.
  json floor = parseJsonFile(kIoData / "floor_example.json");
  floor["patch_size"] = 30;
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", )" + builtin + R"(, "floor": )" + floor.dump() + "}"),
              HasSubstr("bad.json: floor.patch_size: must be odd"));
  json rig = parseJsonFile(kIoData / "rig_example.json");
  rig["cameras"][0]["model"]["fx"] = -1.0;
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", )" + builtin + R"(, "rig": )" + rig.dump() + "}"),
              HasSubstr("rig.cameras[0].model.fx"));
  rig = parseJsonFile(kIoData / "rig_example.json");  // mask path now resolves beside bad.json
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", )" + builtin + R"(, "rig": )" + rig.dump() + "}"),
              HasSubstr("mask file"));
  // `extra` nested 160 000 levels deep: a stack overflow (exit 139) in the CLI and the app.
  std::string deep;
  for (int i = 0; i < 160000; ++i) deep += R"({"a":)";
  deep += "1" + std::string(160000, '}');
  EXPECT_THAT(error(R"({"format": "fslab.session.v1", )" + builtin + R"(, "extra": )" + deep + "}"),
              HasSubstr("bad.json: objects and arrays nested more than 256 levels deep (the limit), at extra.a.a"));
}

TEST_F(SessionTest, SavingIntoAMissingFolderNamesIt) {
  const fs::path path = dir_ / "nowhere" / "s.json";
  EXPECT_THAT(errorOf([&] { writeSession(path, fullSession()); }), HasSubstr("nowhere"));
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace fslab
