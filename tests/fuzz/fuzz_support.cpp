#include "tests/fuzz/fuzz_support.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace fslab::fuzz {
namespace fs = std::filesystem;

namespace {

// Folders fslab-fuzz-<pid> of processes that are gone: a run killed by a timeout, a fork
// mode's children, a harness stopped with Ctrl-C never reach the removal at exit.
void removeStaleWorkDirs(const fs::path& tmp) {
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(tmp, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = "fslab-fuzz-";
    if (name.rfind(prefix, 0) != 0 || name.size() == prefix.size() ||
        name.find_first_not_of("0123456789", prefix.size()) != std::string::npos) {
      continue;
    }
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(entry.path(), ec);
  }
}

// OpenCV's worker threads run instrumented code (fslab's loop bodies) and race on its
// coverage counters, so that one input's coverage, and with it the whole run, would differ
// from run to run: one thread.
const bool kOneThread = (cv::setNumThreads(0), true);

}  // namespace

const fs::path& workDir() {
  static const fs::path dir = [] {
    const fs::path tmp = fs::temp_directory_path();
    // fuzz.sh check names the folder, so that its runs see the same paths every time (the
    // fuzzer learns from the bytes the code compares, paths too), and removes the stale
    // ones itself: what is left in the temporary folder must not change the coverage.
    const char* named = std::getenv("FSLAB_FUZZ_WORK_DIR");
    if (!named || !*named) removeStaleWorkDirs(tmp);
    const fs::path d = named && *named ? fs::path(named) : tmp / ("fslab-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    cv::imwrite((d / "mask-4x3.png").string(), cv::Mat(3, 4, CV_8UC1, cv::Scalar(255)));
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(workDir(), ec);
    });
    return d;
  }();
  return dir;
}

fs::path writeInput(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const fs::path path = workDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

int rejected(const InputError& e) {
  if (std::getenv("FSLAB_FUZZ_VERBOSE")) std::fprintf(stderr, "InputError: %s\n", e.what());
  return 0;
}

void fail(const std::string& what, const std::string& first, const std::string& second) {
  std::fprintf(stderr, "\n==== fslab fuzz finding: %s\n---- first:\n%s\n---- second:\n%s\n", what.c_str(),
               first.c_str(), second.c_str());
  std::abort();
}

void expectSameJson(const std::string& what, const nlohmann::json& first, const nlohmann::json& second) {
  if (first != second) fail(what, first.dump(2), second.dump(2));
}

namespace {

bool near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tolerance) {
  return (a - b).norm() <= tolerance * std::max(1.0, a.norm());
}

}  // namespace

void expectSameRig(const std::string& what, const Rig& first, const Rig& second, double pose_tolerance) {
  // Everything but the poses exactly, through the rig's own JSON form.
  auto without_poses = [](Rig rig) {
    for (RigCamera& cam : rig.cameras) cam.pose.reset();
    return rigToJson(rig);
  };
  expectSameJson(what, without_poses(first), without_poses(second));
  for (std::size_t i = 0; i < first.cameras.size(); ++i) {
    const std::optional<Pose>& a = first.cameras[i].pose;
    const std::optional<Pose>& b = second.cameras[i].pose;
    bool same = a.has_value() == b.has_value();
    if (same && a) {
      // q and -q are one rotation.
      const double dq = std::min((a->orientation.coeffs() - b->orientation.coeffs()).norm(),
                                 (a->orientation.coeffs() + b->orientation.coeffs()).norm());
      same = near(a->position, b->position, pose_tolerance) && dq <= pose_tolerance;
    }
    if (!same) {
      fail(what + ": the pose of camera " + std::to_string(i), rigToJson(first).dump(2),
           rigToJson(second).dump(2));
    }
  }
}

}  // namespace fslab::fuzz
