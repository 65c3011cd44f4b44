// ROS camera_info YAML (`fslab-cli convert`, the app's Open rig; core/calib/ros_format.h):
// read, write, read back, compare.
#include "core/calib/interop.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fslab::CalibFileFormat;
  const std::filesystem::path in = fslab::fuzz::writeInput(data, size, "camera_info.yaml");
  fslab::Rig rig;
  std::vector<fslab::Warning> warnings;
  try {
    rig = fslab::readCalibrationFile(in, CalibFileFormat::kRos, &warnings);
  } catch (const fslab::InputError& e) {
    return fslab::fuzz::rejected(e);
  }
  const std::filesystem::path out = fslab::fuzz::workDir() / "written-camera_info.yaml";
  fslab::writeCalibrationFile(out, rig, CalibFileFormat::kRos);
  fslab::fuzz::expectSameRig("ROS camera_info written and read back", rig,
                             fslab::readCalibrationFile(out, CalibFileFormat::kRos), 1e-9);
  return 0;
}
