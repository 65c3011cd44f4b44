// The objects frame task (core/tasks/objects_frame.h) on the synthetic road scene: every
// object against the scene's truth, a pair and a mixed frame, the background's numbers,
// a frame before any background refused, and `fslab-cli objects` writing what the task
// computes.
#include "core/tasks/objects_frame.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/io/mixed_frame.h"
#include "core/objects/objects_output.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/synth/truth.h"
#include "core/tasks/exports.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;

// One render per scene per test binary (seconds at 960^2).
const RenderedScene& rendered(const std::string& name) {
  static std::map<std::string, RenderedScene> cache;
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, renderScene(builtinScene(name))).first;
  return it->second;
}

FrameImages frameOf(const RenderedScene& r, bool mixed) {
  return mixed ? FrameImages::mixedFrame(makeMixedFrame(r.left, r.right)) : FrameImages::pair(r.left, r.right);
}

// Each true object has one measured object within 10 cm, of its height within `height_tol`.
void expectTheTruth(const std::vector<ObjectModel>& objects, double height_tol) {
  const std::vector<ObjectTruth> truths = objectTruths(builtinScene("road"));
  ASSERT_EQ(truths.size(), 6u);
  EXPECT_EQ(objects.size(), truths.size());
  for (const ObjectTruth& t : truths) {
    const ObjectModel* best = nullptr;
    double best_d = 0.10;
    for (const ObjectModel& o : objects) {
      const double d = std::hypot(o.x - t.x, o.z - t.z);
      if (d < best_d) best = &o, best_d = d;
    }
    ASSERT_NE(best, nullptr) << t.label << " not found within 10 cm";
    EXPECT_NEAR(best->height, t.height, height_tol) << t.label;
    EXPECT_NEAR(best->major, t.major, 0.15 * t.major) << t.label;
  }
}

TEST(ObjectsFrame, PairGivesTheTrueObjects) {
  const RenderedScene& bg = rendered("road-background");
  ObjectsFrameTask task(bg.rig, ObjectsParams{}, false);
  task.setBackground({frameOf(bg, false)});
  EXPECT_TRUE(task.backgroundWarnings().empty());
  const ObjectsFrameResult r = task.run(frameOf(rendered("road"), false), 3);
  expectTheTruth(r.result.objects, 0.05);
  // The numbers the report gives: the CLI's on this scene (961x961 px).
  EXPECT_EQ(r.rectified_width, 961);
  EXPECT_EQ(r.rectified_height, 961);
  EXPECT_NEAR(r.rect_step_deg, task.pipeline().rectification().stepRad() * 180.0 / M_PI, 1e-12);
  EXPECT_GT(r.background_filled_fraction, 0.9);
  EXPECT_LE(r.background_filled_fraction, 1.0);
  for (const Warning& w : r.warnings) EXPECT_EQ(w.frame, std::optional<long>(3)) << w.code;
}

TEST(ObjectsFrame, MixedFrameGivesTheTrueObjects) {
  const RenderedScene& bg = rendered("road-background");
  ObjectsFrameTask task(bg.rig, ObjectsParams{}, false);
  task.setBackground({frameOf(bg, true)});
  expectTheTruth(task.run(frameOf(rendered("road"), true), std::nullopt).result.objects, 0.08);
}

TEST(ObjectsFrame, NeedsABackground) {
  const RenderedScene& bg = rendered("road-background");
  ObjectsFrameTask task(bg.rig, ObjectsParams{}, false);
  EXPECT_THROW(task.run(frameOf(bg, false), std::nullopt), InputError);
}

// `fslab-cli objects` on the same pair writes the files the task's result gives through
// the exports table, byte for byte.
TEST(ObjectsFrame, CliWritesTheTaskResult) {
  const fs::path dir = fs::temp_directory_path() / ("fslab_objects_frame_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* name : {"road", "road-background"})
    writeRenderedScene(dir / name, builtinScene(name), rendered(name));
  const std::string cmd = std::string(FSLAB_CLI) + " objects --rig " + (dir / "road/rig.json").string() + " --left " +
                          (dir / "road/left.png").string() + " --right " + (dir / "road/right.png").string() +
                          " --background-left " + (dir / "road-background/left.png").string() +
                          " --background-right " + (dir / "road-background/right.png").string() + " --out " +
                          (dir / "cli-objects.csv").string() + " --points-out " + (dir / "cli-cloud.ply").string() +
                          " 2>/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  auto read = [&](const std::string& f) { return cv::imread((dir / f).string(), cv::IMREAD_UNCHANGED); };
  ObjectsFrameTask task(readRig(dir / "road/rig.json"), ObjectsParams{}, false);
  task.setBackground({FrameImages::pair(read("road-background/left.png"), read("road-background/right.png"))});
  const ObjectsFrameResult r = task.run(FrameImages::pair(read("road/left.png"), read("road/right.png")), std::nullopt);
  const std::string csv = objectsCsv(r.result.objects);
  const ObjectsExportSource source{r.result, csv};
  for (const auto& [id, cli] : {std::pair<std::string, std::string>{"objects", "cli-objects.csv"},
                                {"cloud", "cli-cloud.ply"}}) {
    const ExportSpec<ObjectsExportSource>& spec = exportSpec(objectsExports(), id);
    spec.write(source, dir / ("task-" + spec.file_name));
    EXPECT_EQ(readFile(dir / ("task-" + spec.file_name)), readFile(dir / cli)) << id;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fslab
