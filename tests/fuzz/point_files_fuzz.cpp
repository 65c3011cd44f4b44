// Corner files in OpenCV FileStorage form (`fslab-cli calibrate`'s point files,
// core/calib/point_files.h): read as image points and as board points; image points are
// written in the same form, read back and compared. The first byte picks the syntax, as
// FileStorage picks it by the extension.
#include "core/calib/point_files.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

std::string dump(const std::vector<std::vector<Eigen::Vector2d>>& views) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& view : views) {
    nlohmann::json v = nlohmann::json::array();
    for (const Eigen::Vector2d& p : view) v.push_back({p.x(), p.y()});
    j.push_back(v);
  }
  return j.dump();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* ext = size > 0 && data[0] == '<' ? ".xml" : size > 0 && data[0] == '{' ? ".json" : ".yaml";
  const std::filesystem::path in = fslab::fuzz::writeInput(data, size, std::string("points") + ext);
  try {
    fslab::readObjectPointFile(in);
  } catch (const fslab::InputError& e) {
    fslab::fuzz::rejected(e);
  }
  std::vector<std::vector<Eigen::Vector2d>> views;
  try {
    views = fslab::readImagePointFile(in);
  } catch (const fslab::InputError& e) {
    return fslab::fuzz::rejected(e);
  }
  const std::filesystem::path out = fslab::fuzz::workDir() / (std::string("written") + ext);
  fslab::writeImagePointFile(out, views);
  const auto back = fslab::readImagePointFile(out);
  if (back != views) fslab::fuzz::fail("image points written and read back", dump(views), dump(back));
  return 0;
}
