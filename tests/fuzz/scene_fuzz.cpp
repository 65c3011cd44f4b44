// Synthetic scene files (`fslab-cli synth --scene SCENE.json`, core/synth/scene.h): read
// as the CLI does, write as `synth` writes scene.json, read back, compare.
#include "core/io/json_reader.h"
#include "core/synth/scene.h"
#include "core/util/atomic_file.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

fslab::Scene readScene(const std::filesystem::path& path) {
  return fslab::readJsonFileAs(path, fslab::sceneFromJson);
}

void writeScene(const std::filesystem::path& path, const fslab::Scene& scene) {
  fslab::writeFileAtomic(path, fslab::dumpJsonPretty(nlohmann::ordered_json::parse(
                                   fslab::sceneToJson(scene).dump())));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fslab::fuzz::roundTripJsonFile(data, size, "scene.json", readScene, writeScene,
                                        fslab::sceneToJson);
}
