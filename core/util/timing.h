// Stage timings as reports and status lines give them: milliseconds of the steady clock.
#pragma once

#include <chrono>

namespace fslab {

// Milliseconds since `t0` (steady clock).
inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace fslab
