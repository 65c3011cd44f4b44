// Threads nobody waits for on the caller's side: camera workers and the teardown of lost
// cameras (stopping acquisition on a dead Aravis camera takes ~2.5 s, freeing it ~5 s
// more; notes.md). They run detached; a process about to exit can wait for them, with a
// limit, so that no library call is still running while statics are destroyed.
#pragma once

#include <chrono>
#include <functional>

namespace fslab {

// Runs `job` on a new detached thread.
void runInBackground(std::function<void()> job);
// Waits until every background job has finished or `limit` has passed; true if idle.
bool waitForBackgroundJobs(std::chrono::milliseconds limit);
int backgroundJobCount();

}  // namespace fslab
