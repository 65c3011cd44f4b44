// Observation files (fslab.observations.v1, core/io/landmarks.h): read, write, read back,
// compare.
#include "core/io/landmarks.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fslab::fuzz::roundTripJsonFile(data, size, "observations.json", fslab::readObservations,
                                        fslab::writeObservations, fslab::observationsToJson);
}
