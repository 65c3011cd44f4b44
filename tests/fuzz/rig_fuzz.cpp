// Rig files (fslab.rig.v1, core/io/rig.h): read, write, read back, compare. Masks are
// looked up beside the input, in the harness's own folder (fuzz_support.h).
#include "core/io/rig.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fslab::fuzz::roundTripJsonFile(data, size, "rig.json", fslab::readRig, fslab::writeRig,
                                        fslab::rigToJson);
}
