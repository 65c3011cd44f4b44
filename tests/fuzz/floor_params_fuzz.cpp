// Floor-height parameters (fslab.floor.v1, core/io/floor_params.h): read, write, read
// back, compare.
#include "core/io/floor_params.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fslab::fuzz::roundTripJsonFile(data, size, "floor.json", fslab::readFloorParams,
                                        fslab::writeFloorParams, fslab::floorParamsToJson);
}
