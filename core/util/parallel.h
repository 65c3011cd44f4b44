// fslab's parallel loops over a range of stripes: cv::parallel_for_, except under
// ThreadSanitizer.
//
// OpenCV's thread pool (libopencv_core, which is not instrumented) hands a job to its
// workers and waits for them with its own atomics, which TSan does not see. Every write
// a stripe makes then looks unordered against the caller's reads after the loop, and the
// caller's writes before the loop against the stripes' reads: one false report per loop
// and buffer, which buries the real ones. Under TSan the stripes therefore run on
// std::threads, whose start and join TSan orders; the stripes still run concurrently, so
// a stripe that touches another's data is still reported (docs/performance.md,
// "Sanitizers"). Everywhere else this is cv::parallel_for_ with the same arguments.
#pragma once

#include <algorithm>
#include <exception>
#include <thread>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#if defined(__SANITIZE_THREAD__)
#define FSLAB_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define FSLAB_TSAN 1
#endif
#endif

namespace fslab {

// body(cv::Range) over disjoint sub-ranges of `range`; nstripes as cv::parallel_for_'s.
// An exception thrown by a stripe is rethrown here (the first one, under TSan).
template <typename Body>
void parallelFor(const cv::Range& range, Body&& body, double nstripes = -1.0) {
#ifdef FSLAB_TSAN
  (void)nstripes;
  const int n = range.end - range.start;
  if (n <= 0) return;
  const int threads = std::min(n, 4);
  std::vector<std::exception_ptr> errors(threads);
  auto run = [&](int t) {
    try {
      body(cv::Range(range.start + static_cast<int>(static_cast<long long>(n) * t / threads),
                     range.start + static_cast<int>(static_cast<long long>(n) * (t + 1) / threads)));
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run, t);
  run(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
#else
  cv::parallel_for_(range, std::forward<Body>(body), nstripes);
#endif
}

}  // namespace fslab
