// EuRoC folders (core/io/euroc.h): mav0/cam0/data.csv and mav0/cam1/data.csv, read as
// `convert --in`, `floor/objects --recording` and the app read them (readRecording finds
// the layout). The input is cam0's data.csv, then optionally a NUL byte and cam1's (absent:
// a folder without cam1, refused). Each data.csv that parses is written back with
// eurocCsv, parsed again and compared row for row; the images are not opened here (readers
// of images are not fuzzed).
#include <cstring>

#include "core/io/euroc.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

void roundTrip(const std::string& text, const std::string& what) {
  const std::vector<fslab::EurocRow> rows = fslab::parseEurocCsv(text, what);
  const std::string written = fslab::eurocCsv(rows);
  const std::vector<fslab::EurocRow> again = fslab::parseEurocCsv(written, what + " (written)");
  if (again.size() != rows.size()) fslab::fuzz::fail(what + ": rows", text, written);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (again[i].t_ns != rows[i].t_ns || again[i].file != rows[i].file)
      fslab::fuzz::fail(what + ": row " + std::to_string(i), text, written);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const fs::path dir = fslab::fuzz::workDir() / "euroc";
  fs::create_directories(dir / "mav0" / "cam0");
  fs::create_directories(dir / "mav0" / "cam1");
  const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
  const std::size_t cam0_size = nul ? static_cast<std::size_t>(nul - data) : size;
  fslab::fuzz::writeInput(data, cam0_size, "euroc/mav0/cam0/data.csv");
  if (nul) {
    fslab::fuzz::writeInput(nul + 1, size - cam0_size - 1, "euroc/mav0/cam1/data.csv");
  } else {
    fs::remove(dir / "mav0" / "cam1" / "data.csv");
  }
  try {
    roundTrip(std::string(reinterpret_cast<const char*>(data), cam0_size), "cam0/data.csv");
    if (nul) roundTrip(std::string(reinterpret_cast<const char*>(nul + 1), size - cam0_size - 1), "cam1/data.csv");
  } catch (const fslab::InputError& e) {
    fslab::fuzz::rejected(e);
  }
  try {
    const fslab::Recording rec = fslab::readRecording(dir);
    fslab::recordingWarnings(rec);
  } catch (const fslab::InputError& e) {
    fslab::fuzz::rejected(e);
  }
  return 0;
}
