// Test helper: the message of the InputError that `f` throws ("" if it throws none), so
// a test can assert that a message names the key path and the problem.
#pragma once

#include <string>

#include "core/util/error.h"

namespace fslab::testing {

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace fslab::testing
