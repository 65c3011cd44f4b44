#include "core/io/image_io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"

namespace fslab {

cv::Mat readImage(const std::filesystem::path& path) {
  requireRegularFile(path);  // a FIFO or a device never reaches the decoder
  // Decode from memory: imdecode reports failure the same way for every format, and a
  // file that shrinks while being read is caught by readFile.
  const std::string bytes = readFile(path);
  cv::Mat image;
  try {
    image = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1,
                                 const_cast<char*>(bytes.data())),
                         cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty())
    throw InputError(path.string() +
                     ": not a readable image (corrupt, truncated or not an image format OpenCV reads)");
  return image;
}

cv::Mat readGreyImage(const std::filesystem::path& path) {
  cv::Mat image = readImage(path);
  if (image.channels() == 3) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2GRAY);
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257.0);
  else if (image.depth() != CV_8U) throw InputError(path.string() + ": unsupported pixel depth");
  return image;
}

}  // namespace fslab
