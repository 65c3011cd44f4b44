// Atomic writes: data goes to a temporary file beside the target, is flushed, and is
// renamed over the target only when complete, so a crash or an error never leaves a
// half-written file and never destroys the previous one (spec: "Nothing is written to an
// output path unless the run succeeded").
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace fslab {

// Writes `contents` to `path` atomically. Throws InputError naming the path on failure.
void writeFileAtomic(const std::filesystem::path& path, std::string_view contents);

// Calls `write(tmp_path)` to produce the file at a temporary path beside `path`, then
// renames it over `path`. If `write` throws, the temporary file is removed and the
// exception propagates; `path` is untouched.
void writeFileAtomic(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path& tmp_path)>& write);

// Reads a whole file. Throws InputError naming the path if it cannot be read.
std::string readFile(const std::filesystem::path& path);

}  // namespace fslab
