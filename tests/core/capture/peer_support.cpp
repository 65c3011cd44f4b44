#include "peer_support.h"

#include <arv.h>

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <thread>

extern char** environ;

namespace fslab::testing {
namespace {

pid_t spawn(const std::vector<std::string>& argv, const std::string& log_path) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

bool writeText(const char* path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  return static_cast<bool>(f);
}

}  // namespace

int runCommand(const std::vector<std::string>& argv) {
  const pid_t pid = spawn(argv, "/dev/null");
  if (pid < 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool enterPrivateNetwork(std::string* why) {
  if (unshare(CLONE_NEWNET) != 0) {
    const uid_t uid = getuid();
    const gid_t gid = getgid();
    if (unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0) {
      *why = std::string("unshare(CLONE_NEWNET) failed and no user namespace either: ") + std::strerror(errno);
      return false;
    }
    writeText("/proc/self/setgroups", "deny");
    if (!writeText("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1\n") ||
        !writeText("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1\n")) {
      *why = "cannot map ids in the new user namespace";
      return false;
    }
  }
  if (runCommand({"ip", "link", "set", "lo", "up"}) != 0) {
    *why = "'ip link set lo up' failed in the new namespace (is iproute2 installed?)";
    return false;
  }
  if (runCommand({"ip", "addr", "add", "127.0.0.2/8", "dev", "lo"}) != 0) {
    *why = "'ip addr add 127.0.0.2/8 dev lo' failed";
    return false;
  }
  return true;
}

PeerProcess::PeerProcess(const std::vector<std::string>& argv, const std::string& log_path)
    : pid_(spawn(argv, log_path)) {}

PeerProcess::~PeerProcess() { stop(SIGTERM); }

PeerProcess::PeerProcess(PeerProcess&& other) noexcept : pid_(other.pid_) { other.pid_ = -1; }

PeerProcess& PeerProcess::operator=(PeerProcess&& other) noexcept {
  if (this != &other) {
    stop(SIGTERM);
    pid_ = other.pid_;
    other.pid_ = -1;
  }
  return *this;
}

void PeerProcess::stop(int sig) {
  if (pid_ <= 0) return;
  ::kill(pid_, sig);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
}

int PeerProcess::wait() {
  if (pid_ <= 0) return -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool cameraAnswers(const std::string& id, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    GError* err = nullptr;
    ArvCamera* cam = arv_camera_new(id.c_str(), &err);
    g_clear_error(&err);
    if (cam) {
      g_object_unref(cam);
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

int fakePatternPhase(const cv::Mat& img) {
  if (img.empty() || img.type() != CV_8UC1) return -1;
  const int v0 = img.at<uchar>(0, 0);
  for (int y = 0; y < img.rows; ++y) {
    const uchar* row = img.ptr<uchar>(y);
    for (int x = 0; x < img.cols; ++x)
      if (row[x] != (v0 + x + y) % 255) return -1;
  }
  return v0;
}

}  // namespace fslab::testing
