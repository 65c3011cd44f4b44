// ORB-SLAM3 settings YAML (`fslab-cli convert`, the app's Open rig;
// core/calib/orbslam3_format.h): read, write, read back, compare (poses to 1e-6: the file
// holds Stereo.T_c1_c2 as float).
#include "core/calib/interop.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fslab::CalibFileFormat;
  const std::filesystem::path in = fslab::fuzz::writeInput(data, size, "orbslam3.yaml");
  fslab::Rig rig;
  try {
    rig = fslab::readCalibrationFile(in, CalibFileFormat::kOrbSlam3);
  } catch (const fslab::InputError& e) {
    return fslab::fuzz::rejected(e);
  }
  const std::filesystem::path out = fslab::fuzz::workDir() / "written-orbslam3.yaml";
  fslab::writeCalibrationFile(out, rig, CalibFileFormat::kOrbSlam3);
  fslab::fuzz::expectSameRig("ORB-SLAM3 settings written and read back", rig,
                             fslab::readCalibrationFile(out, CalibFileFormat::kOrbSlam3), 1e-6);
  return 0;
}
