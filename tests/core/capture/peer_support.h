// Support for tests against real protocol peers: a private network namespace for the
// test process (so fake GigE cameras on 127.0.0.1 and 127.0.0.2 meet nothing else), and
// peer processes started and stopped by PID.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace fslab::testing {

// Moves this process into a new network namespace with `lo` up and 127.0.0.2 added:
// as root with unshare(CLONE_NEWNET), otherwise inside a new user namespace (like
// `unshare -rn`). Must run before any thread exists. False (with *why) if neither works.
bool enterPrivateNetwork(std::string* why);

// A child process (argv[0] looked up on PATH), output to `log_path`.
class PeerProcess {
 public:
  PeerProcess() = default;
  PeerProcess(const std::vector<std::string>& argv, const std::string& log_path);
  ~PeerProcess();
  PeerProcess(PeerProcess&& other) noexcept;
  PeerProcess& operator=(PeerProcess&& other) noexcept;
  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  // Sends `sig` and waits for the process to end.
  void stop(int sig);
  // Waits for the process to end by itself; its exit status (-1 if killed by a signal).
  int wait();

 private:
  pid_t pid_ = -1;
};

// Runs a command (argv[0] on PATH) and returns its exit status (-1 if it did not run).
int runCommand(const std::vector<std::string>& argv);

// Waits until the Aravis camera `id` answers register reads (opening it reads its GenICam
// file); false after `limit`.
bool cameraAnswers(const std::string& id, std::chrono::seconds limit);

// The fake camera's picture: every pixel (x + y + frame_id) % 255 (notes.md). Returns the
// phase (frame_id % 255), or -1 if the image is not 8-bit grey or any pixel differs.
int fakePatternPhase(const cv::Mat& img);

}  // namespace fslab::testing
