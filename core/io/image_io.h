// Reading images with messages a user can act on. OpenCV's imread returns an empty
// matrix for a missing, corrupt, truncated or unsupported file; these name the file and
// the reason instead.
//
// An image's size is read from its header before it is decoded (a small compressed file
// can decode to gigabytes): sizes beyond core/util/limits.h, and — where the camera is
// known — a size other than the rig's image_size, are refused without decoding. The
// formats are the ones whose header this reader checks: PNG, JPEG, TIFF, BMP, WebP and
// PBM/PGM/PPM/PAM. A PNG's chunks are checked (lengths, CRCs, IEND) before libpng sees
// them, so that a truncated or corrupt file is a message of ours, not a libpng line on
// stderr.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

namespace fslab {

struct RigCamera;

struct ImageHeader {
  std::string format;  // "PNG", "JPEG", ...
  int width = 0, height = 0;
};

// The header of an encoded image, its size checked against the limits. Throws
// InputError("<what>: ...") for a format not in the list above, a header (or a PNG's
// chunks) cut off or inconsistent, and a size beyond the limits.
ImageHeader checkedImageHeader(std::string_view bytes, const std::string& what);
// The same for a file (read, not decoded); InputError "<path>: ..." also for no file.
ImageHeader readImageFileHeader(const std::filesystem::path& path);

// Holds a sequence of images (one camera's) to the size of the first one checked.
class OneSizeCheck {
 public:
  // Throws InputError "<path>: WxH px, but <first> (the camera's first image) is W0xH0 px".
  void check(const ImageHeader& header, const std::filesystem::path& path);

 private:
  std::optional<ImageHeader> first_;
  std::filesystem::path first_path_;
};

// Reads an image as stored (8- or 16-bit, grey or colour). Throws InputError:
// "<path>: cannot open: no such file", "<path>: is a FIFO, not a regular file" (any
// input that is not a regular file, core/util/file_checks.h), "<path>: not a readable
// image (...)", "<path>: 20000x20000 px = ... pixels, more than the limit of ...".
cv::Mat readImage(const std::filesystem::path& path);
// The same, and refused before decoding unless it is `camera`'s image_size (a mixed
// frame: the full frame, which is what the rig describes).
cv::Mat readImage(const std::filesystem::path& path, const RigCamera& camera);

// Reads an image and converts it to 8-bit grey.
cv::Mat readGreyImage(const std::filesystem::path& path);

// Copies an image file to `to` as PNG: a PNG's bytes as they are, another format decoded
// and written as PNG (every pixel and its depth kept). Returns the source's header. Throws
// InputError naming `from` as readImage does, or `to` when it cannot be written.
ImageHeader copyImageAsPng(const std::filesystem::path& from, const std::filesystem::path& to);

// Atomic PNG write; InputError naming the path on failure.
void writePngAtomic(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace fslab
