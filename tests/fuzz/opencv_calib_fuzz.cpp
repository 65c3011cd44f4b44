// OpenCV FileStorage calibration files (YAML, XML or JSON; `fslab-cli convert`, the
// rig import; core/calib/interop.h): read, write in the same form, read back, compare.
// FileStorage picks the syntax by the extension, so the input's first byte picks it.
#include "core/calib/interop.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fslab::CalibFileFormat;
  const char* ext = size > 0 && data[0] == '<' ? ".xml" : size > 0 && data[0] == '{' ? ".json" : ".yaml";
  const std::filesystem::path in = fslab::fuzz::writeInput(data, size, std::string("calib") + ext);
  fslab::Rig rig;
  try {
    rig = fslab::readCalibrationFile(in, CalibFileFormat::kOpenCv);
  } catch (const fslab::InputError& e) {
    return fslab::fuzz::rejected(e);
  }
  const std::filesystem::path out = fslab::fuzz::workDir() / (std::string("written") + ext);
  fslab::writeCalibrationFile(out, rig, CalibFileFormat::kOpenCv);
  fslab::fuzz::expectSameRig("OpenCV calibration written and read back", rig,
                             fslab::readCalibrationFile(out, CalibFileFormat::kOpenCv), 1e-9);
  return 0;
}
