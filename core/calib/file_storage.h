// Reading OpenCV FileStorage files (calibration files, corner files) so that bad input is
// an InputError naming the file, never OpenCV's exception or crash. OpenCV 4.6's parser
// throws cv::Exception, and std::length_error from inside FileStorage::open; operator[]
// asserts that the top level is a map; cv::read allocates an opencv-matrix's rows x cols
// before it reads a value; and a mangled XML header with NUL bytes is a NULL dereference
// inside FileStorage::Impl::open (docs/fuzzing.md, "Findings").
#pragma once

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/util/error.h"

namespace fslab::calib {

// Opens `path` for reading: a regular file within limits::kMaxTextFileBytes that holds no
// NUL byte (a text file never does), then FileStorage::open, which picks the syntax by the
// extension. With `prepare`, FileStorage parses prepare(the file's text) from memory
// instead (Kalibr's YAML with OpenCV's header line added). Throws InputError "<path>: ...".
cv::FileStorage openStorage(const std::filesystem::path& path,
                            std::string (*prepare)(const std::string& text) = nullptr);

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

}  // namespace fslab::calib
