// fslab-cli record: records a stereo source into a recording folder (spec, "Recording
// folder"). The folder is written as the frames arrive — not at the end — so that a
// recording cut off at any moment is readable up to its last row; it must be new or
// empty. Camera losses and reconnections are reported on stderr as they happen and
// kept in session.json with the gap each left (capture/loss_log.h). A camera lost and
// not back by the end (or within --lost-timeout) makes the run fail with exit 1; every
// pair recorded before it stays readable. Ctrl-C ends the recording cleanly.
#include <csignal>
#include <iostream>
#include <memory>

#include "app/cli/command.h"
#include "app/cli/console.h"
#include "core/capture/detached_jobs.h"
#include "core/capture/loss_log.h"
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

// Limits of the numeric options: against typos and overflow, not real bounds.
constexpr long long kMaxFrames = 1'000'000'000;  // a year at 30 fps
constexpr double kMaxSeconds = 1e7;              // 116 days
constexpr long long kMaxImageSide = 65535;       // GenICam and V4L2 sizes and offsets
constexpr long long kMaxPacketSize = 65535;      // a UDP datagram
constexpr long long kMaxQueue = 10'000;          // frames held in memory

struct RecordArgs {
  CaptureRequest capture;
  std::string rig, out, image_format = "png";
  long frames = 0;
  double seconds = 0;
  int queue = 32;
  double lost_timeout_s = 60;  // a camera away this long ends the recording (0: wait)
};

int runRecord(const RecordArgs& a) {
  if ((a.frames > 0) == (a.seconds > 0)) throw InputError("give one of --frames N or --seconds S");
  // The folder is written as the frames arrive, not staged: it is checked before the
  // source opens, and what was recorded stays should the run fail later.
  if (const std::string problem = outputFolderProblem(a.out); !problem.empty())
    throw InputError("--out " + a.out + ": " + problem);
  std::error_code ec;
  if (std::filesystem::is_directory(a.out, ec) && !std::filesystem::is_empty(a.out, ec))
    throw InputError("--out " + a.out + ": exists and is not empty (a recording needs a new folder)");
  const SourceSpec spec = a.capture.check();
  nlohmann::json session = {{"software_version", softwareVersion()}};
  if (!a.rig.empty()) {
    const Rig rig = readRig(a.rig);
    session["rig"] = rigToJson(rig);
    session["rig_path"] = a.rig;
  }
  const SourceOptions opt = a.capture.options();
  auto src = openSource(spec, opt);
  src->start();
  RecordingOptions ropt;
  ropt.image_format = a.image_format;
  ropt.queue_capacity = static_cast<std::size_t>(a.queue);
  RecordingWriter writer(a.out, src->settings(), session, ropt);

  g_interrupted = 0;
  auto previous = std::signal(SIGINT, onInterrupt);
  nlohmann::json events = nlohmann::json::array();
  LossLog losses(writer.startNs(), src->settings().frame_rate);
  const auto t0 = SteadyClock::now();
  auto last_progress = t0;
  long accepted = 0;
  bool ended = false;
  std::string ended_because;
  for (;;) {
    const double elapsed = std::chrono::duration<double>(SteadyClock::now() - t0).count();
    if (g_interrupted) ended_because = "interrupted";
    else if (a.frames > 0 && accepted >= a.frames) ended_because = "all frames recorded";
    else if (a.seconds > 0 && elapsed >= a.seconds) ended_because = "the time was up";
    else if (a.lost_timeout_s > 0 && losses.awaySeconds(epochNowNs()) > a.lost_timeout_s)
      ended_because = "a camera was lost and not back within --lost-timeout";
    if (!ended_because.empty()) break;
    PopResult p = src->pop(100ms);
    for (const auto& e : src->takeEvents()) {
      std::cerr << "record: " << e.message << "\n";
      events.push_back(toJson(e));
      losses.event(e);
    }
    if (p.status == PopStatus::End) {
      ended = true;
      ended_because = "the source ended";
      break;
    }
    if (p.status == PopStatus::Frame && writer.push(p.frame)) {
      ++accepted;
      losses.pair(p.frame);
    }
    if (SteadyClock::now() - last_progress > 2s) {
      last_progress = SteadyClock::now();
      info() << "record: " << writer.written() << " pairs written, " << writer.dropped()
                << " dropped by the writer\n";
    }
    if (!writer.error().empty()) {
      ended_because = "write error";
      break;
    }
  }
  std::signal(SIGINT, previous);
  src->stop();
  const std::int64_t end_ns = epochNowNs();
  const CaptureStats st = src->stats();
  nlohmann::json stats = st.toJson();
  stats["events"] = events;
  stats["interrupted"] = g_interrupted != 0;
  stats["source_ended"] = ended;
  stats["ended_because"] = ended_because;
  stats.update(losses.toJson(end_ns));
  writer.finish(stats);
  // Cameras are released in the background; give them time before the process exits.
  waitForBackgroundJobs(20s);

  info() << "record: " << a.out << ": " << writer.written() << " pairs written (" << writer.dropped()
            << " dropped by the writer); source: " << st.pairs << " pairs, incomplete " << st.incomplete_left
            << "/" << st.incomplete_right << ", unpaired " << st.unpaired_left << "/" << st.unpaired_right
            << ", missed " << st.missed_left << "/" << st.missed_right << ", skew max " << st.skew_max_ns / 1e6
            << " ms, mean " << st.skew_mean_ns / 1e6 << " ms; ended: " << ended_because << "\n";
  const RecordingOutcome outcome = losses.outcome();
  const char* level = outcome == RecordingOutcome::CameraLost ? "error: " : "warning: ";
  for (const std::string& line : losses.describe(end_ns, true)) std::cerr << level << line << "\n";
  if (!writer.error().empty()) {
    std::cerr << "error: " << writer.error() << "\n";
    return 1;
  }
  if (writer.written() == 0) {
    std::cerr << "error: no frames were recorded\n";
    return 1;
  }
  if (outcome == RecordingOutcome::CameraLost) {
    std::cerr << "error: the recording is incomplete (session.json: capture_stats.outcome \"camera_lost\"); the "
              << writer.written() << " pairs written are kept in " << a.out << "\n";
    return 1;
  }
  if (outcome == RecordingOutcome::Gaps)
    std::cerr << "warning: the recording has gaps (session.json: capture_stats.outcome \"gaps\", "
                 "capture_stats.gaps)\n";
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
  auto* frames = sub.add_option("--frames", a->frames, "Number of pairs to record")->check(integerIn(1, kMaxFrames));
  auto* seconds = sub.add_option("--seconds", a->seconds, "Seconds to record")->check(realIn(0, kMaxSeconds, true));
  frames->excludes(seconds);
  sub.add_option("--out", a->out, "Recording folder (new or empty)")->check(outputPath())->required();
  sub.add_option("--image-format", a->image_format, "png (default) or pgm (where PNG cannot keep up)");
  sub.add_option("--width", a->capture.width, "Image or region width (cameras)")->check(integerIn(0, kMaxImageSide));
  sub.add_option("--height", a->capture.height, "Image or region height (cameras)")->check(integerIn(0, kMaxImageSide));
  sub.add_option("--offset-x", a->capture.x, "Region offset (Aravis)")->check(integerIn(0, kMaxImageSide));
  sub.add_option("--offset-y", a->capture.y, "Region offset (Aravis)")->check(integerIn(0, kMaxImageSide));
  sub.add_option("--fps", a->capture.fps, "Frame rate (cameras, synthetic)")->check(realIn(0, 10'000));
  sub.add_option("--pixel-format", a->capture.pixel_format, "Aravis: Mono8, Mono16, BayerRG8, ...; V4L2: GREY, YUYV, MJPG");
  sub.add_option("--exposure-us", a->capture.exposure_us, "Exposure time (Aravis)")->check(realIn(0, 1e8));
  sub.add_option("--gain", a->capture.gain, "Gain (Aravis; < 0: the camera's own)")->check(realIn(-1000, 1000));
  sub.add_option("--packet-size", a->capture.packet_size, "GigE Vision packet size in bytes (default: negotiate)")
      ->check(integerIn(0, kMaxPacketSize));
  sub.add_option("--trigger", a->capture.trigger, "free (default) or software: one trigger to both cameras per frame");
  sub.add_option("--tolerance-ms", a->capture.tolerance_ms, "Pairing tolerance (default: half a frame period)")
      ->check(realIn(0, 10'000));
  sub.add_option("--queue", a->queue, "Frames the writer may hold before it drops (default 32)")
      ->check(integerIn(1, kMaxQueue));
  sub.add_option("--lost-timeout", a->lost_timeout_s,
                 "Seconds a lost camera may stay away before the recording ends with exit 1 (default 60; 0: "
                 "until --frames or --seconds)")
      ->check(realIn(0, kMaxSeconds));
  sub.add_flag("--realtime", a->capture.realtime, "recording: replay at the recording's own timing");
  return [a] { return runRecord(*a); };
});

}  // namespace
}  // namespace fslab::cli
