#include "core/util/limits.h"

#include <cmath>
#include <sstream>

#include "core/util/error.h"

namespace fslab::limits {

std::string countText(double n) {
  std::ostringstream s;
  s.precision(n < 1e15 ? 15 : 3);
  s << n;
  return s.str();
}

void checkFileSize(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes <= max_bytes) return;
  throw InputError(path.string() + ": " + std::to_string(bytes) + " bytes, more than the limit of " +
                   std::to_string(max_bytes) + " bytes for this kind of file");
}

void checkImageSize(double width, double height, const std::string& what) {
  const std::string size = countText(width) + "x" + countText(height) + " px";
  if (!(std::isfinite(width) && std::isfinite(height) && width == std::floor(width) &&
        height == std::floor(height))) {
    throw InputError(what + ": " + size + ": width and height must be whole numbers");
  }
  if (width < 1 || height < 1) throw InputError(what + ": " + size + ": width and height must be >= 1");
  if (width > kMaxImageSide || height > kMaxImageSide) {
    throw InputError(what + ": " + size + ": more than the limit of " +
                     std::to_string(kMaxImageSide) + " px a side");
  }
  if (width * height > static_cast<double>(kMaxImagePixels)) {
    throw InputError(what + ": " + size + " = " + countText(width * height) + " pixels, more than the limit of " +
                     countText(static_cast<double>(kMaxImagePixels)));
  }
}

}  // namespace fslab::limits
