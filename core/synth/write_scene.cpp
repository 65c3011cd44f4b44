// writeRenderedScene: the folder an outside tool (or `fslab-cli floor`) reads. Every file
// is written atomically (core/util/atomic_file.h), images through cv::imwrite on the
// temporary path.
#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "core/io/json_reader.h"
#include "core/synth/renderer.h"
#include "core/synth/truth.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;

void writePng(const fs::path& path, const cv::Mat& image) {
  writeFileAtomic(path, [&](const fs::path& tmp) {
    if (!cv::imwrite(tmp.string(), image)) throw InputError(path.string() + ": cannot write PNG");
  });
}

void writeJson(const fs::path& path, const nlohmann::json& j) {
  writeFileAtomic(path, dumpJsonPretty(nlohmann::ordered_json::parse(j.dump())));
}

}  // namespace

void writeRenderedScene(const fs::path& dir, const Scene& scene, const RenderedScene& rendered) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir.string() + ": cannot create folder" + (ec ? ": " + ec.message() : ""));
  }
  if (!rendered.left.empty()) writePng(dir / "left.png", rendered.left);
  if (!rendered.right.empty()) writePng(dir / "right.png", rendered.right);
  for (const RigCamera& cam : rendered.rig.cameras) {
    if (!cam.mask.empty() && !cam.mask_path.empty()) writePng(dir / cam.mask_path, cam.mask);
  }
  writeRig(dir / "rig.json", rendered.rig);
  writeLandmarks(dir / "landmarks.json", rendered.landmarks);
  writeObservations(dir / "observations.json", rendered.observations);
  writeJson(dir / "scene.json", sceneToJson(scene));
  writeJson(dir / "truth.json", truthToJson(scene));
}

}  // namespace fslab
