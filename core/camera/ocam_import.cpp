#include "core/camera/ocam_import.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "core/util/file_checks.h"
#include "core/util/limits.h"

namespace fslab {

CameraModel readOcamCalibTxt(const std::filesystem::path& path, Eigen::Vector2i* image_size) {
  const std::string where = path.string() + ": ";
  requireRegularFile(path);
  limits::checkFileSize(path, limits::kMaxTextFileBytes);
  std::ifstream in(path);
  if (!in) throw InputError(where + "cannot open");
  // Every number outside comment lines, in order.
  std::vector<std::string> tokens;
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream words(line);
    for (std::string w; words >> w;) tokens.push_back(w);
  }
  size_t next = 0;
  auto number = [&](const char* what) {
    if (next >= tokens.size()) throw InputError(where + "missing " + what);
    const std::string& t = tokens[next++];
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || !std::isfinite(v)) {
      throw InputError(where + what + ": not a finite number: '" + t + "'");
    }
    return v;
  };
  auto list = [&](const char* what) {
    const double n = number(what);
    if (!(n >= 1 && n <= 64 && n == std::floor(n))) {
      throw InputError(where + what + ": bad length " + tokens[next - 1]);
    }
    std::vector<double> v(static_cast<size_t>(n));
    for (double& x : v) x = number(what);
    return v;
  };

  CameraModel m;
  m.type = ModelType::kOcam;
  m.fx = m.fy = 1.0;
  m.pol = list("pol");
  m.invpol = list("invpol");
  const double xc = number("centre row (xc)"), yc = number("centre column (yc)");
  m.cx = yc, m.cy = xc;  // OCam's xc is the row
  m.c = number("affine c"), m.d = number("affine d"), m.e = number("affine e");
  const double height = number("image height"), width = number("image width");
  if (next != tokens.size()) throw InputError(where + "unexpected text after the image size");
  if (!(width >= 1 && height >= 1 && width == std::floor(width) && height == std::floor(height))) {
    throw InputError(where + "image size: must be positive integers");
  }
  limits::checkImageSize(width, height, where + "image size");
  m.max_fov_deg = 359.999;  // open, so that only the domain and the image decide
  try {
    m.validate();
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  const double theta = maxThetaInImage(m, static_cast<int>(width), static_cast<int>(height));
  // A hair wider, so that the pixel that defines it stays inside after rounding.
  m.max_fov_deg = 2.0 * theta * 180.0 / M_PI + 1e-9;
  if (image_size) *image_size = Eigen::Vector2i(static_cast<int>(width), static_cast<int>(height));
  return m;
}

}  // namespace fslab
