#include "core/util/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;

namespace {

fs::path temporaryPathFor(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  fs::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  // Keep the extension last so that writers choosing a format by extension (cv::imwrite)
  // still see it.
  tmp += path.extension();
  return tmp;
}

void syncFile(const fs::path& path) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

void writeFileAtomic(const fs::path& path,
                     const std::function<void(const fs::path& tmp_path)>& write) {
  if (path.has_parent_path() && !fs::exists(path.parent_path())) {
    throw InputError(path.string() + ": folder " + path.parent_path().string() +
                     " does not exist");
  }
  const fs::path tmp = temporaryPathFor(path);
  try {
    write(tmp);
    if (!fs::exists(tmp)) throw InputError(path.string() + ": nothing was written");
    syncFile(tmp);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw InputError(path.string() + ": cannot replace file: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

void writeFileAtomic(const fs::path& path, std::string_view contents) {
  writeFileAtomic(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot open for writing: " + std::strerror(errno));
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) throw InputError(path.string() + ": write failed: " + std::strerror(errno));
  });
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": read failed");
  return ss.str();
}

}  // namespace fslab
