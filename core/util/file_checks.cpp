#include "core/util/file_checks.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;

namespace {

fs::file_type typeOfMode(mode_t mode) {
  if (S_ISREG(mode)) return fs::file_type::regular;
  if (S_ISDIR(mode)) return fs::file_type::directory;
  if (S_ISFIFO(mode)) return fs::file_type::fifo;
  if (S_ISCHR(mode)) return fs::file_type::character;
  if (S_ISBLK(mode)) return fs::file_type::block;
  if (S_ISSOCK(mode)) return fs::file_type::socket;
  return fs::file_type::unknown;
}

[[noreturn]] void throwNotRegular(const fs::path& path, const fs::file_status& status) {
  throw InputError(path.string() + ": is " + fileKindName(status) + ", not a regular file");
}

}  // namespace

std::string fileKindName(const fs::file_status& status) {
  switch (status.type()) {
    case fs::file_type::regular: return "a regular file";
    case fs::file_type::directory: return "a folder";
    case fs::file_type::symlink: return "a symlink";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::character:
    case fs::file_type::block: return "a device";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

void requireRegularFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw InputError(path.string() + ": cannot open: no such file");
  if (ec) throw InputError(path.string() + ": cannot open: " + ec.message());
  if (status.type() != fs::file_type::regular) throwNotRegular(path, status);
}

void readRegularFile(const fs::path& path, const std::function<void(std::string_view chunk)>& chunk) {
  requireRegularFile(path);
  // O_NONBLOCK: should the name have become a FIFO since the check, the open returns at
  // once instead of waiting for a writer; for a regular file it changes nothing.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path.string() + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const fs::file_status status(typeOfMode(st.st_mode));
    ::close(fd);
    throwNotRegular(path, status);
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  std::vector<char> buffer(1 << 16);
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n == 0) return;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path.string() + ": read failed: " + std::strerror(errno));
    }
    chunk(std::string_view(buffer.data(), static_cast<std::size_t>(n)));
  }
}

namespace {

// "" if `folder` is a folder this process may create files in.
std::string writableFolderProblem(const fs::path& folder) {
  std::error_code ec;
  const fs::file_status status = fs::status(folder, ec);
  if (status.type() == fs::file_type::not_found) return "folder " + folder.string() + " does not exist";
  if (status.type() != fs::file_type::directory) return folder.string() + " is not a folder";
  if (::access(folder.c_str(), W_OK | X_OK) != 0) return "folder " + folder.string() + " is not writable";
  return "";
}

}  // namespace

fs::path folderOf(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

fs::path nearestExisting(const fs::path& path) {
  fs::path p = path;
  std::error_code ec;
  while (fs::symlink_status(p, ec).type() == fs::file_type::not_found) {
    if (!p.has_parent_path() || p.parent_path() == p) return ".";
    p = p.parent_path();
  }
  return p;
}

std::string outputPathProblem(const fs::path& path) {
  if (path.empty()) return "empty path";
  if (!path.has_filename()) return "names a folder; an output must be a regular file or a new name";
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (status.type() != fs::file_type::not_found) {
    if (ec) return "cannot be checked: " + ec.message();
    if (status.type() != fs::file_type::regular)
      return "is " + fileKindName(status) + "; an output must be a regular file or a new name";
  }
  return writableFolderProblem(folderOf(path));
}

std::string outputFolderProblem(const fs::path& path) {
  if (path.empty()) return "empty path";
  // "demo/" is the folder "demo": checked without the slash, which would follow a symlink.
  const fs::path folder = path.has_filename() ? path : path.parent_path();
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(folder, ec);
  if (status.type() == fs::file_type::not_found) return writableFolderProblem(nearestExisting(folderOf(folder)));
  if (ec) return "cannot be checked: " + ec.message();
  if (status.type() != fs::file_type::directory)
    return "is " + fileKindName(status) + "; an output folder must be a folder or a new name";
  return writableFolderProblem(folder);
}

}  // namespace fslab
