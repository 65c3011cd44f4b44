// fslab-cli convert: between our rig JSON, OpenCV FileStorage YAML/XML, Kalibr
// camchain.yaml and (import only) OCamCalib calib_results.txt. The formats are chosen
// from the file names (core/calib/interop.h) unless given.
#include <iostream>
#include <memory>

#include "app/cli/command.h"
#include "core/calib/interop.h"
#include "core/util/error.h"
#include "core/util/output_set.h"

namespace fslab::cli {
namespace {

struct ConvertArgs {
  std::string in, out, in_format, out_format;
};

CalibFileFormat pick(const std::string& name, const char* option) {
  const auto f = formatFromName(name);
  if (!f) throw InputError(std::string(option) + ": unknown format '" + name + "' (rig, opencv, kalibr, ocam)");
  return *f;
}

int runConvert(const ConvertArgs& a) {
  OutputSet outputs({{"--out", a.out}}, {a.in});  // checked before the input is read
  const auto in_format = a.in_format.empty() ? detectInputFormat(a.in) : pick(a.in_format, "--in-format");
  const auto out_format = a.out_format.empty() ? outputFormatFor(a.out) : pick(a.out_format, "--out-format");
  const Rig rig = readCalibrationFile(a.in, in_format);
  outputs.write("--out", [&](const std::filesystem::path& tmp) { writeCalibrationFile(tmp, rig, out_format); });
  outputs.commit();
  std::cerr << "convert: " << formatName(in_format) << " -> " << formatName(out_format) << ", "
            << rig.cameras.size() << " camera(s):";
  for (const RigCamera& c : rig.cameras) std::cerr << " " << c.name << " (" << modelTypeName(c.model.type) << ")";
  std::cerr << "\n";
  return 0;
}

const bool registered = registerCommand(
    "convert", "Convert calibration files: rig JSON, OpenCV YAML/XML, Kalibr camchain, OCamCalib (import)",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<ConvertArgs>();
      sub.add_option("--in", a->in, "input file")->required();
      sub.add_option("--out", a->out, "output file")->check(outputPath())->required();
      sub.add_option("--in-format", a->in_format, "rig, opencv, kalibr or ocam (default: from the name)");
      sub.add_option("--out-format", a->out_format, "rig, opencv or kalibr (default: from the name)");
      return [a] { return runConvert(*a); };
    });

}  // namespace
}  // namespace fslab::cli
