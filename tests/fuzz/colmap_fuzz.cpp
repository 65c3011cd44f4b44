// COLMAP cameras.txt (`fslab-cli convert`, the app's Open rig; core/calib/colmap_format.h):
// read, write, read back, compare.
#include "core/calib/interop.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fslab::CalibFileFormat;
  const std::filesystem::path in = fslab::fuzz::writeInput(data, size, "cameras.txt");
  fslab::Rig rig;
  std::vector<fslab::Warning> warnings;
  try {
    rig = fslab::readCalibrationFile(in, CalibFileFormat::kColmap, &warnings);
  } catch (const fslab::InputError& e) {
    return fslab::fuzz::rejected(e);
  }
  const std::filesystem::path out = fslab::fuzz::workDir() / "written-cameras.txt";
  fslab::writeCalibrationFile(out, rig, CalibFileFormat::kColmap);
  fslab::fuzz::expectSameRig("COLMAP cameras.txt written and read back", rig,
                             fslab::readCalibrationFile(out, CalibFileFormat::kColmap), 1e-9);
  return 0;
}
