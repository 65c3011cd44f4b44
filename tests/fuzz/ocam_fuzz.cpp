// OCamCalib calib_results.txt (import only; core/camera/ocam_import.h), read as
// `fslab-cli convert` reads it. The model it gives is written as a rig (the form fslab
// keeps it in), read back and compared.
#include "core/calib/interop.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fslab::CalibFileFormat;
  const std::filesystem::path in = fslab::fuzz::writeInput(data, size, "calib_results.txt");
  fslab::Rig rig;
  try {
    rig = fslab::readCalibrationFile(in, CalibFileFormat::kOcam);
  } catch (const fslab::InputError& e) {
    return fslab::fuzz::rejected(e);
  }
  const std::filesystem::path out = fslab::fuzz::workDir() / "written-rig.json";
  fslab::writeRig(out, rig);
  fslab::fuzz::expectSameJson("OCamCalib model written as a rig and read back", fslab::rigToJson(rig),
                              fslab::rigToJson(fslab::readRig(out)));
  return 0;
}
