// Reading recording folders (spec, "Recording folder"): session.json, frames.csv and
// the images. Stereo sources: `index,t_left_ns,t_right_ns,left,right`; mixed sources:
// `index,t_ns,mixed`. Image paths are relative to the folder. A recording cut off at any
// moment is readable up to its last complete row: a final line without its newline is
// ignored (it was being appended when the writer stopped). A folder without frames.csv
// that holds a EuRoC dataset (core/io/euroc.h) is read as a recording too.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/report.h"
#include "core/io/rig.h"

namespace fslab {

struct RecordingFrame {
  long index = 0;
  std::int64_t t_left_ns = 0, t_right_ns = 0;  // stereo
  std::int64_t t_ns = 0;                       // mixed
  std::filesystem::path left, right, mixed;    // absolute paths
};

// A timestamp earlier than the previous row's in its column: the host's clock was set
// back while recording (an NTP step, a clock set by hand) or a camera's own clock restarted
// (a camera that was lost and came back). The frames stay in index order, as recorded.
struct ClockStep {
  long index = 0;               // the frame whose time went back
  std::string column;           // "t_left_ns", "t_right_ns" or "t_ns"
  std::int64_t from_ns = 0;     // the previous row's time in that column
  std::int64_t to_ns = 0;       // this row's
  double seconds() const { return 1e-9 * double(to_ns - from_ns); }  // negative
};

struct Recording {
  std::filesystem::path dir;
  bool mixed = false;
  nlohmann::json session;  // session.json (null if absent)
  std::vector<RecordingFrame> frames;
  std::vector<ClockStep> clock_steps;  // in row order; empty for a steady clock
  // What reading assumed of the folder's layout: a EuRoC folder's inexact and missing
  // pairs (core/io/euroc.h). Empty for a recording folder.
  std::vector<Warning> read_warnings;
};

// frames.csv's headers (spec, "Recording folder").
inline constexpr const char* kStereoFramesHeader = "index,t_left_ns,t_right_ns,left,right";
inline constexpr const char* kMixedFramesHeader = "index,t_ns,mixed";

// What a folder holds: a recording (frames.csv), a EuRoC dataset (mav0/cam0/data.csv, or
// cam0/data.csv in the folder itself), or neither.
enum class RecordingLayout { kFslab, kEuroc };
std::optional<RecordingLayout> recordingLayout(const std::filesystem::path& dir);

// Throws InputError naming the file and line: "rec/frames.csv: line 7: expected 5 fields".
// Refused besides malformed rows: an index outside 0..limits::kMaxFrameIndex or not above
// the previous row's (a repeated index), a negative timestamp, an image path that is
// empty, absolute or holds '..', and a frames.csv larger than limits::kMaxCsvFileBytes.
// A timestamp before the previous row's is kept as a ClockStep, not refused: the frames
// were taken in index order whatever the clock said, and refusing would lose them.
// A folder that is not a recording but a EuRoC dataset is read by readEuroc with its
// default tolerance.
Recording readRecording(const std::filesystem::path& dir);

// Writes `recording` as a new recording folder into `out` (which must exist): `session` as
// session.json, frames.csv with the recording's indices and times, and each image copied to
// left/, right/ or mixed/ as NNNNNN.png (the row's number: PNGs byte for byte, other
// formats re-encoded as PNG, every pixel kept). Throws InputError naming the image for a
// missing or bad one, and one of a camera's images whose size is not its first image's.
void copyRecording(const Recording& recording, const std::filesystem::path& out, const nlohmann::json& session);

// What the commands and the app say about a recording before measuring it: each camera
// that session.json's capture_stats says was lost and did not come back ("camera_lost":
// the recording is incomplete) or came back ("camera_gap": no pairs for a while), then
// each clock step ("clock_step", the frame's index: times are not comparable across it),
// then the read_warnings.
std::vector<Warning> recordingWarnings(const Recording& recording);

// A part of a recording by frames.csv index, [begin, end) with either end open: "A:B",
// "A:", ":B" as `floor`/`objects --frames` take it, so that a long recording can run in
// shards whose outputs, put one after the other, are the whole run's (docs/scale-out.md).
struct FrameRange {
  std::optional<long> begin, end;
  bool contains(long index) const { return (!begin || index >= *begin) && (!end || index < *end); }
  std::string text() const;  // "A:B", "A:", ":B"
};

// Throws InputError naming `option` ("--frames 5:x: ...") for anything but whole numbers
// 0..limits::kMaxFrameIndex around one ':', or an end not after the start.
FrameRange parseFrameRange(const std::string& text, const std::string& option);

// Keeps the recording's frames in `range` (clock_steps stay: they describe the recording).
// InputError naming `option` and the recording's first and last index if none is left.
void selectFrames(Recording* recording, const FrameRange& range, const std::string& option);

// The rig session.json holds ("rig", masks relative to the folder), or nullopt. Throws
// InputError "<dir>/session.json: rig.<key>: ..." for a bad one.
std::optional<Rig> recordingRig(const Recording& recording);

// Whether a mixed recording's frames hold the left camera in the odd rows: the source's
// `--swap-fields` at recording time, kept in session.json ("swap_fields"; false if absent).
bool recordingSwapFields(const Recording& recording);

}  // namespace fslab
