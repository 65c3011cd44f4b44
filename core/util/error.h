// Typed errors of the core. Broken preconditions and bad input throw; expected misses
// (a ray outside the view, a pixel without a match) are return values, never exceptions.
// `main` maps InputError to exit code 2 and everything else to 1 (spec, "Command line").
#pragma once

#include <stdexcept>
#include <string>

namespace fslab {

// Bad input a user can fix: a file, a parameter, an image. The message names what is
// wrong, e.g. "rig.json: cameras[1].model.fx: must be > 0".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The user asked to stop long work.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace fslab
