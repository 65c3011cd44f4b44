#include "core/calib/board.h"

#include <cmath>
#include <sstream>

#include "core/io/landmarks.h"
#include "core/util/error.h"

namespace fslab {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, sep);) out.push_back(part);
  return out;
}

double positiveNumber(const std::string& text, const std::string& part, const char* what) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(part, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != part.size() || !(v > 0.0) || !std::isfinite(v)) {
    throw InputError("board '" + text + "': " + what + " must be a number > 0, got '" + part + "'");
  }
  return v;
}

}  // namespace

BoardSpec BoardSpec::parse(const std::string& text) {
  const std::vector<std::string> parts = split(text, ':');
  BoardSpec b;
  const char* usage = " (checkerboard:COLSxROWS:SQUARE_M or charuco:COLSxROWS:SQUARE_M:MARKER_M:DICTIONARY)";
  if (parts.size() == 3 && parts[0] == "checkerboard") {
    b.kind = Kind::kCheckerboard;
  } else if (parts.size() == 5 && parts[0] == "charuco") {
    b.kind = Kind::kCharuco;
  } else {
    throw InputError("board '" + text + "': not a board" + usage);
  }
  const std::vector<std::string> dims = split(parts[1], 'x');
  int cols = 0, rows = 0;
  char extra = 0;
  if (dims.size() != 2 || std::sscanf(parts[1].c_str(), "%dx%d%c", &cols, &rows, &extra) != 2) {
    throw InputError("board '" + text + "': size must be COLSxROWS, got '" + parts[1] + "'");
  }
  b.cols = cols, b.rows = rows;
  const int min_dim = b.kind == Kind::kCheckerboard ? 2 : 3;
  if (cols < min_dim || rows < min_dim) {
    throw InputError("board '" + text + "': needs at least " + std::to_string(min_dim) + "x" +
                     std::to_string(min_dim) + (b.kind == Kind::kCheckerboard ? " inner corners" : " squares"));
  }
  b.square_m = positiveNumber(text, parts[2], "SQUARE_M");
  if (b.kind == Kind::kCharuco) {
    b.marker_m = positiveNumber(text, parts[3], "MARKER_M");
    if (!(b.marker_m < b.square_m)) {
      throw InputError("board '" + text + "': MARKER_M must be smaller than SQUARE_M");
    }
    b.dictionary = parts[4];
    const auto dict = arucoDictionaryFromName(b.dictionary);
    if (!dict) throw InputError("board '" + text + "': unknown ArUco dictionary '" + b.dictionary + "'");
    const int markers = (b.cols * b.rows) / 2;
    if (arucoDictionarySize(*dict) < markers) {
      throw InputError("board '" + text + "': " + b.dictionary + " has fewer than the " +
                       std::to_string(markers) + " markers the board needs");
    }
  }
  return b;
}

std::string BoardSpec::toString() const {
  std::ostringstream s;
  s.precision(10);
  s << (kind == Kind::kCheckerboard ? "checkerboard:" : "charuco:") << cols << "x" << rows << ":" << square_m;
  if (kind == Kind::kCharuco) s << ":" << marker_m << ":" << dictionary;
  return s.str();
}

Eigen::Vector3d BoardSpec::cornerPoint(int id) const {
  const int c = innerCols();
  // OpenCV's float32 board coordinates are not copied: the square size is used in double.
  return Eigen::Vector3d((id % c) * square_m, (id / c) * square_m, 0.0);
}

}  // namespace fslab
