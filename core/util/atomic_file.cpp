#include "core/util/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>

#include "core/util/error.h"
#include "core/util/file_checks.h"

namespace fslab {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMarker = ".fslab-tmp.";
// A long target name is shortened in its temporary's name to stay under NAME_MAX.
constexpr std::size_t kMaxNameInTemporary = 128;

std::string randomHex() {
  static std::mutex mutex;
  static std::mt19937_64 rng{std::random_device{}() ^ (std::uint64_t(::getpid()) << 32)};
  std::lock_guard<std::mutex> lock(mutex);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

// The process id in a temporary's name ".NAME.fslab-tmp.PID.RAND...", if it is one.
std::optional<pid_t> temporaryOwner(const std::string& name) {
  if (name.empty() || name[0] != '.') return std::nullopt;
  const std::size_t at = name.find(kMarker);
  if (at == std::string::npos) return std::nullopt;
  std::size_t i = at + kMarker.size();
  long long pid = 0;
  const std::size_t digits_start = i;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9' && i - digits_start < 10) pid = pid * 10 + (name[i++] - '0');
  if (i == digits_start || i >= name.size() || name[i] != '.' || pid <= 0 || pid > INT_MAX) return std::nullopt;
  return static_cast<pid_t>(pid);
}

bool processAlive(pid_t pid) { return ::kill(pid, 0) == 0 || errno == EPERM; }

void syncPath(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

fs::path createTemporaryBeside(const fs::path& path, bool folder) {
  const std::string name = path.filename().string().substr(0, kMaxNameInTemporary);
  const std::string prefix = "." + name + std::string(kMarker) + std::to_string(::getpid()) + ".";
  for (int attempt = 0; attempt < 16; ++attempt) {
    const fs::path tmp = folderOf(path) / (prefix + randomHex() + path.extension().string());
    if (folder) {
      if (::mkdir(tmp.c_str(), 0777) == 0) return tmp;
    } else {
      const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
      if (fd >= 0) {
        ::close(fd);
        return tmp;
      }
    }
    if (errno != EEXIST) {
      throw InputError(path.string() + ": cannot create a temporary " + (folder ? "folder" : "file") +
                       " beside it: " + std::strerror(errno));
    }
  }
  throw InputError(path.string() + ": cannot create a temporary file beside it: every name tried exists");
}

void renameOver(const fs::path& tmp, const fs::path& path) {
  syncPath(tmp);
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (fs::exists(status) && status.type() != fs::file_type::regular)
    throw InputError(path.string() + ": has become " + fileKindName(status) + " during the run; not replaced");
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path.string() + ": cannot replace file: " + ec.message());
  syncPath(folderOf(path));  // the rename itself reaches the disk
}

void removeStaleTemporaries(const fs::path& folder) {
  const auto now = fs::file_time_type::clock::now();
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::optional<pid_t> owner = temporaryOwner(it->path().filename().string());
    if (!owner || *owner == ::getpid() || processAlive(*owner)) continue;
    std::error_code entry_ec;
    const fs::file_type type = it->symlink_status(entry_ec).type();
    if (entry_ec || (type != fs::file_type::regular && type != fs::file_type::directory)) continue;
    const auto touched = fs::last_write_time(it->path(), entry_ec);
    if (entry_ec || now - touched < kStaleTemporaryAge) continue;
    fs::remove_all(it->path(), entry_ec);
  }
}

void writeFileAtomic(const fs::path& path, const std::function<void(const fs::path& tmp_path)>& write) {
  if (const std::string problem = outputPathProblem(path); !problem.empty())
    throw InputError(path.string() + ": " + problem);
  removeStaleTemporaries(folderOf(path));
  const fs::path tmp = createTemporaryBeside(path);
  try {
    write(tmp);
    renameOver(tmp, path);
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
  std::string contents;
  readRegularFile(path, [&](std::string_view chunk) { contents.append(chunk); });
  return contents;
}

}  // namespace fslab
