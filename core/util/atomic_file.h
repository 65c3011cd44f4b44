// Atomic writes (docs/formats.md, "Command line"): an output is only ever a regular file
// written by rename. Data goes to a temporary file beside the target, is flushed, and is
// renamed over the target only when complete, so a crash or an error never leaves a
// half-written file and never destroys the previous one. A target that is a symlink, a
// device, a FIFO or a folder is refused (outputPathProblem), never followed or replaced.
//
// Temporary files are named ".NAME.fslab-tmp.PID.RAND.EXT": NAME the target's file
// name, PID the writer's process id, RAND random hex, EXT the target's extension (kept
// last for writers that choose a format by it, cv::imwrite and cv::FileStorage). A write
// that is killed leaves its temporary file behind, so every write first removes the
// temporary files in its folder whose writer is no longer alive and which were not
// touched for kStaleTemporaryAge (the age spares a writer whose process id this machine
// cannot see, e.g. in another container on a shared folder).
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace fslab {

inline constexpr std::chrono::seconds kStaleTemporaryAge{60};

// Writes `contents` to `path` atomically. Throws InputError naming the path on failure.
void writeFileAtomic(const std::filesystem::path& path, std::string_view contents);

// Calls `write(tmp_path)` to produce the file at a temporary path beside `path`, then
// renames it over `path`. If `write` throws, the temporary file is removed and the
// exception propagates; `path` is untouched.
void writeFileAtomic(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path& tmp_path)>& write);

// Reads a whole file. Throws InputError naming the path if it is not a regular file
// (core/util/file_checks.h) or cannot be read.
std::string readFile(const std::filesystem::path& path);

// The steps of writeFileAtomic, for writes staged together (core/util/output_set.h).

// Creates an empty temporary file (or, with `folder`, an empty folder) beside `path`,
// named as above, and returns its path.
std::filesystem::path createTemporaryBeside(const std::filesystem::path& path, bool folder = false);

// Flushes `tmp` to disk and renames it over `path`. Throws InputError if `path` has
// become something other than a regular file since it was checked.
void renameOver(const std::filesystem::path& tmp, const std::filesystem::path& path);

// Removes from `folder` the temporary files of writers that are no longer alive and
// were not touched for kStaleTemporaryAge. Never throws: what cannot be removed stays.
void removeStaleTemporaries(const std::filesystem::path& folder);

}  // namespace fslab
