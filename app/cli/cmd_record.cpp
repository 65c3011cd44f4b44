// fslab-cli record: records a stereo source into a recording folder (spec, "Recording
// folder"). The folder is written as the frames arrive — not at the end — so that a
// recording cut off at any moment is readable up to its last row; it must be new or
// empty. Camera losses and reconnections are reported on stderr as they happen and
// kept in session.json. Ctrl-C ends the recording cleanly.
#include <csignal>
#include <iostream>
#include <memory>

#include "app/cli/command.h"
#include "core/capture/background.h"
#include "core/capture/recording_writer.h"
#include "core/capture/source_spec.h"
#include "core/io/rig.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"
#include "core/io/report.h"

namespace fslab::cli {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) { g_interrupted = 1; }

struct RecordArgs {
  capture::CaptureRequest capture;
  std::string rig, out, image_format = "png";
  long frames = 0;
  double seconds = 0;
  int queue = 32;
};

int runRecord(const RecordArgs& a) {
  if ((a.frames > 0) == (a.seconds > 0)) throw InputError("give one of --frames N or --seconds S (> 0)");
  // The folder is written as the frames arrive, not staged: it is checked before the
  // source opens, and what was recorded stays should the run fail later.
  if (const std::string problem = outputFolderProblem(a.out); !problem.empty())
    throw InputError("--out " + a.out + ": " + problem);
  std::error_code ec;
  if (std::filesystem::is_directory(a.out, ec) && !std::filesystem::is_empty(a.out, ec))
    throw InputError("--out " + a.out + ": exists and is not empty (a recording needs a new folder)");
  const capture::SourceSpec spec = a.capture.check();
  nlohmann::json session = {{"software_version", softwareVersion()}};
  if (!a.rig.empty()) {
    const Rig rig = readRig(a.rig);
    session["rig"] = rigToJson(rig);
    session["rig_path"] = a.rig;
  }
  const capture::SourceOptions opt = a.capture.options();
  auto src = capture::openSource(spec, opt);
  src->start();
  capture::RecordingOptions ropt;
  ropt.image_format = a.image_format;
  ropt.queue_capacity = static_cast<std::size_t>(std::max(1, a.queue));
  capture::RecordingWriter writer(a.out, src->settings(), session, ropt);

  g_interrupted = 0;
  auto previous = std::signal(SIGINT, onInterrupt);
  nlohmann::json events = nlohmann::json::array();
  const auto t0 = SteadyClock::now();
  auto last_progress = t0;
  long accepted = 0;
  bool ended = false;
  for (;;) {
    const double elapsed = std::chrono::duration<double>(SteadyClock::now() - t0).count();
    if (g_interrupted || (a.frames > 0 && accepted >= a.frames) || (a.seconds > 0 && elapsed >= a.seconds)) break;
    capture::PopResult p = src->pop(100ms);
    for (const auto& e : src->takeEvents()) {
      std::cerr << "record: " << e.message << "\n";
      events.push_back(capture::toJson(e));
    }
    if (p.status == capture::PopStatus::End) {
      ended = true;
      break;
    }
    if (p.status == capture::PopStatus::Frame && writer.push(p.frame)) ++accepted;
    if (SteadyClock::now() - last_progress > 2s) {
      last_progress = SteadyClock::now();
      std::cerr << "record: " << writer.written() << " pairs written, " << writer.dropped()
                << " dropped by the writer\n";
    }
    if (!writer.error().empty()) break;
  }
  std::signal(SIGINT, previous);
  src->stop();
  const capture::CaptureStats st = src->stats();
  nlohmann::json stats = st.toJson();
  stats["events"] = events;
  stats["interrupted"] = g_interrupted != 0;
  stats["source_ended"] = ended;
  writer.finish(stats);
  // Cameras are released in the background; give them time before the process exits.
  capture::waitForBackgroundJobs(20s);

  std::cerr << "record: " << a.out << ": " << writer.written() << " pairs written (" << writer.dropped()
            << " dropped by the writer); source: " << st.pairs << " pairs, incomplete " << st.incomplete_left
            << "/" << st.incomplete_right << ", unpaired " << st.unpaired_left << "/" << st.unpaired_right
            << ", missed " << st.missed_left << "/" << st.missed_right << ", skew max " << st.skew_max_ns / 1e6
            << " ms, mean " << st.skew_mean_ns / 1e6 << " ms\n";
  if (!writer.error().empty()) {
    std::cerr << "error: " << writer.error() << "\n";
    return 1;
  }
  if (writer.written() == 0) {
    std::cerr << "error: no frames were recorded\n";
    return 1;
  }
  return 0;
}

const bool registered = registerCommand("record", "Record a stereo source into a recording folder", [](CLI::App& sub) {
  auto a = std::make_shared<RecordArgs>();
  sub.add_option("--source", a->capture.source,
                 "aravis:LEFT_ID,RIGHT_ID | aravis-mixed:ID | v4l2:/dev/videoA,/dev/videoB | "
                 "v4l2-mixed:/dev/videoN | recording:DIR | synthetic:floor|road|SCENE.json")
      ->required();
  sub.add_flag("--swap-fields", a->capture.swap_fields, "Mixed sources: the left image is in the odd rows");
  sub.add_option("--rig", a->rig, "Rig file stored in session.json");
  auto* frames = sub.add_option("--frames", a->frames, "Number of pairs to record");
  auto* seconds = sub.add_option("--seconds", a->seconds, "Seconds to record");
  frames->excludes(seconds);
  sub.add_option("--out", a->out, "Recording folder (new or empty)")->check(outputPath())->required();
  sub.add_option("--image-format", a->image_format, "png (default) or pgm (where PNG cannot keep up)");
  sub.add_option("--width", a->capture.width, "Image or region width (cameras)");
  sub.add_option("--height", a->capture.height, "Image or region height (cameras)");
  sub.add_option("--offset-x", a->capture.x, "Region offset (Aravis)");
  sub.add_option("--offset-y", a->capture.y, "Region offset (Aravis)");
  sub.add_option("--fps", a->capture.fps, "Frame rate (cameras, synthetic)");
  sub.add_option("--pixel-format", a->capture.pixel_format, "Aravis: Mono8, Mono16, BayerRG8, ...; V4L2: GREY, YUYV, MJPG");
  sub.add_option("--exposure-us", a->capture.exposure_us, "Exposure time (Aravis)");
  sub.add_option("--gain", a->capture.gain, "Gain (Aravis)");
  sub.add_option("--packet-size", a->capture.packet_size, "GigE Vision packet size in bytes (default: negotiate)");
  sub.add_option("--trigger", a->capture.trigger, "free (default) or software: one trigger to both cameras per frame");
  sub.add_option("--tolerance-ms", a->capture.tolerance_ms, "Pairing tolerance (default: half a frame period)");
  sub.add_option("--queue", a->queue, "Frames the writer may hold before it drops (default 32)");
  sub.add_flag("--realtime", a->capture.realtime, "recording: replay at the recording's own timing");
  return [a] { return runRecord(*a); };
});

}  // namespace
}  // namespace fslab::cli
