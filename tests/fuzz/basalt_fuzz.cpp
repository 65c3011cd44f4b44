// basalt calibration JSON (`fslab-cli convert`, the app's Open rig;
// core/calib/basalt_format.h): read, write, read back, compare.
#include "core/calib/interop.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fslab::CalibFileFormat;
  const std::filesystem::path in = fslab::fuzz::writeInput(data, size, "basalt_calib.json");
  fslab::Rig rig;
  try {
    rig = fslab::readCalibrationFile(in, CalibFileFormat::kBasalt);
  } catch (const fslab::InputError& e) {
    return fslab::fuzz::rejected(e);
  }
  const std::filesystem::path out = fslab::fuzz::workDir() / "written-basalt_calib.json";
  fslab::writeCalibrationFile(out, rig, CalibFileFormat::kBasalt);
  fslab::fuzz::expectSameRig("basalt calibration written and read back", rig,
                             fslab::readCalibrationFile(out, CalibFileFormat::kBasalt), 1e-9);
  return 0;
}
