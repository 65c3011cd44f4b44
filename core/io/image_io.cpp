#include "core/io/image_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cstdint>
#include <optional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/json_reader.h"
#include "core/io/rig.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/file_checks.h"
#include "core/util/limits.h"

namespace fslab {
namespace {

// Bytes of an encoded image, read with bounds checks: a header cut off is "truncated".
class Bytes {
 public:
  Bytes(std::string_view data, const std::string& what, const char* format)
      : data_(data), what_(what), format_(format) {}

  std::size_t size() const { return data_.size(); }
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(what_ + ": not a readable image (" + format_ + ": " + problem + ")");
  }
  void need(std::size_t at, std::size_t n) const {
    if (at > data_.size() || n > data_.size() - at) fail("truncated");
  }
  std::uint8_t u8(std::size_t at) const {
    need(at, 1);
    return static_cast<std::uint8_t>(data_[at]);
  }
  std::uint32_t be(std::size_t at, int n) const {
    need(at, static_cast<std::size_t>(n));
    std::uint32_t v = 0;
    for (int i = 0; i < n; ++i) v = v << 8 | u8(at + i);
    return v;
  }
  std::uint32_t le(std::size_t at, int n) const {
    need(at, static_cast<std::size_t>(n));
    std::uint32_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = v << 8 | u8(at + i);
    return v;
  }
  bool startsWith(std::string_view prefix, std::size_t at = 0) const {
    return data_.size() >= at + prefix.size() && data_.substr(at, prefix.size()) == prefix;
  }
  std::string_view view(std::size_t at, std::size_t n) const {
    need(at, n);
    return data_.substr(at, n);
  }

 private:
  std::string_view data_;
  const std::string& what_;
  const char* format_;
};

std::uint32_t crc32(std::string_view data) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (char ch : data) c = table[(c ^ static_cast<std::uint8_t>(ch)) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// PNG: IHDR first, then every chunk whole with its CRC, up to IEND (PNG spec, 5.3).
ImageHeader pngHeader(const Bytes& b) {
  ImageHeader h{"PNG", 0, 0};
  std::size_t at = 8;
  bool first = true;
  for (;;) {
    const std::uint32_t length = b.be(at, 4);
    if (length > 0x7FFFFFFFu) b.fail("a chunk length beyond 2^31");
    const std::string_view type = b.view(at + 4, 4);
    b.need(at + 8, std::size_t{length} + 4);
    if (crc32(b.view(at + 4, 4 + std::size_t{length})) != b.be(at + 8 + length, 4)) {
      b.fail("chunk " + std::string(type) + " is corrupt (CRC mismatch)");
    }
    if (first) {
      if (type != "IHDR" || length != 13) b.fail("no IHDR chunk first");
      const std::uint32_t w = b.be(at + 8, 4), h32 = b.be(at + 12, 4);
      if (w == 0 || h32 == 0 || w > 0x7FFFFFFFu || h32 > 0x7FFFFFFFu) b.fail("width or height out of range");
      h.width = static_cast<int>(std::min<std::uint32_t>(w, 0x7FFFFFFF));
      h.height = static_cast<int>(std::min<std::uint32_t>(h32, 0x7FFFFFFF));
      first = false;
    }
    if (type == "IEND") return h;
    at += 12 + std::size_t{length};
  }
}

// JPEG: the first start-of-frame segment (ITU T.81, B.2.2).
ImageHeader jpegHeader(const Bytes& b) {
  std::size_t at = 2;
  for (;;) {
    if (b.u8(at) != 0xFF) b.fail("no marker where one is due");
    while (b.u8(at) == 0xFF) ++at;  // fill bytes
    const std::uint8_t marker = b.u8(at++);
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
    if (marker == 0xD9 || marker == 0xDA) b.fail("no frame header before the image data");
    const std::uint32_t length = b.be(at, 2);
    if (length < 2) b.fail("a segment shorter than its length field");
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      const int height = static_cast<int>(b.be(at + 3, 2)), width = static_cast<int>(b.be(at + 5, 2));
      if (width == 0 || height == 0) b.fail("width or height 0");
      return {"JPEG", width, height};
    }
    at += length;
  }
}

// PBM/PGM/PPM (P1..P6): magic, then width and height, with '#' comments between tokens.
// PAM (P7): WIDTH and HEIGHT lines before ENDHDR.
ImageHeader pnmHeader(const Bytes& b, std::string_view data) {
  std::size_t at = 2;
  auto token = [&]() {
    for (;;) {
      while (at < data.size() && std::isspace(static_cast<unsigned char>(data[at]))) ++at;
      if (at < data.size() && data[at] == '#') {
        while (at < data.size() && data[at] != '\n') ++at;
        continue;
      }
      break;
    }
    const std::size_t start = at;
    while (at < data.size() && !std::isspace(static_cast<unsigned char>(data[at]))) ++at;
    if (start == at) b.fail("header cut off");
    return std::string(data.substr(start, at - start));
  };
  auto number = [&](const std::string& t) {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos) {
      b.fail("width or height '" + t + "' is not a number up to 9 digits");
    }
    return std::stoi(t);
  };
  ImageHeader h{data[1] == '7' ? "PAM" : "PNM", 0, 0};
  if (data[1] != '7') {
    h.width = number(token());
    h.height = number(token());
  } else {
    for (std::string t = token(); t != "ENDHDR"; t = token()) {
      if (t == "WIDTH") h.width = number(token());
      else if (t == "HEIGHT") h.height = number(token());
      else token();  // DEPTH, MAXVAL, TUPLTYPE take one value
    }
  }
  if (h.width == 0 || h.height == 0) b.fail("width or height 0");
  return h;
}

ImageHeader bmpHeader(const Bytes& b) {
  const std::uint32_t dib = b.le(14, 4);
  if (dib == 12) return {"BMP", static_cast<int>(b.le(18, 2)), static_cast<int>(b.le(20, 2))};
  const auto w = static_cast<std::int32_t>(b.le(18, 4)), h = static_cast<std::int32_t>(b.le(22, 4));
  if (w <= 0 || h == 0 || h == INT32_MIN) b.fail("width or height out of range");
  return {"BMP", w, h < 0 ? -h : h};
}

// TIFF: ImageWidth (256) and ImageLength (257) of the first image file directory.
ImageHeader tiffHeader(const Bytes& b) {
  const bool little = b.startsWith("II");
  auto get = [&](std::size_t at, int n) { return little ? b.le(at, n) : b.be(at, n); };
  const std::size_t ifd = get(4, 4);
  const std::uint32_t entries = get(ifd, 2);
  std::uint32_t width = 0, height = 0;
  for (std::uint32_t i = 0; i < entries; ++i) {
    const std::size_t e = ifd + 2 + 12 * std::size_t{i};
    const std::uint32_t tag = get(e, 2), type = get(e + 2, 2);
    if (tag != 256 && tag != 257) continue;
    const std::uint32_t value = type == 3 ? get(e + 8, 2) : type == 4 ? get(e + 8, 4) : 0;
    (tag == 256 ? width : height) = value;
  }
  if (width == 0 || height == 0 || width > 0x7FFFFFFFu || height > 0x7FFFFFFFu) {
    b.fail("no image width and length in the first directory");
  }
  return {"TIFF", static_cast<int>(width), static_cast<int>(height)};
}

// WebP: the RIFF container's first chunk, VP8 (lossy), VP8L (lossless) or VP8X (extended).
ImageHeader webpHeader(const Bytes& b) {
  if (b.startsWith("VP8 ", 12)) {
    return {"WebP", static_cast<int>(b.le(26, 2) & 0x3FFF), static_cast<int>(b.le(28, 2) & 0x3FFF)};
  }
  if (b.startsWith("VP8L", 12)) {
    const std::uint32_t bits = b.le(21, 4);
    return {"WebP", static_cast<int>((bits & 0x3FFF) + 1), static_cast<int>(((bits >> 14) & 0x3FFF) + 1)};
  }
  if (b.startsWith("VP8X", 12)) {
    return {"WebP", static_cast<int>(b.le(24, 3) + 1), static_cast<int>(b.le(27, 3) + 1)};
  }
  b.fail("unknown first chunk");
}

std::string readImageBytes(const std::filesystem::path& path) {
  requireRegularFile(path);  // a FIFO or a device never reaches the decoder
  limits::checkFileSize(path, limits::kMaxImageFileBytes);
  return readFile(path);
}

cv::Mat decodeChecked(const std::string& bytes, const ImageHeader& header, const std::filesystem::path& path);

cv::Mat decode(const std::filesystem::path& path, const std::optional<cv::Size>& expected,
               const std::string& expected_what) {
  const std::string bytes = readImageBytes(path);
  const ImageHeader header = checkedImageHeader(bytes, path.string());
  if (expected && (header.width != expected->width || header.height != expected->height)) {
    throw InputError(path.string() + ": image is " + std::to_string(header.width) + "x" +
                     std::to_string(header.height) + " but " + expected_what + " is " +
                     std::to_string(expected->width) + "x" + std::to_string(expected->height) +
                     " in the rig");
  }
  return decodeChecked(bytes, header, path);
}

cv::Mat decodeChecked(const std::string& bytes, const ImageHeader& header, const std::filesystem::path& path) {
  // Decode from memory: imdecode reports failure the same way for every format, and a
  // file that shrinks while being read is caught by readFile.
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
  if (image.cols != header.width || image.rows != header.height)
    throw InputError(path.string() + ": not a readable image (the header says " + std::to_string(header.width) +
                     "x" + std::to_string(header.height) + " px, the data " + std::to_string(image.cols) + "x" +
                     std::to_string(image.rows) + ")");
  return image;
}

}  // namespace

ImageHeader checkedImageHeader(std::string_view data, const std::string& what) {
  ImageHeader h;
  if (data.size() >= 8 && data.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) {
    h = pngHeader(Bytes(data, what, "PNG"));
  } else if (data.size() >= 3 && data.substr(0, 3) == "\xFF\xD8\xFF") {
    h = jpegHeader(Bytes(data, what, "JPEG"));
  } else if (data.size() >= 3 && data[0] == 'P' && data[1] >= '1' && data[1] <= '7' &&
             std::isspace(static_cast<unsigned char>(data[2]))) {
    h = pnmHeader(Bytes(data, what, "PNM"), data);
  } else if (data.size() >= 2 && data.substr(0, 2) == "BM") {
    h = bmpHeader(Bytes(data, what, "BMP"));
  } else if (data.size() >= 4 && (data.substr(0, 4) == std::string_view("II*\0", 4) ||
                                  data.substr(0, 4) == std::string_view("MM\0*", 4))) {
    h = tiffHeader(Bytes(data, what, "TIFF"));
  } else if (data.size() >= 12 && data.substr(0, 4) == "RIFF" && data.substr(8, 4) == "WEBP") {
    h = webpHeader(Bytes(data, what, "WebP"));
  } else {
    throw InputError(what + ": not a readable image (not PNG, JPEG, TIFF, BMP, WebP or PBM/PGM/PPM/PAM)");
  }
  limits::checkImageSize(h.width, h.height, what);
  return h;
}

ImageHeader readImageFileHeader(const std::filesystem::path& path) {
  return checkedImageHeader(readImageBytes(path), path.string());
}

cv::Mat readImage(const std::filesystem::path& path) { return decode(path, std::nullopt, {}); }

cv::Mat readImage(const std::filesystem::path& path, const RigCamera& camera) {
  return decode(path, cv::Size(camera.width, camera.height), "camera '" + camera.name + "'");
}

cv::Mat readGreyImage(const std::filesystem::path& path) {
  cv::Mat image = readImage(path);
  if (image.channels() == 2) cv::extractChannel(image, image, 0);  // grey and alpha
  else if (image.channels() == 3) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2GRAY);
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257.0);
  else if (image.depth() != CV_8U) throw InputError(path.string() + ": unsupported pixel depth");
  return image;
}

void OneSizeCheck::check(const ImageHeader& h, const std::filesystem::path& path) {
  if (!first_) {
    first_ = h;
    first_path_ = path;
  } else if (h.width != first_->width || h.height != first_->height) {
    throw InputError(path.string() + ": " + std::to_string(h.width) + "x" + std::to_string(h.height) + " px, but " +
                     first_path_.string() + " (the camera's first image) is " + std::to_string(first_->width) + "x" +
                     std::to_string(first_->height) + " px: a camera's images must have one size");
  }
}

ImageHeader copyImageAsPng(const std::filesystem::path& from, const std::filesystem::path& to) {
  const std::string bytes = readImageBytes(from);
  const ImageHeader header = checkedImageHeader(bytes, from.string());
  if (header.format == "PNG") {
    writeFileAtomic(to, bytes);  // the file as it is: nothing to re-encode
  } else {
    writePngAtomic(to, decodeChecked(bytes, header, from));
  }
  return header;
}

void writePngAtomic(const std::filesystem::path& path, const cv::Mat& image) {
  writeFileAtomic(path, [&](const std::filesystem::path& tmp) {
    bool ok = false;
    try {
      ok = cv::imwrite(tmp.string(), image);
    } catch (const cv::Exception& e) {
      throw InputError(path.string() + ": cannot write image: " + e.what());
    }
    if (!ok) throw InputError(path.string() + ": cannot write image");
  });
}

}  // namespace fslab
