// Reading images with messages a user can act on. OpenCV's imread returns an empty
// matrix for a missing, corrupt, truncated or unsupported file; these name the file and
// the reason instead.
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace fslab {

// Reads an image as stored (8- or 16-bit, grey or colour). Throws InputError:
// "<path>: cannot open: no such file", "<path>: is a FIFO, not a regular file" (any
// input that is not a regular file, core/util/file_checks.h), "<path>: not a readable image (corrupt, truncated or not an
// image format OpenCV reads)".
cv::Mat readImage(const std::filesystem::path& path);

// Reads an image and converts it to 8-bit grey.
cv::Mat readGreyImage(const std::filesystem::path& path);

}  // namespace fslab
