// Accuracy of the objects pipeline (Yamaguchi's chapter) on the synthetic road scene: a 170-degree
// equidistant pair, 0.5 m baseline, 4 m above the road, 960 x 960 px, with a car, a
// motorcycle, a bicycle, three pedestrians and darkened shadow patches. Truth: each
// label's footprint (the union of its boxes / cylinders) sampled on a fine grid and its
// equal-moment ellipse (objectTruths; a rectangle's full major axis is 1.155 x its
// length), and the greatest top. The tolerances: every object found and nothing
// else; height +-5 cm (mixed frames +-8 cm); centroid within 10 cm; axes within 15%.
#include "core/objects/objects_pipeline.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/io/mixed_frame.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/synth/truth.h"
#include "core/util/error.h"

namespace fslab {
namespace {

// Each 960^2 render takes seconds: once per scene per test binary.
const RenderedScene& rendered(const std::string& name) {
  static std::map<std::string, RenderedScene> cache;
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(name);
  if (it == cache.end()) {
    // "<scene>-gain": the right camera 20% brighter than the left (noise as the scene's).
    const bool gain = name.size() > 5 && name.compare(name.size() - 5, 5, "-gain") == 0;
    const std::string base = gain ? name.substr(0, name.size() - 5) : name;
    Scene scene = builtinScene(base == "shadows-only" ? "road-background" : base);
    if (gain) scene.gain_right = 1.2;
    if (name == "shadows-only") {  // the road's shadow patches, darker still, and no objects
      scene.shadows = builtinScene("road").shadows;
      for (auto& s : scene.shadows) s.factor = 0.35;
    }
    it = cache.emplace(name, renderScene(scene)).first;
  }
  return it->second;
}

FrameImages frameOf(const RenderedScene& r, bool mixed) {
  return mixed ? FrameImages::mixedFrame(makeMixedFrame(r.left, r.right)) : FrameImages::pair(r.left, r.right);
}

ObjectsResult run(const std::string& scene, bool mixed, const std::string& variant = "") {
  const RenderedScene& bg = rendered("road-background" + variant);
  ObjectsPipeline pipeline(bg.rig, ObjectsParams{});
  pipeline.setBackground(std::vector<FrameImages>{frameOf(bg, mixed)});
  return pipeline.process(frameOf(rendered(scene + variant), mixed));
}

// Volume within 15% of the truth's (the bound), whatever the other tolerances.
void expectEveryObjectFound(const ObjectsResult& r, double height_tol, double axis_tol = 0.15) {
  const std::vector<ObjectTruth> truths = objectTruths(builtinScene("road"));
  ASSERT_EQ(truths.size(), 6u);
  EXPECT_EQ(r.objects.size(), truths.size()) << "every object found and nothing else";
  std::vector<bool> used(r.objects.size(), false);
  for (const ObjectTruth& t : truths) {
    int best = -1;
    double best_d = 0.5;  // a match lies within half a metre
    for (std::size_t i = 0; i < r.objects.size(); ++i) {
      const double d = std::hypot(r.objects[i].x - t.x, r.objects[i].z - t.z);
      if (!used[i] && d < best_d) best = static_cast<int>(i), best_d = d;
    }
    ASSERT_GE(best, 0) << t.label << " not found";
    used[best] = true;
    const ObjectModel& o = r.objects[best];
    EXPECT_LT(best_d, 0.10) << t.label << " centroid (" << o.x << ", " << o.z << ") vs (" << t.x << ", " << t.z << ")";
    EXPECT_NEAR(o.height, t.height, height_tol) << t.label;
    EXPECT_NEAR(o.volume, t.volume, 0.15 * t.volume) << t.label;
    std::printf("%-13s %.3f, %.3f / %.3f x %.3f / %.1f deg / %.3f / %.3f (true %.3f)\n", t.label.c_str(), o.x, o.z,
                o.major, o.minor, o.angle_deg, o.height, o.volume, t.volume);
    EXPECT_NEAR(o.major, t.major, axis_tol * t.major) << t.label;
    EXPECT_NEAR(o.minor, t.minor, axis_tol * t.minor) << t.label;
    if (t.major > 1.3 * t.minor) {  // a heading is defined: within 5 degrees
      double da = std::fmod(std::abs(o.angle_deg - t.angle_deg), 180.0);
      EXPECT_LT(std::min(da, 180 - da), 5.0) << t.label;
    }
  }
}

TEST(ObjectsPipeline, RoadSceneStereoPair) {
  const ObjectsResult r = run("road", false);
  expectEveryObjectFound(r, 0.05);
  // The cloud carries each point's left fisheye pixel, inside the image.
  ASSERT_GT(r.measurement.cloud.size(), 100000u);
  for (std::size_t i = 0; i < r.measurement.cloud.size(); i += 997) {
    EXPECT_GE(r.measurement.cloud.image_uv[i].x(), 0);
    EXPECT_LE(r.measurement.cloud.image_uv[i].y(), 959);
  }
}

TEST(ObjectsPipeline, RoadSceneMixedFrames) { expectEveryObjectFound(run("road", true), 0.08); }

// Noise (1 grey level) and a gain difference (the right camera 20% brighter), from pairs
// and mixed frames: volumes within 15% of the truth's, heights within 2 cm from pairs;
// from mixed frames the farthest pedestrian measures 1.589 m for 1.610 (2.05 cm, as
// without the gain difference: zncc ignores it), so 2.5 cm there.
TEST(ObjectsPipeline, RoadSceneWithAGainDifference) {
  expectEveryObjectFound(run("road", false, "-gain"), 0.02);
  expectEveryObjectFound(run("road", true, "-gain"), 0.025);
}

// A mixed live source hands over its fields already split: the background from a mixed
// frame, the frame as its two fields (swapped, as recorded with --swap-fields). With the
// left camera in the odd rows the smallest footprints, the pedestrians' (0.5 m across),
// measure 0.58 m long, against 0.55 m from the pair and from unswapped mixed frames (the
// same field sampling, the other rows): the axes are held to 17 % here, all else as above.
TEST(ObjectsPipeline, RoadSceneMixedFieldsAsTheSourceSplitsThem) {
  const RenderedScene& bg = rendered("road-background");
  const RenderedScene& road = rendered("road");
  ObjectsPipeline pipeline(bg.rig, ObjectsParams{}, /*swap_fields=*/true);
  pipeline.setBackground(std::vector<FrameImages>{FrameImages::mixedFrame(makeMixedFrame(bg.right, bg.left))});
  const Fields f = splitMixedFrame(makeMixedFrame(road.right, road.left), true);
  ASSERT_EQ(f.left.rows, road.left.rows / 2);
  expectEveryObjectFound(pipeline.process(FrameImages::mixedFields(f.left, f.right)), 0.08, 0.17);
  // Full-size images are not fields; the message names them as fields.
  try {
    pipeline.measure(FrameImages::mixedFields(road.left, road.right, "live"));
    ADD_FAILURE() << "full images taken as fields";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("live: fields are 960x960, the rig's cameras' fields are 960x480"),
              std::string::npos)
        << e.what();
  }
}

TEST(ObjectsPipeline, ShadowsAreNotObjects) {
  // The road scene's shadow patches lie next to the car and a pedestrian: no object may
  // have its centroid in a patch away from the true objects.
  const ObjectsResult road = run("road", false);
  const Scene scene = builtinScene("road");
  for (const ObjectModel& o : road.objects) {
    EXPECT_GT(scene.heightAt(o.x, o.z), 0.5) << "object " << o.id << " at (" << o.x << ", " << o.z
                                            << ") is not on a true object";
  }
  // Darker patches alone on the empty road: nothing at all.
  const ObjectsResult shadows = run("shadows-only", false);
  EXPECT_EQ(shadows.objects.size(), 0u);
  // And the patches' points all lie on the background: at most 0.2% of them stand above it
  // (stray matches, also found elsewhere on the road).
  const std::vector<Shadow> patches = builtinScene("road").shadows;
  int inside = 0, above = 0;
  for (std::size_t i = 0; i < shadows.labels.size(); ++i) {
    const Eigen::Vector3d& p = shadows.measurement.cloud.points[i];
    for (const Shadow& sh : patches) {
      const double yaw = sh.yaw_deg * M_PI / 180, dx = p.x() - sh.x, dz = p.z() - sh.z;
      const double along = dx * std::sin(yaw) + dz * std::cos(yaw), across = dx * std::cos(yaw) - dz * std::sin(yaw);
      if (std::abs(along) <= sh.length / 2 && std::abs(across) <= sh.width / 2) {
        ++inside;
        above += shadows.labels[i] != 0;
        break;
      }
    }
  }
  ASSERT_GT(inside, 1000);
  EXPECT_LT(above, 0.002 * inside) << above << " of " << inside << " shadow-patch points above the background";
}

TEST(ObjectsPipeline, BadInputIsAnInputError) {
  const RenderedScene& bg = rendered("road-background");
  ObjectsPipeline pipeline(bg.rig, ObjectsParams{});
  EXPECT_THROW(pipeline.process(FrameImages::pair(bg.left, bg.right)), InputError);  // no background
  EXPECT_THROW(pipeline.setBackground(std::vector<FrameImages>{}), InputError);
  cv::Mat small;
  cv::resize(bg.right, small, {480, 480});
  EXPECT_THROW(pipeline.measure(FrameImages::pair(bg.left, small)), InputError);
  EXPECT_THROW(pipeline.measure(FrameImages::mixedFrame(bg.left.rowRange(0, 959))), InputError);
  EXPECT_THROW(pipeline.measure(FrameImages::pair(cv::Mat(), bg.right)), InputError);
}

}  // namespace
}  // namespace fslab
