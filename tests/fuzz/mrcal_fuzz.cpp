// mrcal .cameramodel (`fslab-cli convert`, the app's Open rig; core/calib/mrcal_format.h,
// a Python literal parsed by fslab): read, write, read back, compare.
#include "core/calib/interop.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fslab::CalibFileFormat;
  const std::filesystem::path in = fslab::fuzz::writeInput(data, size, "model.cameramodel");
  fslab::Rig rig;
  try {
    rig = fslab::readCalibrationFile(in, CalibFileFormat::kMrcal);
  } catch (const fslab::InputError& e) {
    return fslab::fuzz::rejected(e);
  }
  const std::filesystem::path out = fslab::fuzz::workDir() / "written.cameramodel";
  fslab::writeCalibrationFile(out, rig, CalibFileFormat::kMrcal);
  fslab::fuzz::expectSameRig("mrcal .cameramodel written and read back", rig,
                             fslab::readCalibrationFile(out, CalibFileFormat::kMrcal), 1e-9);
  return 0;
}
