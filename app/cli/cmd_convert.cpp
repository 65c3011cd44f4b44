// fslab-cli convert: calibration files between fslab's rig JSON and other tools' formats
// (core/calib/interop.h; docs/formats.md, "convert"). The formats are chosen from the file
// names and contents unless given; --camera picks one camera of a rig.
#include <array>
#include <iostream>
#include <memory>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/calib/interop.h"
#include "core/calib/ros_format.h"
#include "core/io/report.h"
#include "core/util/error.h"
#include "core/util/output_set.h"

namespace fslab::cli {
namespace {

struct ConvertArgs {
  std::vector<std::string> in, out;  // out: one file, or a ROS camera_info pair (left, right)
  std::string in_format, out_format, camera;
};

CalibFileFormat pick(const std::string& name, const char* option, bool writable) {
  const auto f = formatFromName(name);
  if (!f || (writable ? !canWrite(*f) : !canRead(*f))) {
    throw InputError(std::string(option) + ": " + (f ? "fslab does not " + std::string(writable ? "write" : "read") +
                                                           " '" + name + "'"
                                                     : "unknown format '" + name + "'") +
                     " (" + formatNames(writable) + ")");
  }
  return *f;
}

int runConvert(const ConvertArgs& a) {
  const std::vector<std::filesystem::path> inputs(a.in.begin(), a.in.end());
  const bool pair = a.out.size() == 2;
  OutputSet outputs({{"--out", a.out[0]}, {"--out (right)", pair ? a.out[1] : std::string()}},
                    inputs);  // checked before the input is read
  const auto out_format = a.out_format.empty() ? outputFormatFor(a.out[0]) : pick(a.out_format, "--out-format", true);
  if (pair && (out_format != CalibFileFormat::kRos || !a.camera.empty())) {
    throw InputError("--out: two files are written only as a ROS camera_info pair (--out-format ros, the rig's two "
                     "cameras, no --camera)");
  }
  std::vector<Warning> warnings;
  CalibFileFormat in_format;
  Rig read;
  if (a.in_format.empty()) {
    read = readDetectedFiles(inputs, &warnings, &in_format);
  } else {
    in_format = pick(a.in_format, "--in-format", false);
    read = readCalibrationFiles(inputs, in_format, &warnings);
  }
  const Rig rig = pair ? read : selectCameras(read, a.camera, out_format);
  if (pair) {
    const std::array<std::string, 2> texts = rosStereoCameraInfo(rig);
    outputs.write("--out", texts[0]);
    outputs.write("--out (right)", texts[1]);
  } else {
    outputs.write("--out", [&](const std::filesystem::path& tmp) {
      writeCalibrationFile(tmp, rig, out_format, &warnings);
    });
  }
  outputs.commit();
  for (const Warning& w : warnings) std::cerr << "convert: " << warningLine(w) << "\n";
  info() << "convert: " << formatName(in_format) << " -> " << formatName(out_format) << ", "
            << rig.cameras.size() << " camera(s):";
  for (const RigCamera& c : rig.cameras) info() << " " << c.name << " (" << modelTypeName(c.model.type) << ")";
  info() << "\n";
  return 0;
}

const bool registered = registerCommand(
    "convert",
    "Convert calibration files: rig JSON, OpenCV YAML/XML, Kalibr camchain, ROS camera_info, mrcal .cameramodel, "
    "ORB-SLAM3 settings, basalt calibration, COLMAP cameras.txt; OCamCalib (import)",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<ConvertArgs>();
      sub.add_option("--in", a->in, "input file; twice for a ROS camera_info pair (left, then right)")
          ->required()
          ->expected(1, 2)
          ->take_all();
      sub.add_option("--out", a->out, "output file; twice for a ROS camera_info pair (left, then right)")
          ->check(outputPath())
          ->required()
          ->expected(1, 2)
          ->take_all();
      sub.add_option("--in-format", a->in_format,
                     "rig, opencv, kalibr, ocam, ros, mrcal, orbslam3, basalt or colmap (default: from the name and the content)");
      sub.add_option("--out-format", a->out_format,
                     "rig, opencv, kalibr, ros, mrcal, orbslam3, basalt or colmap (default: from the name)");
      sub.add_option("--camera", a->camera, "the rig's camera to write (needed for one-camera formats and a rig of two)");
      return [a] { return runConvert(*a); };
    });

}  // namespace
}  // namespace fslab::cli
