// fslab-cli convert: calibration files between fslab's rig JSON and other tools' formats
// (core/calib/interop.h; docs/formats.md, "convert"). The formats are chosen from the file
// names and contents unless given; --camera picks one camera of a rig. A folder given as
// --in is a recording, converted between fslab's recording folder and the EuRoC layout
// (core/io/euroc.h; docs/formats.md, "convert — recordings").
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/calib/interop.h"
#include "core/calib/ros_format.h"
#include "core/io/euroc.h"
#include "core/io/recording.h"
#include "core/io/report.h"
#include "core/util/error.h"
#include "core/util/output_set.h"

namespace fslab::cli {
namespace {

struct ConvertArgs {
  std::vector<std::string> in, out;  // out: one file or folder, or a ROS camera_info pair (left, right)
  std::string in_format, out_format, camera, rig;
  double tolerance_ms = 5.0;
};

namespace fs = std::filesystem;

// A recording layout's format name; "" for none.
const char* layoutName(RecordingLayout layout) { return layout == RecordingLayout::kEuroc ? "euroc" : "recording"; }

std::optional<RecordingLayout> layoutFromName(const std::string& name) {
  if (name == "euroc") return RecordingLayout::kEuroc;
  if (name == "recording") return RecordingLayout::kFslab;
  return std::nullopt;
}

// A recording folder or a EuRoC dataset into the other layout (or a copy into its own).
int runConvertRecording(const ConvertArgs& a) {
  const fs::path in = a.in.front();
  if (a.in.size() != 1) throw InputError("--in " + in.string() + ": a recording folder is converted alone (one --in)");
  if (!a.camera.empty()) throw InputError("--camera is for calibration files; a recording keeps both cameras");
  if (a.out.size() != 1) throw InputError("--out: a recording is converted into one folder (one --out)");
  const std::string& out = a.out.front();
  const std::optional<RecordingLayout> detected = recordingLayout(in);
  if (!detected) {
    throw InputError("--in " + in.string() +
                     ": a folder that is neither a recording (frames.csv) nor a EuRoC dataset (mav0/cam0/data.csv)");
  }
  if (!a.in_format.empty() && layoutFromName(a.in_format) != detected) {
    throw InputError("--in-format " + a.in_format + ": " + in.string() + " is a " + layoutName(*detected) +
                     " folder (recording folders convert between euroc and recording)");
  }
  const RecordingLayout from = *detected;
  RecordingLayout to = from == RecordingLayout::kEuroc ? RecordingLayout::kFslab : RecordingLayout::kEuroc;
  if (!a.out_format.empty()) {
    const std::optional<RecordingLayout> named = layoutFromName(a.out_format);
    if (!named) {
      throw InputError("--out-format " + a.out_format + ": a recording converts to euroc or recording, not to a " +
                       "calibration format");
    }
    to = *named;
  }
  std::error_code ec;
  if (fs::is_directory(out, ec) && !fs::is_symlink(out, ec) && !fs::is_empty(out, ec)) {
    throw InputError("--out " + out + ": exists and is not empty (a converted recording needs a new or empty folder)");
  }
  std::vector<fs::path> inputs = recordingInputs(in.string());
  if (!a.rig.empty()) inputs.push_back(a.rig);
  OutputSet outputs({{"--out", out, /*folder=*/true}}, inputs);  // checked before the input is read
  EurocOptions options;
  options.tolerance_ns = std::llround(a.tolerance_ms * 1e6);
  const Recording rec = from == RecordingLayout::kEuroc ? readEuroc(in, options) : readRecording(in);
  std::optional<Rig> rig = a.rig.empty() ? recordingRig(rec) : std::optional<Rig>(readRig(a.rig));
  std::vector<Warning> warnings = rec.read_warnings;
  outputs.write("--out", [&](const fs::path& tmp) {
    if (to == RecordingLayout::kEuroc) {
      writeEuroc(rec, rig, tmp, options, &warnings);
    } else {
      nlohmann::json session = rec.session.is_object() ? rec.session : nlohmann::json::object();
      session["converted_from"] = fs::absolute(in).string();
      session["converted_by"] = std::string("fslab-cli convert ") + softwareVersion();
      session["mixed"] = rec.mixed;
      session["image_format"] = "png";
      session["frames_written"] = rec.frames.size();
      if (!session.contains("timestamps")) session["timestamps"] = from == RecordingLayout::kEuroc ? "euroc" : "recording";
      if (rig) session["rig"] = rigToJson(*rig);
      copyRecording(rec, tmp, session);
    }
  });
  outputs.commit();
  for (const Warning& w : warnings) std::cerr << "convert: " << warningLine(w) << "\n";
  info() << "convert: " << layoutName(from) << " -> " << layoutName(to) << ", " << rec.frames.size()
         << (rec.mixed ? " mixed frames" : " pairs") << (to == RecordingLayout::kEuroc && rec.mixed ? " (split into fields)" : "")
         << " into " << out << "\n";
  return 0;
}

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
  std::error_code ec;
  if (!a.in.empty() && fs::is_directory(a.in.front(), ec)) return runConvertRecording(a);
  if (!a.rig.empty()) throw InputError("--rig is for a recording (a folder as --in): it gives its sensor.yaml files");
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
    "ORB-SLAM3 settings, basalt calibration, COLMAP cameras.txt; OCamCalib (import); and recordings to and from the "
    "EuRoC layout",
    [](CLI::App& sub) -> RunFn {
      auto a = std::make_shared<ConvertArgs>();
      sub.add_option("--in", a->in,
                     "input file; twice for a ROS camera_info pair (left, then right); a recording or EuRoC folder")
          ->required()
          ->expected(1, 2)
          ->take_all();
      sub.add_option("--out", a->out,
                     "output file; twice for a ROS camera_info pair (left, then right); for a recording: a new or "
                     "empty folder")
          ->check(outputPath())
          ->required()
          ->expected(1, 2)
          ->take_all();
      sub.add_option("--in-format", a->in_format,
                     "rig, opencv, kalibr, ocam, ros, mrcal, orbslam3, basalt or colmap; recording or euroc for a "
                     "folder (default: from the name and the content)");
      sub.add_option("--out-format", a->out_format,
                     "rig, opencv, kalibr, ros, mrcal, orbslam3, basalt or colmap; euroc or recording for a folder "
                     "(default: from the name; a folder: the other layout)");
      sub.add_option("--camera", a->camera, "the rig's camera to write (needed for one-camera formats and a rig of two)");
      sub.add_option("--rig", a->rig,
                     "a recording's rig, for the EuRoC sensor.yaml files or the converted recording's session.json "
                     "(default: the one session.json holds)");
      sub.add_option("--tolerance-ms", a->tolerance_ms,
                     "a recording: how far apart cam0 and cam1 times may be to pair (default 5)")
          ->check(realIn(0, 1000));
      return [a] { return runConvert(*a); };
    });

}  // namespace
}  // namespace fslab::cli
