// SHA-256 digests (lower-case hex) for the inputs section of --report files (spec,
// "Command line": inputs are listed with their paths and SHA-256).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace fslab {

// Digest of a byte string, 64 lower-case hex digits.
std::string sha256Hex(std::string_view data);

// Digest of a file's contents, read in chunks. Throws InputError naming the path if it
// is not a regular file (core/util/file_checks.h) or cannot be read.
std::string sha256File(const std::filesystem::path& path);

}  // namespace fslab
