// What kind of file a path names, checked before a file is opened or written
// (docs/formats.md, "Command line"). An input must be a regular file (a symlink to one is
// fine): a FIFO blocks a read forever and a device such as /dev/zero never ends, so
// neither may reach a decoder or a hash. An output is only ever a regular file written by
// rename (core/util/atomic_file.h): a symlink, device, FIFO or folder in its place is
// refused, never followed or replaced.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace fslab {

// The kind of `status` as a message says it: "a regular file", "a folder", "a symlink",
// "a FIFO", "a device", "a socket", or "not a regular file".
std::string fileKindName(const std::filesystem::file_status& status);

// Throws InputError unless `path`, after symlinks, is a regular file:
// "<path>: cannot open: no such file", "<path>: is a FIFO, not a regular file",
// "<path>: is a device, not a regular file", ... Call it before opening an input.
void requireRegularFile(const std::filesystem::path& path);

// Reads the regular file `path` in chunks of up to 64 KiB, passing each to `chunk`:
// requireRegularFile first, then the opened file is checked again (the name may have
// changed in between), and the open never blocks. Throws InputError naming the path.
void readRegularFile(const std::filesystem::path& path,
                     const std::function<void(std::string_view chunk)>& chunk);

// The folder `path` is in ("." for a bare file name).
std::filesystem::path folderOf(const std::filesystem::path& path);

// `path` itself if it exists, else its nearest ancestor that does (or ".").
std::filesystem::path nearestExisting(const std::filesystem::path& path);

// Why `path` cannot be an output file, or "" if it can: it must be absent or a regular
// file (not a symlink, folder, FIFO, device or socket), and its folder must exist and be
// writable. E.g. "is a device; an output must be a regular file or a new name".
std::string outputPathProblem(const std::filesystem::path& path);

// The same for an output folder (fslab-cli synth, record): a writable folder that is not
// a symlink, or absent, to be created with its missing parents in the nearest existing
// folder, which must be writable.
std::string outputFolderProblem(const std::filesystem::path& path);

}  // namespace fslab
