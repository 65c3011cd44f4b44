// Scene truth (heightAt, object summaries, truth.json's grid) against hand-computed values,
// and the scene file's strictness.
#include "core/synth/scene.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/synth/truth.h"
#include "core/util/error.h"

namespace fslab {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string errorOf(const nlohmann::json& j) {
  try {
    sceneFromJson(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneHeight, BoxTopsRampsCylindersAndFloor) {
  Scene s;
  s.boxes = {{1.0, 2.0, 0.4, 0.2, 0.15, 0.0, "a"}};
  s.ramps = {{-1.0, 0.0, 0.3, 0.5, 0.10, 0.0, "r"}};
  s.cylinders = {{0.0, -1.0, 0.1, 0.12, "c"}};
  EXPECT_DOUBLE_EQ(s.heightAt(1.0, 2.0), 0.15);
  EXPECT_DOUBLE_EQ(s.heightAt(1.19, 2.09), 0.15);  // width is along X, length along Z
  EXPECT_DOUBLE_EQ(s.heightAt(1.0, 2.11), 0.0);
  EXPECT_DOUBLE_EQ(s.heightAt(1.21, 2.0), 0.0);
  // Ramp rises from its start (z = -0.25) to its end (z = +0.25) along +Z.
  EXPECT_NEAR(s.heightAt(-1.0, 0.0), 0.05, 1e-12);
  EXPECT_NEAR(s.heightAt(-1.0, -0.2), 0.01, 1e-12);
  EXPECT_NEAR(s.heightAt(-1.1, 0.2), 0.09, 1e-12);
  EXPECT_DOUBLE_EQ(s.heightAt(-1.0, 0.26), 0.0);
  EXPECT_DOUBLE_EQ(s.heightAt(0.07, -1.07), 0.12);  // r = 0.099
  EXPECT_DOUBLE_EQ(s.heightAt(0.08, -1.08), 0.0);   // r = 0.113
  EXPECT_DOUBLE_EQ(s.heightAt(5.0, 5.0), 0.0);
}

TEST(SceneHeight, YawedBoxCorners) {
  Scene s;
  const double yaw = 30.0;
  s.boxes = {{0.0, 0.0, 0.2, 0.4, 0.08, yaw, ""}};
  const double a = yaw * kPi / 180;
  const Eigen::Vector2d length_axis(std::sin(a), std::cos(a)), width_axis(std::cos(a), -std::sin(a));
  // Just inside and just outside each corner of the rotated footprint.
  for (int sl : {-1, 1}) {
    for (int sw : {-1, 1}) {
      const Eigen::Vector2d in = 0.99 * (sl * 0.2 * length_axis + sw * 0.1 * width_axis);
      const Eigen::Vector2d out = 1.02 * (sl * 0.2 * length_axis + sw * 0.1 * width_axis);
      EXPECT_DOUBLE_EQ(s.heightAt(in.x(), in.y()), 0.08);
      EXPECT_DOUBLE_EQ(s.heightAt(out.x(), out.y()), 0.0);
    }
  }
  // Inside the axis-aligned bounding box but outside the rotated rectangle.
  EXPECT_DOUBLE_EQ(s.heightAt(0.15, -0.15), 0.0);
}

TEST(SceneHeight, OverlappingPrimitivesTakeTheMaximum) {
  const Scene road = builtinScene("road");
  // Car: body 0.75 m, cabin 1.2 m on top of it (Yamaguchi's chapter, Table 1: 120 cm).
  EXPECT_DOUBLE_EQ(road.heightAt(-2.2, 0.8), 1.2);
  EXPECT_DOUBLE_EQ(road.heightAt(-2.2, 2.8), 0.75);
  EXPECT_DOUBLE_EQ(road.heightAt(2.2, 1.2), 1.70);
  EXPECT_DOUBLE_EQ(road.heightAt(0.0, 0.0), 0.0);
  const Scene bg = builtinScene("road-background");
  EXPECT_DOUBLE_EQ(bg.heightAt(-2.2, 0.8), 0.0);
  EXPECT_TRUE(bg.shadows.empty());
}

TEST(SceneBuiltin, FloorSceneFollowsTheFloorPaper) {
  const Scene s = builtinScene("floor");
  ASSERT_EQ(s.rig.cameras.size(), 2u);
  const RigCamera& l = s.rig.left();
  const RigCamera& r = s.rig.right();
  EXPECT_EQ(l.width, 1536);
  EXPECT_NEAR(l.model.fx, 411.0, 0.5);
  EXPECT_DOUBLE_EQ(l.model.max_fov_deg, 214.0);
  EXPECT_NEAR((l.pose->position - r.pose->position).norm(), 0.153, 0.002);
  // In the left camera's frame the right camera lies toward +x (spec, "Conventions").
  EXPECT_GT(l.pose->camFromWorld(r.pose->position).x(), 0.15);
  // Looking along +Z, tilted down; image right = world -X.
  const Eigen::Vector3d axis = l.pose->rayToWorld(Eigen::Vector3d::UnitZ());
  EXPECT_GT(axis.z(), 0.95);
  EXPECT_LT(axis.y(), -0.1);
  EXPECT_LT(l.pose->rayToWorld(Eigen::Vector3d::UnitX()).x(), -0.99);
  // Every object lies inside the floor-plane rectification paper's target area: X in [-1.2, 0.4], Z in [-2, 0].
  for (const ObjectTruth& t : objectTruths(s)) {
    EXPECT_GT(t.x - t.major / 2, -1.2) << t.label;
    EXPECT_LT(t.x + t.major / 2, 0.4) << t.label;
    EXPECT_GT(t.z, -2.0) << t.label;
    EXPECT_LT(t.z, 0.0) << t.label;
    EXPECT_GE(t.height, 0.05) << t.label;
    EXPECT_LE(t.height, 0.15) << t.label;
  }
  EXPECT_GE(s.markers.size(), 10u);
  EXPECT_EQ(s.landmarks().landmarks.size(), s.markers.size());
  EXPECT_EQ(s.landmarks().landmarks[0].marker->dictionary, "DICT_4X4_50");
  EXPECT_EQ(rigParts(s).size(), 1u);
}

TEST(SceneBuiltin, UnknownNameThrows) {
  EXPECT_THROW(builtinScene("flor"), InputError);
  EXPECT_EQ(builtinSceneNames().size(), 3u);
}

TEST(SceneTruth, ObjectSummariesMatchFootprintMoments) {
  const Scene s = builtinScene("floor");
  const auto truths = objectTruths(s);
  auto find = [&](const std::string& label) {
    for (const ObjectTruth& t : truths) {
      if (t.label == label) return t;
    }
    ADD_FAILURE() << label;
    return ObjectTruth{};
  };
  // A uniform rectangle of side L has variance L^2 / 12; full axis = 4 sqrt(var).
  const ObjectTruth a = find("box-a");  // 0.30 (X) x 0.25 (Z)
  EXPECT_NEAR(a.x, -0.90, 1e-3);
  EXPECT_NEAR(a.z, -1.40, 1e-3);
  EXPECT_NEAR(a.major, 4 * 0.30 / std::sqrt(12.0), 2e-3);
  EXPECT_NEAR(a.minor, 4 * 0.25 / std::sqrt(12.0), 2e-3);
  EXPECT_NEAR(std::abs(a.angle_deg), 90.0, 0.5);
  EXPECT_NEAR(a.area, 0.075, 1e-3);
  const ObjectTruth b = find("box-b-yawed");  // length 0.35 along heading 30 deg
  EXPECT_NEAR(b.angle_deg, 30.0, 0.5);
  EXPECT_NEAR(b.major, 4 * 0.35 / std::sqrt(12.0), 2e-3);
  const ObjectTruth c = find("cylinder");  // disc: variance r^2 / 4, full axis 2 r
  EXPECT_NEAR(c.major, 0.24, 2e-3);
  EXPECT_NEAR(c.minor, 0.24, 2e-3);
  EXPECT_NEAR(c.area, kPi * 0.12 * 0.12, 1e-3);
  const ObjectTruth ramp = find("ramp");
  EXPECT_DOUBLE_EQ(ramp.height, 0.10);
  EXPECT_NEAR(a.volume, 0.30 * 0.25 * 0.15, 1e-4);
  EXPECT_NEAR(ramp.volume, 0.35 * 0.50 * 0.10 / 2, 1e-4);  // a wedge

  const auto road = objectTruths(builtinScene("road"));
  ASSERT_FALSE(road.empty());
  EXPECT_EQ(road[0].label, "car");  // body and cabin make one object
  EXPECT_DOUBLE_EQ(road[0].height, 1.2);
  EXPECT_NEAR(road[0].area, 1.7 * 4.2, 0.01);
  // Volume: the body, and the cabin above it (1.5 x 2.2, from 0.75 to 1.2 m).
  EXPECT_NEAR(road[0].volume, 1.7 * 4.2 * 0.75 + 1.5 * 2.2 * 0.45, 0.01);
  EXPECT_NEAR(road[3].volume, kPi * 0.25 * 0.25 * 1.70, 1e-3);  // pedestrian-1: pi r^2 h
  EXPECT_NEAR(road[0].angle_deg, 0.0, 0.5);
}

TEST(SceneTruth, HeightGridSamplesHeightAtCellCentres) {
  const Scene s = builtinScene("floor");
  const nlohmann::json t = truthToJson(s);
  EXPECT_EQ(t["format"], "fslab.synth-truth.v1");
  const auto& g = t["height_grid"];
  ASSERT_EQ(g["cols"].get<int>(), 80);
  ASSERT_EQ(g["rows"].get<int>(), 100);
  const double x0 = g["x_min"], z0 = g["z_min"], cell = g["cell"];
  EXPECT_NEAR(x0, -1.2, 1e-12);
  EXPECT_NEAR(z0, -2.0, 1e-12);
  int raised = 0;
  for (int r = 0; r < 100; ++r) {
    for (int c = 0; c < 80; ++c) {
      const double h = g["heights"][r][c];
      EXPECT_NEAR(h, s.heightAt(x0 + (c + 0.5) * cell, z0 + (r + 0.5) * cell), 1e-6);
      raised += h > 0;
    }
  }
  // The objects cover some, not most, of the area: plenty of flat floor.
  EXPECT_GT(raised, 400);
  EXPECT_LT(raised, 2400);
  EXPECT_EQ(t["poses"]["left"]["orientation"].size(), 4u);
  EXPECT_EQ(t["objects"].size(), s.boxes.size() + s.cylinders.size() + s.ramps.size());
}

TEST(SceneJson, RoundTripKeepsEveryField) {
  for (const std::string& name : builtinSceneNames()) {
    Scene s = builtinScene(name);
    s.gain_right = 1.15;
    s.noise_sigma = 2.5;
    s.supersample = 3;
    const Scene back = sceneFromJson(sceneToJson(s));
    EXPECT_EQ(sceneToJson(back), sceneToJson(s)) << name;
    EXPECT_EQ(back.name, name);
    EXPECT_EQ(back.boxes.size(), s.boxes.size());
    EXPECT_DOUBLE_EQ(back.gain_right, 1.15);
    EXPECT_EQ(back.supersample, 3);
    EXPECT_EQ(back.rig_in_view, s.rig_in_view);
    if (!s.boxes.empty()) { EXPECT_EQ(back.boxes[0].label, s.boxes[0].label); }
    EXPECT_TRUE(back.rig.left().pose->orientation.isApprox(s.rig.left().pose->orientation, 1e-12));
  }
}

TEST(SceneJson, StrictErrorsNameTheKey) {
  const nlohmann::json good = sceneToJson(builtinScene("floor"));
  nlohmann::json j = good;
  j["boxes"][0]["hieght"] = 0.1;
  EXPECT_NE(errorOf(j).find("boxes[0]: unknown key 'hieght'"), std::string::npos) << errorOf(j);
  j = good;
  j["boxes"][1]["height"] = -0.1;
  EXPECT_NE(errorOf(j).find("boxes[1].height: must be > 0"), std::string::npos) << errorOf(j);
  j = good;
  j["cylinders"][0]["radius"] = "wide";
  EXPECT_NE(errorOf(j).find("cylinders[0].radius: must be a number"), std::string::npos) << errorOf(j);
  j = good;
  j.erase("format");
  EXPECT_NE(errorOf(j).find("format: missing"), std::string::npos) << errorOf(j);
  j = good;
  j["markers"][3]["aruco_id"] = 60;
  EXPECT_NE(errorOf(j).find("markers[3].aruco_id"), std::string::npos) << errorOf(j);
  j = good;
  j["rig"]["cameras"][1]["model"]["fx"] = -1.0;
  EXPECT_NE(errorOf(j).find("rig.cameras[1].model.fx"), std::string::npos) << errorOf(j);
  j = good;
  j["texture"] = 1;
  EXPECT_NE(errorOf(j).find("unknown key 'texture'"), std::string::npos) << errorOf(j);
  j = good;
  j["shadows"] = {{{"x", 0}, {"z", 0}, {"width", 1}, {"length", 1}, {"factor", 1.5}}};
  EXPECT_NE(errorOf(j).find("shadows[0].factor: must be in [0, 1]"), std::string::npos) << errorOf(j);
}

// Image sizes beyond the limits (core/util/limits.h) are refused by their key, for a
// scene read from a file and for one built in code.
TEST(SceneJson, HugeImagesAreRefusedByTheirKey) {
  nlohmann::json j = sceneToJson(builtinScene("floor"));
  j["rig"]["cameras"][1]["image_size"] = {12000, 12000};
  EXPECT_EQ(errorOf(j), "rig.cameras[1].image_size: 12000x12000 px = 144000000 pixels, more than the limit of "
                        "100000000");
  Scene s = builtinScene("floor");
  s.rig.cameras[0].width = 40000;
  try {
    s.validate();
    ADD_FAILURE() << "accepted a 40000 px wide image";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "rig.cameras[0].image_size: 40000x1536 px: more than the limit of 32768 px a side");
  }
}

}  // namespace
}  // namespace fslab
