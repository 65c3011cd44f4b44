#include "core/capture/detached_jobs.h"

#include <condition_variable>
#include <mutex>
#include <thread>

namespace fslab {
namespace {

struct Jobs {
  std::mutex mutex;
  std::condition_variable idle;
  int running = 0;
};

// Never destroyed: detached threads may still touch it while statics are torn down.
Jobs& jobs() {
  static Jobs* j = new Jobs;
  return *j;
}

}  // namespace

void runInBackground(std::function<void()> job) {
  Jobs& j = jobs();
  {
    std::lock_guard lock(j.mutex);
    ++j.running;
  }
  std::thread([job = std::move(job), &j] {
    try {
      job();
    } catch (...) {
      // A background job has nobody to report to; its owner sees the effect (events).
    }
    std::lock_guard lock(j.mutex);
    --j.running;
    j.idle.notify_all();
  }).detach();
}

bool waitForBackgroundJobs(std::chrono::milliseconds limit) {
  Jobs& j = jobs();
  std::unique_lock lock(j.mutex);
  return j.idle.wait_for(lock, limit, [&] { return j.running == 0; });
}

int backgroundJobCount() {
  Jobs& j = jobs();
  std::lock_guard lock(j.mutex);
  return j.running;
}

}  // namespace fslab
