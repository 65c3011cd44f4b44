// Calibration boards (spec, "Command line", BOARD):
//   checkerboard:COLSxROWS:SQUARE_M                       COLS x ROWS inner corners
//   charuco:COLSxROWS:SQUARE_M:MARKER_M:DICTIONARY         COLS x ROWS squares
// Board frame: origin at the first inner corner, x along a row (COLS direction), y along
// the columns, z = 0 on the board; metres. Corner id k sits at (k % cols', k / cols')
// times the square size, cols' = the number of inner corners per row.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace fslab {

struct BoardSpec {
  enum class Kind { kCheckerboard, kCharuco };
  Kind kind = Kind::kCheckerboard;
  int cols = 0, rows = 0;     // inner corners (checkerboard) or squares (charuco)
  double square_m = 0.0;
  double marker_m = 0.0;      // charuco
  std::string dictionary;     // charuco, e.g. "DICT_5X5_100"

  // Throws InputError naming the text and what is wrong.
  static BoardSpec parse(const std::string& text);
  std::string toString() const;

  int innerCols() const { return kind == Kind::kCheckerboard ? cols : cols - 1; }
  int innerRows() const { return kind == Kind::kCheckerboard ? rows : rows - 1; }
  int numCorners() const { return innerCols() * innerRows(); }
  Eigen::Vector3d cornerPoint(int id) const;
};

}  // namespace fslab
