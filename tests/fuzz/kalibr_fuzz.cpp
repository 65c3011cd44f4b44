// Kalibr camchain.yaml (`fslab-cli convert`, the rig import; core/calib/interop.h):
// read, write, read back, compare.
#include "core/calib/interop.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fslab::CalibFileFormat;
  const std::filesystem::path in = fslab::fuzz::writeInput(data, size, "camchain.yaml");
  fslab::Rig rig;
  try {
    rig = fslab::readCalibrationFile(in, CalibFileFormat::kKalibr);
  } catch (const fslab::InputError& e) {
    return fslab::fuzz::rejected(e);
  }
  const std::filesystem::path out = fslab::fuzz::workDir() / "written-camchain.yaml";
  fslab::writeCalibrationFile(out, rig, CalibFileFormat::kKalibr);
  fslab::fuzz::expectSameRig("Kalibr camchain written and read back", rig,
                             fslab::readCalibrationFile(out, CalibFileFormat::kKalibr), 1e-9);
  return 0;
}
