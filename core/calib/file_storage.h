// Reading OpenCV FileStorage files (calibration files, corner files) so that bad input is
// an InputError naming the file, never OpenCV's exception, crash or hang. OpenCV 4.6's
// parser throws cv::Exception, and std::length_error from inside FileStorage::open;
// operator[] asserts that the top level is a map; cv::read allocates an opencv-matrix's
// rows x cols before it reads a value; a mangled XML header with NUL bytes is a NULL
// dereference inside FileStorage::Impl::open; and its YAML parser loops forever on some
// 22-byte texts (docs/fuzzing.md, "Findings").
//
// YAML therefore never reaches OpenCV's YAML parser: yaml-cpp parses it, and FileStorage
// reads the same tree in its JSON form, from memory (yamlAsFileStorageJson). The readers
// keep reading cv::FileNode as before.
#pragma once

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/util/error.h"

namespace fslab {

// How openStorage tells the syntax: as FileStorage does, by the text's first bytes
// (`%YAML`, `{`, `<?xml`), or YAML whatever it starts with (Kalibr writes no header).
enum class StorageSyntax { kByContent, kYaml };

// Opens `path` for reading: a regular file within limits::kMaxTextFileBytes that holds no
// NUL byte (a text file never does). YAML goes through yamlAsFileStorageJson, XML and JSON
// to FileStorage::open. Throws InputError "<path>: ...".
cv::FileStorage openStorage(const std::filesystem::path& path, StorageSyntax syntax = StorageSyntax::kByContent);

// The JSON FileStorage form of a YAML text as OpenCV writes and reads it, parsed with
// yaml-cpp: OpenCV's `%YAML:1.0` first line (any `%YAML:1.x` / `%YAML 1.x`; another
// version is refused, as OpenCV refuses it), tags such as `!!opencv-matrix` (dropped, as
// OpenCV's parser keeps them out of the tree), the first document of several. Scalars are typed as OpenCV's
// YAML parser types them: a plain scalar that starts as a number (a digit; + or - then a
// digit or '.'; '.' then a letter or digit, as in .Inf) and reads whole as one is a number
// and passes as written, so FileStorage's JSON parser converts the same characters with
// the same functions (an integer beyond 32 bits, which FileStorage would wrap, passes as
// the real of its value); quoted scalars and all else are strings. Unlike OpenCV's parser,
// a `# comment` after a plain text is a comment, not part of the text. Refused, as InputError
// "<where>: cannot be parsed: line L, column C: ...": YAML that yaml-cpp cannot parse,
// aliases (*name; OpenCV's YAML has none, and they can grow a small file without bound),
// keys that are not scalars, control characters in strings, nesting deeper than
// limits::kMaxJsonDepth, a top level that is not a map or a sequence, no document.
std::string yamlAsFileStorageJson(const std::string& text, const std::string& where);

// Runs `read`, which reads `path` through FileStorage (operator[], cv::read, >>), and
// turns what OpenCV throws on bad input into InputError "<path>: cannot be parsed: <why>".
// InputError passes unchanged.
template <class Read>
auto readStorage(const std::filesystem::path& path, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const InputError&) {
    throw;
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": cannot be parsed: " + e.msg);
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": cannot be parsed: " + e.what());
  }
}

// The values of an opencv-matrix node (rows, cols, dt, data), row by row. Its size is
// checked before cv::read allocates it: rows and cols whole numbers >= 1, rows x cols x
// channels at most limits::kMaxMatrixValues and equal to the number of `data`. Throws
// InputError "<what>: ..." (`what` names the file and key).
std::vector<double> matrixValues(const cv::FileNode& node, const std::string& what);

}  // namespace fslab
