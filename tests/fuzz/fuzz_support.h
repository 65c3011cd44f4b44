// What every harness shares (docs/fuzzing.md). The readers take paths, so the input is
// written to a file in a folder of this process's own; where a format has a writer the
// harness writes what was read, reads it back and compares. A mismatch is a finding: it
// aborts, and libFuzzer saves the input as a crash.
//
// Only InputError is expected from a reader (docs/formats.md: bad input is exit 2);
// any other exception escapes the harness and is a crash too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/io/rig.h"
#include "core/util/error.h"

namespace fslab::fuzz {

// fslab-fuzz-<pid> under the temporary folder ($TMPDIR), or $FSLAB_FUZZ_WORK_DIR when set
// (fuzz.sh check), created on first use and removed at exit; outside a check the first
// use also removes the fslab-fuzz-<pid> folders of processes that are gone. It holds a mask for the rigs
// the inputs hold (rig, session): a white 4 x 3 px mask-4x3.png (the seeds
// corpus/rig/mask.json and corpus/session/* name it).
const std::filesystem::path& workDir();

// Writes the input to workDir() / name and returns the path.
std::filesystem::path writeInput(const std::uint8_t* data, std::size_t size, const std::string& name);

// A reader's InputError: expected, so 0 (libFuzzer's "carry on"). With FSLAB_FUZZ_VERBOSE
// set it prints the message, to see why a seed is refused.
int rejected(const InputError& e);

// Prints the finding with both sides and aborts.
[[noreturn]] void fail(const std::string& what, const std::string& first, const std::string& second);

// Aborts unless the two documents are equal (numbers exactly).
void expectSameJson(const std::string& what, const nlohmann::json& first, const nlohmann::json& second);

// Aborts unless the rigs are equal: names, image sizes, models, masks and `extra`
// exactly; poses within `pose_tolerance` (relative for positions; the formats that
// store a rotation matrix or a 4x4 transform turn the quaternion into one and back).
void expectSameRig(const std::string& what, const Rig& first, const Rig& second, double pose_tolerance);

// The common harness of a JSON file format: read the input with `read`; if it holds,
// write it with `write`, read that back and compare `to_json` of both.
template <typename Read, typename Write, typename ToJson>
int roundTripJsonFile(const std::uint8_t* data, std::size_t size, const std::string& name, Read read,
                      Write write, ToJson to_json) {
  const std::filesystem::path in = writeInput(data, size, name);
  decltype(read(in)) first;
  try {
    first = read(in);
  } catch (const InputError& e) {
    return rejected(e);
  }
  const std::filesystem::path out = workDir() / ("written-" + name);
  write(out, first);
  expectSameJson(name + " written and read back", to_json(first), to_json(read(out)));
  return 0;
}

}  // namespace fslab::fuzz
