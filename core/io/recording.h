// Reading recording folders (spec, "Recording folder"): session.json, frames.csv and
// the images. Stereo sources: `index,t_left_ns,t_right_ns,left,right`; mixed sources:
// `index,t_ns,mixed`. Image paths are relative to the folder. A recording cut off at any
// moment is readable up to its last complete row: a final line without its newline is
// ignored (it was being appended when the writer stopped).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

namespace fslab {

struct RecordingFrame {
  long index = 0;
  std::int64_t t_left_ns = 0, t_right_ns = 0;  // stereo
  std::int64_t t_ns = 0;                       // mixed
  std::filesystem::path left, right, mixed;    // absolute paths
};

struct Recording {
  std::filesystem::path dir;
  bool mixed = false;
  nlohmann::json session;  // session.json (null if absent)
  std::vector<RecordingFrame> frames;
};

// Throws InputError naming the file and line: "rec/frames.csv: line 7: expected 5 fields".
// Refused besides malformed rows: an index outside 0..limits::kMaxFrameIndex or not above
// the previous row's (a repeated index), a negative timestamp or one before the previous
// row's in its column (a recording's time never goes back), an image path that is empty,
// absolute or holds '..', and a frames.csv larger than limits::kMaxCsvFileBytes.
Recording readRecording(const std::filesystem::path& dir);

// Whether a mixed recording's frames hold the left camera in the odd rows: the source's
// `--swap-fields` at recording time, kept in session.json ("swap_fields"; false if absent).
bool recordingSwapFields(const Recording& recording);

}  // namespace fslab
