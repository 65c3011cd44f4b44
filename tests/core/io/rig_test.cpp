#include "core/io/rig.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/input_error.h"

#include "core/io/json_reader.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

const fs::path kData = fs::path(FSLAB_TEST_DATA_DIR) / "io";

using fslab::testing::errorOf;

// The spec's example rig (tests/data/io/rig_example.json) as JSON.
json exampleRig() { return parseJsonFile(kData / "rig_example.json"); }

// A valid model of every type, with values of the size real calibrations have.
CameraModel exampleModel(ModelType type) {
  CameraModel m;
  m.type = type;
  m.fx = 407.7;
  m.fy = 408.1;
  m.cx = 767.5;
  m.cy = 766.25;
  m.max_fov_deg = 190;
  switch (type) {
    case ModelType::kEquidistant:
    case ModelType::kEquisolid:
    case ModelType::kStereographic:
      m.max_fov_deg = 214;
      break;
    case ModelType::kOrthographic:
      m.max_fov_deg = 170;
      break;
    case ModelType::kPolynomial:
      m.coeffs = {1.0, -0.02, 0.001};
      break;
    case ModelType::kKannalaBrandt:
      m.coeffs = {-0.0041, 0.0192, -0.0218, 0.0072};
      break;
    case ModelType::kDoubleSphere:
      m.fx = 156.8;
      m.fy = 156.7;
      m.xi = -0.27;
      m.alpha = 0.56;
      break;
    case ModelType::kEucm:
      m.alpha = 0.61;
      m.beta = 1.07;
      break;
    case ModelType::kMei:
      m.fx = 1200.3;
      m.fy = 1199.8;
      m.xi = 1.21;
      m.coeffs = {-0.12, 0.031, 0.0005, -0.0002};
      m.max_fov_deg = 185;
      break;
    case ModelType::kOcam:  // tests/data/ocamcalib_fisheye_sample
      m.fx = m.fy = 1;
      m.cx = 505.480427;
      m.cy = 381.777786;
      m.pol = {-5.517655e+002, 0.0, 8.372454e-004, -6.474789e-007, 1.235631e-009};
      m.invpol = {730.949123, 315.876984, -177.960849, -352.468231,
                  -678.144608, -615.917273, -262.086205, -42.961956};
      m.c = 1.0;
      m.d = 0.0;
      m.e = 0.0;
      break;
  }
  return m;
}

void expectSameModel(const CameraModel& a, const CameraModel& b) {
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.fy, b.fy);
  EXPECT_EQ(a.cx, b.cx);
  EXPECT_EQ(a.cy, b.cy);
  EXPECT_EQ(a.max_fov_deg, b.max_fov_deg);
  EXPECT_EQ(a.coeffs, b.coeffs);
  EXPECT_EQ(a.xi, b.xi);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.beta, b.beta);
  EXPECT_EQ(a.pol, b.pol);
  EXPECT_EQ(a.invpol, b.invpol);
  EXPECT_EQ(a.c, b.c);
  EXPECT_EQ(a.d, b.d);
  EXPECT_EQ(a.e, b.e);
}

TEST(RigFile, ReadsTheSpecExample) {
  const Rig rig = readRig(kData / "rig_example.json");
  ASSERT_EQ(rig.cameras.size(), 2u);
  const RigCamera& left = rig.left();
  EXPECT_EQ(left.width, 1536);
  EXPECT_EQ(left.height, 1536);
  EXPECT_EQ(left.model.type, ModelType::kEquidistant);
  EXPECT_EQ(left.model.fx, 407.7);
  EXPECT_EQ(left.model.cx, 767.5);
  EXPECT_EQ(left.model.max_fov_deg, 214);
  ASSERT_TRUE(left.pose.has_value());
  EXPECT_EQ(left.pose->position, Eigen::Vector3d(-0.243, 1.205, -1.839));
  // [0, 0, 0, 1] is w = 0, z = 1: 180 degrees about Z. Image right (+x) is world -X,
  // image down (+y) is world -Y, the optical axis stays +Z (spec, "Rig file").
  EXPECT_EQ(left.pose->orientation.w(), 0.0);
  EXPECT_EQ(left.pose->orientation.z(), 1.0);
  EXPECT_TRUE(left.pose->rayToWorld(Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(left.pose->rayToWorld(Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(left.pose->rayToWorld(Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ()));
  // The mask: loaded, binary, white in the image circle, black on the tripod leg.
  EXPECT_EQ(left.mask_path, "left-mask.png");
  ASSERT_EQ(left.mask.type(), CV_8UC1);
  ASSERT_EQ(left.mask.size(), cv::Size(1536, 1536));
  EXPECT_EQ(left.mask.at<uchar>(767, 767), 255);
  EXPECT_EQ(left.mask.at<uchar>(1300, 767), 0);
  EXPECT_EQ(left.mask.at<uchar>(0, 0), 0);
  EXPECT_EQ(cv::countNonZero((left.mask != 0) & (left.mask != 255)), 0);

  const RigCamera& right = rig.right();
  EXPECT_TRUE(right.mask.empty());
  EXPECT_EQ(right.extra["serial"], "Aravis-Fake-GV02");
  EXPECT_EQ(rig.extra["site"], "lab bench");
  // In the left camera's frame the right camera's centre lies toward +x (spec).
  EXPECT_GT(left.pose->camFromWorld(right.pose->position).x(), 0.0);
}

TEST(RigFile, WithoutMaskLoading) {
  json j = exampleRig();
  j["cameras"][0]["mask"] = "not-there.png";
  const Rig rig = rigFromJson(j, kData, /*load_masks=*/false);
  EXPECT_EQ(rig.cameras[0].mask_path, "not-there.png");
  EXPECT_TRUE(rig.cameras[0].mask.empty());
}

// ---- bad input: each case names the key path ----

struct BadRig {
  const char* what;
  std::function<void(json&)> edit;
  const char* expected;  // the message starts with this
};

class RigBadInput : public ::testing::TestWithParam<BadRig> {};

TEST_P(RigBadInput, NamesTheKeyPath) {
  json j = exampleRig();
  GetParam().edit(j);
  const std::string msg = errorOf([&] { rigFromJson(j, kData); });
  EXPECT_THAT(msg, ::testing::StartsWith(GetParam().expected)) << GetParam().what;
}

const double kNan = std::numeric_limits<double>::quiet_NaN();

INSTANTIATE_TEST_SUITE_P(
    Cases, RigBadInput,
    ::testing::Values(
        BadRig{"missing format", [](json& j) { j.erase("format"); }, "format: missing"},
        BadRig{"wrong format", [](json& j) { j["format"] = "fslab.rig.v0"; },
               "format: expected 'fslab.rig.v1', got 'fslab.rig.v0'"},
        BadRig{"unknown top-level key", [](json& j) { j["camera"] = 1; },
               "top level: unknown key 'camera'"},
        BadRig{"cameras not an array", [](json& j) { j["cameras"] = json::object(); },
               "cameras: must be an array, got object"},
        BadRig{"no camera", [](json& j) { j["cameras"] = json::array(); },
               "cameras: must hold at least one camera"},
        BadRig{"missing name", [](json& j) { j["cameras"][1].erase("name"); }, "cameras[1].name: missing"},
        BadRig{"duplicate name", [](json& j) { j["cameras"][1]["name"] = "left"; },
               "cameras[1].name: duplicate camera name 'left' (also cameras[0])"},
        BadRig{"unknown camera key", [](json& j) { j["cameras"][0]["masks"] = "x.png"; },
               "cameras[0]: unknown key 'masks'"},
        BadRig{"unknown model", [](json& j) { j["cameras"][0]["model"]["type"] = "fisheye"; },
               "cameras[0].model.type: unknown model 'fisheye' (known: equidistant, equisolid, "
               "stereographic, orthographic, polynomial, kannala_brandt, double_sphere, eucm, mei, ocam)"},
        BadRig{"key of another model", [](json& j) { j["cameras"][1]["model"]["xi"] = 0.5; },
               "cameras[1].model: unknown key 'xi'"},
        BadRig{"fx a string", [](json& j) { j["cameras"][1]["model"]["fx"] = "407.7"; },
               "cameras[1].model.fx: must be a number, got string"},
        BadRig{"fx NaN", [](json& j) { j["cameras"][1]["model"]["fx"] = kNan; },
               "cameras[1].model.fx: must be a finite number, got nan"},
        BadRig{"fx negative", [](json& j) { j["cameras"][1]["model"]["fx"] = -407.7; },
               "cameras[1].model.fx: "},
        BadRig{"missing max_fov_deg", [](json& j) { j["cameras"][0]["model"].erase("max_fov_deg"); },
               "cameras[0].model.max_fov_deg: missing"},
        BadRig{"kannala_brandt with 3 coeffs",
               [](json& j) {
                 j["cameras"][0]["model"]["type"] = "kannala_brandt";
                 j["cameras"][0]["model"]["coeffs"] = {0.1, 0.01, 0.001};
               },
               "cameras[0].model.coeffs: must be an array of 4 numbers, got 3 values"},
        BadRig{"polynomial with 10 coeffs",
               [](json& j) {
                 j["cameras"][0]["model"]["type"] = "polynomial";
                 j["cameras"][0]["model"]["coeffs"] = std::vector<double>(10, 0.0);
               },
               "cameras[0].model.coeffs: polynomial needs 1 to 9 values"},
        BadRig{"image_size of 3", [](json& j) { j["cameras"][0]["image_size"] = {1536, 1536, 3}; },
               "cameras[0].image_size: must be an array of 2 numbers, got 3 values"},
        BadRig{"image_size zero", [](json& j) { j["cameras"][0]["image_size"] = {0, 1536}; },
               "cameras[0].image_size: must be [width, height] > 0"},
        BadRig{"image_size fractional", [](json& j) { j["cameras"][0]["image_size"] = {1536, 1535.5}; },
               "cameras[0].image_size[1]: must be an integer, got 1535.5"},
        BadRig{"zero quaternion",
               [](json& j) { j["cameras"][0]["pose"]["orientation"] = {0.0, 0.0, 0.0, 0.0}; },
               "cameras[0].pose.orientation: zero quaternion"},
        BadRig{"non-unit quaternion",
               [](json& j) { j["cameras"][1]["pose"]["orientation"] = {0.0, 0.0, 0.0, 0.83}; },
               "cameras[1].pose.orientation: not a unit quaternion (norm 0.83"},
        BadRig{"quaternion of 3",
               [](json& j) { j["cameras"][1]["pose"]["orientation"] = {0.0, 0.0, 1.0}; },
               "cameras[1].pose.orientation: must be an array of 4 numbers, got 3 values"},
        BadRig{"position with NaN",
               [](json& j) { j["cameras"][1]["pose"]["position"] = {0.0, kNan, 1.0}; },
               "cameras[1].pose.position[1]: must be a finite number, got nan"},
        BadRig{"missing position", [](json& j) { j["cameras"][1]["pose"].erase("position"); },
               "cameras[1].pose.position: missing"},
        BadRig{"unknown pose key", [](json& j) { j["cameras"][1]["pose"]["rotation"] = 1; },
               "cameras[1].pose: unknown key 'rotation'"},
        BadRig{"extra not an object", [](json& j) { j["cameras"][1]["extra"] = "note"; },
               "cameras[1].extra: must be an object, got string"},
        BadRig{"mask not a string", [](json& j) { j["cameras"][0]["mask"] = 1; },
               "cameras[0].mask: must be a string, got number"}));

TEST(RigFile, QuaternionWithinToleranceIsNormalised) {
  json j = exampleRig();
  j["cameras"][0]["pose"]["orientation"] = {0.0, 0.0, 0.0, 1.0005};
  const Rig rig = rigFromJson(j, kData);
  EXPECT_NEAR(rig.cameras[0].pose->orientation.norm(), 1.0, 1e-15);
  EXPECT_NEAR(rig.cameras[0].pose->orientation.z(), 1.0, 1e-15);
  j["cameras"][0]["pose"]["orientation"] = {0.0, 0.0, 0.0, 1.0011};
  EXPECT_THAT(errorOf([&] { rigFromJson(j, kData); }), HasSubstr("not a unit quaternion (norm 1.0011"));
}

TEST(RigFile, BadFilesNameTheFileAndKeyPath) {
  const fs::path bad = kData / "bad";
  EXPECT_THAT(errorOf([&] { readRig(bad / "rig_truncated.json"); }),
              HasSubstr((bad / "rig_truncated.json").string() +
                        ": not valid JSON: syntax error while parsing object - unexpected end of "
                        "input; expected '}' at line 5"));
  EXPECT_EQ(errorOf([&] { readRig(bad / "rig_wrong_format.json"); }),
            (bad / "rig_wrong_format.json").string() +
                ": format: expected 'fslab.rig.v1', got 'fslab.rig.v2'");
  EXPECT_THAT(errorOf([&] { readRig(bad / "rig_overflow.json"); }),
              HasSubstr("rig_overflow.json: not valid JSON: number overflow parsing '1e999' at line 3"));
  EXPECT_EQ(errorOf([&] { readRig(bad / "rig_duplicate_key.json"); }),
            (bad / "rig_duplicate_key.json").string() +
                ": cameras[0].model.fx: key appears twice in one object");
  EXPECT_EQ(errorOf([&] { readRig(bad / "rig_missing_mask.json"); }),
            (bad / "rig_missing_mask.json").string() + ": cameras[0].mask: mask file '" +
                (bad / "no-such-mask.png").string() + "' does not exist");
  // cameras[0] is 64x48 like the mask; cameras[1] is 48x64.
  EXPECT_EQ(errorOf([&] { readRig(bad / "rig_mask_wrong_size.json"); }),
            (bad / "rig_mask_wrong_size.json").string() + ": cameras[1].mask: mask file '" +
                (bad / "mask-64x48.png").string() + "' is 64x48 px, image_size is 48x64");
}

TEST(RigFile, MaskThatIsNotAnImage) {
  const fs::path dir = fs::path(FSLAB_BINARY_DIR) / "io_rig_test";
  fs::create_directories(dir);
  writeFileAtomic(dir / "mask.png", "this is not a PNG");
  json j = exampleRig();
  j["cameras"][0]["mask"] = "mask.png";
  EXPECT_EQ(errorOf([&] { rigFromJson(j, dir); }),
            "cameras[0].mask: mask file '" + (dir / "mask.png").string() + "' cannot be read as an image");
}

TEST(RigFile, StereoAccessorsNameTheMissingCamera) {
  json j = exampleRig();
  j["cameras"][1]["name"] = "cam1";
  const Rig rig = rigFromJson(j, kData);
  EXPECT_EQ(rig.left().name, "left");
  EXPECT_EQ(errorOf([&] { rig.right(); }),
            "cameras: no camera named 'right' (a stereo rig has cameras 'left' and 'right'; "
            "this rig has 'left', 'cam1')");
  EXPECT_EQ(rig.find("cam1"), &rig.cameras[1]);
  EXPECT_EQ(rig.find("right"), nullptr);
}

// ---- round trips: write -> read -> equal, for every model type ----

TEST(RigFile, RoundTripEveryModelType) {
  const fs::path dir = fs::path(FSLAB_BINARY_DIR) / "io_rig_test";
  fs::create_directories(dir);
  Rig rig;
  for (ModelType type : allModelTypes()) {
    RigCamera cam;
    cam.name = std::string(modelTypeName(type)) + " cam";
    cam.width = 1536;
    cam.height = 1024;
    cam.model = exampleModel(type);
    if (rig.cameras.size() % 2 == 0) {
      Pose pose;
      pose.position = Eigen::Vector3d(-0.243, 1.205 + 0.1 * rig.cameras.size(), -1.839);
      pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 + 0.3 * rig.cameras.size(),
                                                              Eigen::Vector3d(0.3, -1, 0.2).normalized()));
      cam.pose = pose;
      cam.extra = {{"serial", cam.name}, {"gain", 1.0 / 3.0}, {"list", {1, 2, 3}}};
    }
    rig.cameras.push_back(cam);
  }
  rig.extra = {{"notes", "round trip"}, {"nested", {{"a", json::array()}, {"b", nullptr}}}};

  const fs::path file = dir / "rig_roundtrip.json";
  writeRig(file, rig);
  const Rig back = readRig(file);
  ASSERT_EQ(back.cameras.size(), rig.cameras.size());
  for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
    SCOPED_TRACE(rig.cameras[i].name);
    const RigCamera& a = rig.cameras[i];
    const RigCamera& b = back.cameras[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    expectSameModel(a.model, b.model);
    ASSERT_EQ(a.pose.has_value(), b.pose.has_value());
    if (a.pose) {
      EXPECT_EQ(a.pose->position, b.pose->position);
      EXPECT_EQ(a.pose->orientation.coeffs(), b.pose->orientation.coeffs());
    }
    EXPECT_EQ(a.extra, b.extra);
    EXPECT_TRUE(b.mask_path.empty());
  }
  EXPECT_EQ(back.extra, rig.extra);
  // And the JSON forms agree.
  EXPECT_EQ(rigToJson(back), rigToJson(rig));
}

TEST(RigFile, WrittenFileFollowsTheSpecLayout) {
  const Rig rig = readRig(kData / "rig_example.json");
  const json j = rigToJson(rig);
  EXPECT_EQ(j["format"], "fslab.rig.v1");
  EXPECT_EQ(j["cameras"][0]["mask"], "left-mask.png");
  EXPECT_EQ(j["cameras"][0]["pose"]["orientation"], (json{0.0, 0.0, 0.0, 1.0}));  // w first
  EXPECT_EQ(j["cameras"][0]["model"],
            (json{{"type", "equidistant"}, {"fx", 407.7}, {"fy", 407.7}, {"cx", 767.5},
                  {"cy", 767.5}, {"max_fov_deg", 214.0}}));
  EXPECT_FALSE(j["cameras"][1].contains("mask"));
  EXPECT_FALSE(j["cameras"][0].contains("extra"));
  // Writing keeps the mask path, so the rewritten rig reads back with its mask.
  const fs::path dir = fs::path(FSLAB_BINARY_DIR) / "io_rig_test";
  fs::create_directories(dir);
  fs::copy_file(kData / "left-mask.png", dir / "left-mask.png", fs::copy_options::overwrite_existing);
  const fs::path file = dir / "rig_example.rewritten.json";
  writeRig(file, rig);
  const Rig back = readRig(file);
  EXPECT_EQ(cv::countNonZero(back.left().mask != rig.left().mask), 0);
  EXPECT_EQ(rigToJson(back), j);
}

TEST(RigFile, WritingIsAtomic) {
  const fs::path file = fs::path(FSLAB_BINARY_DIR) / "no-such-folder" / "rig.json";
  EXPECT_THAT(errorOf([&] { writeRig(file, Rig{}); }), HasSubstr("does not exist"));
  EXPECT_FALSE(fs::exists(file));
}

TEST(CameraModelJson, EveryTypeHasExactlyItsKeys) {
  for (ModelType type : allModelTypes()) {
    SCOPED_TRACE(std::string(modelTypeName(type)));
    const json j = cameraModelToJson(exampleModel(type));
    expectSameModel(cameraModelFromJson(j, "m"), exampleModel(type));
    for (const auto& item : j.items()) {  // every key is required
      if (item.key() == "type") continue;
      json without = j;
      without.erase(item.key());
      EXPECT_EQ(errorOf([&] { cameraModelFromJson(without, "cameras[3].model"); }),
                "cameras[3].model." + item.key() + ": missing");
    }
  }
  EXPECT_EQ(cameraModelToJson(exampleModel(ModelType::kOcam)).size(), 11u);
  EXPECT_EQ(cameraModelToJson(exampleModel(ModelType::kMei)).size(), 8u);
}

// A rig whose `extra` is nested 160 000 levels deep crashed every reader (stack overflow,
// exit 139) when the tree was copied; it is refused naming the file, before it is built.
TEST(RigFile, DeeplyNestedExtraIsRefusedNamingTheFile) {
  const fs::path dir = fs::path(FSLAB_BINARY_DIR) / "io_rig_test_deep";
  fs::create_directories(dir);
  json rig = parseJsonFile(kData / "rig_example.json");
  rig["cameras"][0].erase("mask");
  rig.erase("extra");
  std::string text = rig.dump();
  std::string deep;
  for (int i = 0; i < 160000; ++i) deep += "{\"a\":";
  deep += "1" + std::string(160000, '}');
  text = text.substr(0, text.size() - 1) + ",\"extra\":" + deep + "}";
  writeFileAtomic(dir / "deep.json", text);
  EXPECT_THAT(errorOf([&] { readRig(dir / "deep.json"); }),
              ::testing::StartsWith((dir / "deep.json").string() +
                                    ": objects and arrays nested more than 256 levels deep (the limit), at extra.a.a"));
}

// image_size is held to the image limits (core/util/limits.h) like every image.
TEST(RigFile, ImageSizesBeyondTheLimitsAreRefused) {
  json rig = parseJsonFile(kData / "rig_example.json");
  rig["cameras"][1]["image_size"] = {100000, 100000};
  EXPECT_EQ(errorOf([&] { rigFromJson(rig, kData, false); }),
            "cameras[1].image_size: 100000x100000 px: more than the limit of 32768 px a side");
  rig["cameras"][1]["image_size"] = {20000, 20000};
  EXPECT_EQ(errorOf([&] { rigFromJson(rig, kData, false); }),
            "cameras[1].image_size: 20000x20000 px = 400000000 pixels, more than the limit of 100000000");
}

// A mask's size is read from its header: a small file that would decode to 0.9 GB is
// refused by its size before it is decoded.
TEST(RigFile, AMaskDecompressionBombIsRefusedBeforeDecoding) {
  const fs::path dir = fs::path(FSLAB_BINARY_DIR) / "io_rig_test_bomb";
  fs::create_directories(dir);
  cv::Mat small(48, 64, CV_8UC1, cv::Scalar(255));
  std::vector<uchar> png;
  cv::imencode(".png", small, png);
  std::string bytes(png.begin(), png.end());
  // Rewrite IHDR's size to 30000 x 30000 (and its CRC): the data stays 64 x 48.
  auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  bytes.replace(16, 8, be32(30000) + be32(30000));
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 12; i < 29; ++i) {
    c ^= static_cast<unsigned char>(bytes[i]);
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  bytes.replace(29, 4, be32(c ^ 0xFFFFFFFFu));
  writeFileAtomic(dir / "bomb.png", bytes);
  json rig = parseJsonFile(kData / "rig_example.json");
  rig["cameras"][0]["mask"] = "bomb.png";
  EXPECT_EQ(errorOf([&] { rigFromJson(rig, dir, true); }),
            "cameras[0].mask: mask file " + (dir / "bomb.png").string() +
                ": 30000x30000 px = 900000000 pixels, more than the limit of 100000000");
}

}  // namespace
}  // namespace fslab
