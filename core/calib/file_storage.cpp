#include "core/calib/file_storage.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>

#include "core/util/atomic_file.h"
#include "core/util/file_checks.h"
#include "core/util/limits.h"

namespace fslab::calib {

cv::FileStorage openStorage(const std::filesystem::path& path, std::string (*prepare)(const std::string& text)) {
  requireRegularFile(path);
  limits::checkFileSize(path, limits::kMaxTextFileBytes);
  const std::string text = readFile(path);
  // OpenCV 4.6's XML parser dereferences NULL on a header mangled with NUL bytes; no YAML,
  // XML or JSON text holds one, so such a file never reaches FileStorage.
  if (const size_t at = text.find('\0'); at != std::string::npos) {
    throw InputError(path.string() + ": holds a NUL byte (byte " + std::to_string(at) +
                     "): not a YAML, XML or JSON text file");
  }
  return readStorage(path, [&] {
    cv::FileStorage f;
    if (prepare) {
      f.open(prepare(text), cv::FileStorage::READ | cv::FileStorage::MEMORY);
    } else {
      f.open(path.string(), cv::FileStorage::READ);  // FileStorage picks the syntax by extension
    }
    if (!f.isOpened()) throw InputError(path.string() + ": cannot be parsed");
    return f;
  });
}

std::vector<double> matrixValues(const cv::FileNode& node, const std::string& what) {
  const cv::FileNode rows = node["rows"], cols = node["cols"], dt = node["dt"], data = node["data"];
  if (!rows.isInt() || !cols.isInt()) {
    throw InputError(what + ": an opencv-matrix needs rows and cols, whole numbers");
  }
  if (!dt.isString()) throw InputError(what + ": an opencv-matrix needs dt, its element type");
  const std::string type = dt;
  // dt is a count of channels (1 when absent) and a type letter, e.g. "d" or "2d".
  const size_t letters = type.find_first_not_of("0123456789");
  const int channels = letters == 0 || letters == std::string::npos ? 1 : std::atoi(type.substr(0, std::min<size_t>(letters, 4)).c_str());
  const std::int64_t r = static_cast<int>(rows), c = static_cast<int>(cols);
  if (r < 0 || c < 0 || channels < 1 || channels > CV_CN_MAX) {
    throw InputError(what + ": opencv-matrix of " + std::to_string(r) + " x " + std::to_string(c) + " x " +
                     std::to_string(channels) + " (dt '" + type + "'): rows, cols must be >= 0, channels 1.." +
                     std::to_string(CV_CN_MAX));
  }
  const std::int64_t count = r * c * channels;
  if (count > limits::kMaxMatrixValues) {
    throw InputError(what + ": opencv-matrix of " + std::to_string(r) + " x " + std::to_string(c) + " x " +
                     std::to_string(channels) + " = " + std::to_string(count) + " values, more than the limit of " +
                     std::to_string(limits::kMaxMatrixValues));
  }
  const std::int64_t given = data.isSeq() ? static_cast<std::int64_t>(data.size())
                             : (data.isInt() || data.isReal()) ? 1 : 0;
  if (given != count) {
    throw InputError(what + ": opencv-matrix of " + std::to_string(r) + " x " + std::to_string(c) + " x " +
                     std::to_string(channels) + " needs " + std::to_string(count) + " data, has " +
                     std::to_string(given));
  }
  if (count == 0) return {};
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    throw InputError(what + ": " + e.msg);
  }
  m.convertTo(m, CV_64F);
  m = m.reshape(1, 1).clone();
  return std::vector<double>(m.begin<double>(), m.end<double>());
}

}  // namespace fslab::calib
