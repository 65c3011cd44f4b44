// Recording folders (core/io/recording.h): frames.csv and session.json, read as replay
// and the app read them (the app takes a recorded rig from session.json). The input is
// frames.csv, then optionally a NUL byte and session.json. There is no writer of the
// read form (capture's RecordingWriter records frames), so nothing is written back.
#include <cstring>

#include "core/io/recording.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const fs::path dir = fslab::fuzz::workDir() / "recording";
  fs::create_directories(dir);
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t csv_size = nul ? static_cast<std::size_t>(nul - data) : size;
  fslab::fuzz::writeInput(data, csv_size, "recording/frames.csv");
  if (nul) {
    fslab::fuzz::writeInput(nul + 1, size - csv_size - 1, "recording/session.json");
  } else {
    fs::remove(dir / "session.json");
  }
  try {
    const fslab::Recording rec = fslab::readRecording(dir);
    fslab::recordingSwapFields(rec);
    if (rec.session.is_object() && rec.session.contains("rig")) fslab::rigFromJson(rec.session["rig"], dir);
  } catch (const fslab::InputError& e) {
    fslab::fuzz::rejected(e);
  }
  return 0;
}
