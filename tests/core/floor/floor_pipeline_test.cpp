// Accuracy of the floor pipeline on the synthetic floor scene (the floor-plane rectification paper's setup), with
// the figures issue 3 asks for. Errors are a sample's Y against the true height at its
// own (X, Z); "matched" is the share of samples (CSV rows) with a match; object-top
// figures leave out samples within 2 cm of an edge.
#include "core/floor/floor_pipeline.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/io/mixed_frame.h"
#include "core/pose/detect_and_refine.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/util/error.h"

namespace fslab {
namespace {

FloorParams paperParams() {
  FloorParams p;
  p.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
  return p;  // spec defaults: 20 mm, 0.2 m, patch 31, corr 50, sample 20, subpixel, ssd
}

// Renders are cached per variant name: each 1536^2 pair takes a few seconds.
const RenderedScene& rendered(const std::string& variant, const Scene& scene) {
  static std::map<std::string, RenderedScene> cache;
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(variant);
  if (it == cache.end()) it = cache.emplace(variant, renderScene(scene)).first;
  return it->second;
}

Scene floorScene() { return builtinScene("floor"); }

enum class Region { kFloor, kTop, kEdge };

// Flat floor, an object top, or within 2 cm of a height discontinuity.
Region classify(const Scene& scene, double x, double z) {
  const double h = scene.heightAt(x, z);
  for (int k = 0; k < 16; ++k) {
    const double a = k * M_PI / 8;
    for (double r : {0.01, 0.02}) {
      if (std::abs(scene.heightAt(x + r * std::cos(a), z + r * std::sin(a)) - h) > 0.006) return Region::kEdge;
    }
  }
  return h > 0.005 ? Region::kTop : Region::kFloor;
}

struct Stats {
  std::vector<double> top, floor;
  int samples = 0, matched = 0;
  double matchedShare() const { return samples ? double(matched) / samples : 0; }
  static double quantile(std::vector<double> v, double q) {
    if (v.empty()) return INFINITY;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
  }
};

Stats evaluate(const Scene& scene, const FloorResult& result) {
  Stats s;
  for (const FloorSample& fs : result.samples) {
    ++s.samples;
    if (!fs.valid) continue;
    ++s.matched;
    const double err = std::abs(fs.point.y() - scene.heightAt(fs.point.x(), fs.point.z()));
    switch (classify(scene, fs.point.x(), fs.point.z())) {
      case Region::kTop: s.top.push_back(err); break;
      case Region::kFloor: s.floor.push_back(err); break;
      case Region::kEdge: break;
    }
  }
  return s;
}

FloorResult runPipeline(const RenderedScene& r, const FloorParams& params, const Rig* rig = nullptr) {
  FloorPipeline pipeline;
  const Rig& use = rig ? *rig : r.rig;
  pipeline.configure(use.left(), use.right(), params);
  return pipeline.process(r.left, r.right);
}

// Issue 3's figures by default (m): object tops median and p90, flat floor p90, matched.
struct Limits {
  double top_median = 0.002, top_p90 = 0.005, floor_p90 = 0.002, matched = 0.78;
};

void expectPaperFigures(const Stats& s, const std::string& what, const Limits& limits = {}) {
  SCOPED_TRACE(what);
  ASSERT_GT(s.top.size(), 30u);
  ASSERT_GT(s.floor.size(), 200u);
  EXPECT_LE(Stats::quantile(s.top, 0.5), limits.top_median);
  EXPECT_LE(Stats::quantile(s.top, 0.9), limits.top_p90);
  EXPECT_LE(Stats::quantile(s.floor, 0.9), limits.floor_p90);
  EXPECT_GE(s.matchedShare(), limits.matched);
}

TEST(FloorPipeline, TruePosesSubpixel) {
  const Scene scene = floorScene();
  const FloorResult result = runPipeline(rendered("floor", scene), paperParams());
  const Stats s = evaluate(scene, result);
  std::printf("subpixel: %zu top, %zu floor samples; top median %.2f mm p90 %.2f mm; floor p90 %.2f mm; matched %.1f%%\n",
              s.top.size(), s.floor.size(), 1000 * Stats::quantile(s.top, 0.5), 1000 * Stats::quantile(s.top, 0.9),
              1000 * Stats::quantile(s.floor, 0.9), 100 * s.matchedShare());
  expectPaperFigures(s, "ssd, subpixel");
  EXPECT_NEAR(result.rect->psize(), 0.00259, 0.00002);
}

TEST(FloorPipeline, IntegerModeIsWithinHalfAResolution) {
  const Scene scene = floorScene();
  FloorParams params = paperParams();
  params.subpixel = false;
  const FloorResult result = runPipeline(rendered("floor", scene), params);
  for (const FloorSample& fs : result.samples)
    if (fs.valid) { ASSERT_EQ(fs.disparity, std::round(fs.disparity)); }
  const Stats s = evaluate(scene, result);
  EXPECT_LE(Stats::quantile(s.top, 0.9), params.height_resolution / 2 + 0.001);
  EXPECT_GE(s.matchedShare(), 0.78);
}

TEST(FloorPipeline, ZeroMeanCostsHoldWithGainDifference) {
  Scene scene = floorScene();
  scene.gain_right = 1.15;
  const RenderedScene& r = rendered("floor-gain", scene);
  for (MatchCost cost : {MatchCost::kZssd, MatchCost::kZncc}) {
    FloorParams params = paperParams();
    params.cost = cost;
    // zncc at its default. zssd removes the brightness offset but not the gain: a 15%
    // gain scales the patch's contrast, adding 0.15^2 x its variance (~35 grey levels^2
    // on this texture) to every cost, so its threshold is raised by that much.
    params.corr_thresh = cost == MatchCost::kZncc ? kZnccDefaultCorrThresh : 85.0;
    const Stats s = evaluate(scene, runPipeline(r, params));
    expectPaperFigures(s, std::string(matchCostName(cost)));
  }
}

TEST(FloorPipeline, DenseAndSampledAgree) {
  const Scene scene = floorScene();
  const RenderedScene& r = rendered("floor", scene);
  FloorPipeline pipeline;
  pipeline.configure(r.rig.left(), r.rig.right(), paperParams());
  const FloorResult sampled = pipeline.process(r.left, r.right);
  const FloorResult dense = pipeline.process(r.left, r.right, {.dense = true, .grid = true});
  EXPECT_EQ(dense.timings.maps_ms, 0.0);  // the maps were reused
  ASSERT_EQ(sampled.samples.size(), dense.samples.size());
  for (size_t i = 0; i < sampled.samples.size(); ++i) {
    ASSERT_EQ(sampled.samples[i].valid, dense.samples[i].valid);
    if (sampled.samples[i].valid) { ASSERT_EQ(sampled.samples[i].disparity, dense.samples[i].disparity); }
  }
  // The grid: cell means against the truth at the cell centre, on flat floor.
  ASSERT_TRUE(dense.grid);
  std::vector<double> errs;
  for (const HeightCell& c : dense.grid->cells) {
    if (c.count < 5) continue;
    if (classify(scene, c.center_xz.x(), c.center_xz.y()) != Region::kFloor) continue;
    errs.push_back(std::abs(c.mean));
  }
  ASSERT_GT(errs.size(), 1000u);
  EXPECT_LE(Stats::quantile(errs, 0.9), 0.002);
}

// A rig variant of the floor scene: Table 1 positions and a roll about the optical axis.
Scene posedScene(const Eigen::Vector3d& left, const Eigen::Vector3d& right, double roll_deg) {
  Scene scene = floorScene();
  for (RigCamera& cam : scene.rig.cameras) {
    cam.pose->position = cam.name == "left" ? left : right;
    cam.pose->orientation = cam.pose->orientation * Eigen::Quaterniond(Eigen::AngleAxisd(
                                                        roll_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  }
  return scene;
}

// Fig. 12: the same floor measured from three poses like Table 1 (the third rolled).
TEST(FloorPipeline, ThreePosesAgree) {
  const Scene scenes[3] = {
      floorScene(),
      posedScene({-0.240, 1.204, -1.626}, {-0.394, 1.212, -1.619}, 0.0),
      posedScene({-0.251, 1.209, -1.427}, {-0.404, 1.206, -1.422}, 3.0),
  };
  std::vector<HeightGrid> grids;
  for (int i = 0; i < 3; ++i) {
    const RenderedScene& r = rendered("floor-pose" + std::to_string(i + 1), scenes[i]);
    FloorPipeline pipeline;
    pipeline.configure(r.rig.left(), r.rig.right(), paperParams());
    grids.push_back(*pipeline.process(r.left, r.right, {.dense = true, .grid = true}).grid);
  }
  for (int other : {1, 2}) {
    double sq = 0;
    int n = 0;
    for (size_t k = 0; k < grids[0].cells.size(); ++k) {
      const HeightCell &a = grids[0].cells[k], &b = grids[other].cells[k];
      if (a.count < 5 || b.count < 5) continue;
      if (classify(scenes[0], a.center_xz.x(), a.center_xz.y()) == Region::kEdge) continue;
      sq += (a.mean - b.mean) * (a.mean - b.mean);
      ++n;
    }
    ASSERT_GT(n, 2000) << "pose " << other + 1;
    const double rms = std::sqrt(sq / n);
    std::printf("pose 1 vs pose %d: %d cells, RMS %.2f mm\n", other + 1, n, rms * 1000);
    EXPECT_LE(rms, 0.003) << "pose " << other + 1;
  }
}

// The same scene through other lens models, each with a 214-degree field of view.
TEST(FloorPipeline, OtherLensModels) {
  struct Lens {
    const char* name;
    ModelType type;
    double f;
    std::vector<double> coeffs;
  };
  const Lens lenses[] = {
      {"kannala_brandt", ModelType::kKannalaBrandt, 420.0, {-0.01, 0.001, 0.0, 0.0}},
      {"polynomial", ModelType::kPolynomial, 433.0, {1.0, 0.0, -0.02, 0.003}},
      {"equisolid", ModelType::kEquisolid, 477.0, {}},
  };
  for (const Lens& lens : lenses) {
    Scene scene = floorScene();
    for (RigCamera& cam : scene.rig.cameras) {
      cam.model.type = lens.type;
      cam.model.fx = cam.model.fy = lens.f;
      cam.model.coeffs = lens.coeffs;
      cam.model.validate();
    }
    const Stats s = evaluate(scene, runPipeline(rendered(std::string("floor-") + lens.name, scene), paperParams()));
    expectPaperFigures(s, lens.name);
  }
}

// Section II first: poses refined from the landmarks detected in the images, starting
// 10 cm and 5 degrees off.
TEST(FloorPipeline, PosesRefinedFromLandmarks) {
  const Scene scene = floorScene();
  const RenderedScene& r = rendered("floor", scene);
  // The whole rig moved rigidly: 10 cm, and 5 degrees about its left camera.
  Rig start = r.rig;
  const Eigen::Quaterniond delta(Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized()));
  const Eigen::Vector3d pivot = r.rig.left().pose->position;
  for (RigCamera& cam : start.cameras) {
    cam.pose->position = delta * (cam.pose->position - pivot) + pivot + Eigen::Vector3d(0.06, -0.05, 0.06);
    cam.pose->orientation = delta * cam.pose->orientation;
  }
  // Joint mode: the calibrated left-right relation is kept (the floor-plane rectification paper: "fisheye stereo is
  // precisely calibrated in advance"). Heights hang on the relative pose — one pixel of
  // disparity is 20 mm of height but only 2.6 mm on the floor — and two independent
  // refinements leave ~0.02 degrees between the cameras, worth ~7 mm on object tops.
  DetectOptions options;
  options.pose.joint = true;
  const DetectResult det = detectAndRefine(start, r.landmarks, {{"left", r.left}, {"right", r.right}}, options);
  const Stats s = evaluate(scene, runPipeline(r, paperParams(), &det.pose.rig));
  ASSERT_GT(s.top.size(), 30u);
  std::printf("joint landmark pose: top median %.2f mm\n", 1000 * Stats::quantile(s.top, 0.5));
  EXPECT_LE(Stats::quantile(s.top, 0.5), 0.003);
}

TEST(FloorPipeline, TargetAreaPartlyOutsideTheView) {
  const Scene scene = floorScene();
  const RenderedScene& r = rendered("floor", scene);
  FloorParams params = paperParams();
  // Stretching far behind the cameras: the part beyond 107 degrees is not seen.
  params.target_area = TargetArea{Eigen::Vector3d(-0.4, 0.0, -2.6), 1.6, 3.0, 0.0};
  const FloorResult result = runPipeline(r, params);
  double zmin = INFINITY;
  for (const FloorSample& fs : result.samples) zmin = std::min(zmin, fs.valid ? fs.point.z() : zmin);
  EXPECT_GT(zmin, -4.1 + 0.2);  // samples absent in the far part
  // The rest is right.
  const Stats s = evaluate(scene, result);
  EXPECT_LE(Stats::quantile(s.floor, 0.9), 0.003);
  EXPECT_LE(Stats::quantile(s.top, 0.5), 0.002);
}

TEST(FloorPipeline, RejectsTargetAreaNeitherCameraSees) {
  const RenderedScene& r = rendered("floor", floorScene());
  FloorParams params = paperParams();
  params.target_area.center = Eigen::Vector3d(-0.4, 0.0, -30.0);
  FloorPipeline pipeline;
  EXPECT_THROW(pipeline.configure(r.rig.left(), r.rig.right(), params), InputError);
}

TEST(FloorPipeline, RejectsImagesThatDoNotMatchTheRig) {
  const RenderedScene& r = rendered("floor", floorScene());
  FloorPipeline pipeline;
  pipeline.configure(r.rig.left(), r.rig.right(), paperParams());
  cv::Mat small;
  cv::resize(r.left, small, cv::Size(640, 640));
  EXPECT_THROW(pipeline.process(small, r.right), InputError);
  EXPECT_THROW(pipeline.process(cv::Mat(), r.right), InputError);
}

// One camera delivering both views (Yamaguchi's chapter, section 2.2): the mixed frame a rig of two
// cameras on one channel would give, each field every other row of its camera's image.
// Sampled through the floor maps with the rows converted, the heights are those of the
// pair at half the vertical resolution: as accurate where matched, fewer matches.
TEST(FloorPipeline, MixedFrameMeasuresLikeThePair) {
  const Scene scene = floorScene();
  const RenderedScene& r = rendered("floor", scene);
  FloorPipeline pipeline;
  pipeline.configure(r.rig.left(), r.rig.right(), paperParams());
  for (bool swap : {false, true}) {
    const cv::Mat mixed = makeMixedFrame(r.left, r.right, swap);
    const FloorResult result = pipeline.processMixed(mixed, swap);
    const Stats s = evaluate(scene, result);
    std::printf("mixed%s: %zu top, %zu floor; top median %.2f mm p90 %.2f mm; floor p90 %.2f mm; matched %.1f%%\n",
                swap ? " (swapped fields)" : "", s.top.size(), s.floor.size(), 1000 * Stats::quantile(s.top, 0.5),
                1000 * Stats::quantile(s.top, 0.9), 1000 * Stats::quantile(s.floor, 0.9), 100 * s.matchedShare());
    // Fewer matches than the pair's 84 %: the floor nearest the rig is seen near the
    // lens's rim, where the rows are sparsest, and half of them are gone (59 % here).
    expectPaperFigures(s, swap ? "swapped fields" : "left in the even rows", Limits{0.003, 0.008, 0.003, 0.55});
    EXPECT_EQ(result.rect_left.size(), cv::Size(result.rect->width(), result.rect->height()));
  }
  // processMixed splits and calls processFields (a live mixed camera delivers the fields
  // split): full images are no fields.
  EXPECT_THROW(pipeline.processFields(r.left, r.right, false), InputError);
  // Read with the fields the wrong way round, each camera's maps sample the other's
  // view: the floor no longer lies at zero disparity.
  const FloorResult wrong = pipeline.processMixed(makeMixedFrame(r.left, r.right, false), true);
  const Stats w = evaluate(scene, wrong);
  EXPECT_TRUE(w.matchedShare() < 0.5 || Stats::quantile(w.floor, 0.5) > 0.02)
      << "matched " << w.matchedShare() << ", floor median " << Stats::quantile(w.floor, 0.5);
}

TEST(FloorPipeline, RejectsMixedFramesThatDoNotMatchTheRig) {
  const RenderedScene& r = rendered("floor", floorScene());
  FloorPipeline pipeline;
  pipeline.configure(r.rig.left(), r.rig.right(), paperParams());
  const cv::Mat mixed = makeMixedFrame(r.left, r.right);
  try {
    pipeline.processMixed(mixed.rowRange(0, mixed.rows - 1), false);
    FAIL() << "an odd number of rows was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mixed frame"), std::string::npos) << e.what();
  }
  cv::Mat half;
  cv::resize(mixed, half, cv::Size(mixed.cols, mixed.rows / 2));  // one field's size
  EXPECT_THROW(pipeline.processMixed(half, false), InputError);
  EXPECT_THROW(pipeline.processMixed(cv::Mat(), false), InputError);
}

}  // namespace
}  // namespace fslab
