// Object-measurement parameters (fslab.objects.v1, core/objects/objects_params.h): read,
// write, read back, compare.
#include "core/objects/objects_params.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fslab::fuzz::roundTripJsonFile(data, size, "objects.json", fslab::readObjectsParams,
                                        fslab::writeObjectsParams, fslab::objectsParamsToJson);
}
