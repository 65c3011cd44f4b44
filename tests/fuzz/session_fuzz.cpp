// Session files (fslab.session.v1, core/session/session.h): read, write beside it (paths
// are relative to the session's folder), read back, compare.
#include "core/session/session.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path base = std::filesystem::absolute(fslab::fuzz::workDir());
  return fslab::fuzz::roundTripJsonFile(
      data, size, "session.json", fslab::readSession, fslab::writeSession,
      [&](const fslab::Session& s) { return fslab::sessionToJson(s, base); });
}
