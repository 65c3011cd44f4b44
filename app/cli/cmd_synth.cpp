// fslab-cli synth: renders a built-in or file-described synthetic scene with its ground
// truth into a folder (docs/synthetic-scenes.md lists the files).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/io/json_reader.h"
#include "core/synth/renderer.h"
#include "core/synth/scene.h"
#include "core/synth/walk.h"
#include "core/util/error.h"
#include "core/util/output_set.h"

namespace fslab::cli {
namespace {

namespace fs = std::filesystem;

bool isBuiltinScene(const std::string& arg) {
  for (const std::string& name : builtinSceneNames())
    if (arg == name) return true;
  for (const std::string& name : builtinRecordingNames())
    if (arg == name) return true;
  return false;
}

// `--scene walk`: a rendered recording with its truth poses (core/synth/walk.h).
int writeWalk(const std::string& out, int supersample) {
  if (supersample != 0) throw InputError("--supersample is for a scene, not the walk's recording");
  OutputSet outputs({{"--out", out, /*folder=*/true}}, {});
  const WalkOptions options;
  const auto t0 = std::chrono::steady_clock::now();
  Progress rendering;
  int last_percent = -10;
  outputs.write("--out", [&](const fs::path& tmp) {
    writeWalkRecording(tmp, options, [&](double f) {
      const int percent = static_cast<int>(f * 100);
      if (percent >= last_percent + 10) {
        last_percent = percent;
        rendering.update("rendering walk: " + std::to_string(percent) + "%");
      }
    });
  });
  std::ostringstream done;
  done << "rendered walk (" << options.frames << " frames) in "
       << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s";
  rendering.finish(done.str());
  outputs.commit();
  info() << "wrote " << out << " (a recording: frames.csv, left/, right/, rig.json, poses.csv, floor.json)\n";
  return 0;
}

Scene loadScene(const std::string& arg) {
  if (isBuiltinScene(arg)) return builtinScene(arg);
  if (!fs::exists(arg)) {
    std::string names;
    for (const std::string& name : builtinSceneNames()) names += (names.empty() ? "" : ", ") + name;
    for (const std::string& name : builtinRecordingNames()) names += ", " + name;
    throw InputError("--scene: unknown scene '" + arg + "' (built-in: " + names +
                     "; or a scene .json file)");
  }
  try {
    return sceneFromJson(parseJsonFile(arg));
  } catch (const InputError& e) {
    const std::string what = e.what();
    // parseJsonFile's messages already start with the path.
    throw InputError(what.rfind(arg, 0) == 0 ? what : arg + ": " + what);
  }
}

RunFn setup(CLI::App& sub) {
  struct Options {
    std::string scene, out;
    int supersample = 0;
  };
  auto opt = std::make_shared<Options>();
  sub.add_option("--scene", opt->scene, "floor | road | road-background | walk (a recording) | SCENE.json")
      ->required();
  sub.add_option("--out", opt->out, "output folder (created if needed, in an existing folder)")
      ->check(outputPath())
      ->required();
  sub.add_option("--supersample", opt->supersample,
                 "override the scene's anti-aliasing samples per pixel per axis (1..8)");
  return [opt]() {
    for (const std::string& name : builtinRecordingNames())
      if (opt->scene == name) return writeWalk(opt->out, opt->supersample);
    // The folder's files are staged beside it and moved in once all are written.
    OutputSet outputs({{"--out", opt->out, /*folder=*/true}},
                      {isBuiltinScene(opt->scene) ? fs::path() : fs::path(opt->scene)});
    Scene scene = loadScene(opt->scene);
    if (opt->supersample != 0) {
      scene.supersample = opt->supersample;
      scene.validate();
    }
    const auto t0 = std::chrono::steady_clock::now();
    int last_percent = -10;
    Progress rendering;
    const RenderedScene rendered = renderScene(scene, [&](double f) {
      const int percent = static_cast<int>(f * 100);
      if (percent >= last_percent + 10) {
        last_percent = percent;
        rendering.update("rendering " + scene.name + ": " + std::to_string(percent) + "%");
      }
    });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ostringstream done;
    done << "rendered " << scene.name << " in " << seconds << " s";
    rendering.finish(done.str());
    outputs.write("--out", [&](const fs::path& tmp) { writeRenderedScene(tmp, scene, rendered); });
    outputs.commit();
    std::size_t seen = 0;
    for (const auto& [cam, obs] : rendered.observations.cameras) seen += obs.size();
    info() << "wrote " << opt->out << " (" << rendered.rig.cameras.size() << " cameras, "
              << rendered.landmarks.landmarks.size() << " landmarks, " << seen
              << " observations)\n";
    return 0;
  };
}

const bool registered =
    registerCommand("synth", "render a synthetic fisheye stereo scene with ground truth", setup);

}  // namespace
}  // namespace fslab::cli
