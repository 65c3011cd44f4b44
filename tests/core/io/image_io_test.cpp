// Image reading: sizes from the header, checked before decoding (a small compressed file
// can decode to gigabytes), against OpenCV's own encoders for every format read, and the
// messages for files that are cut off, corrupt or too large.
#include "core/io/image_io.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/io/rig.h"
#include "tests/support/input_error.h"

namespace fslab {
namespace {

namespace fs = std::filesystem;
using testing::errorOf;

fs::path testDir() {
  const fs::path d = fs::path(FSLAB_BINARY_DIR) / "io_image_io_test";
  fs::create_directories(d);
  return d;
}

fs::path writeBytes(const std::string& name, const std::string& bytes) {
  const fs::path p = testDir() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string encode(const std::string& ext, const cv::Mat& image) {
  std::vector<uchar> buf;
  EXPECT_TRUE(cv::imencode(ext, image, buf)) << ext;
  return std::string(buf.begin(), buf.end());
}

std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

// zlib's CRC-32 (PNG spec, annex D), computed bit by bit: independent of the reader's table.
std::uint32_t crc(const std::string& data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char ch : data) {
    c ^= ch;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

std::string chunk(const std::string& type, const std::string& data) {
  return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc(type + data));
}

// A PNG whose IHDR says width x height, 16-bit grey, with `idat` as its data: what the
// bad-input campaign fed in (a 3.1 MB file that decodes to 3.1 GB).
std::string pngOfSize(std::uint32_t width, std::uint32_t height, const std::string& idat = std::string(64, '\0')) {
  const std::string ihdr = be32(width) + be32(height) + std::string("\x10\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", idat) + chunk("IEND", "");
}

cv::Mat pattern(int w, int h, int type) {
  cv::Mat m(h, w, type);
  cv::randu(m, 0, 255);
  return m;
}

TEST(ImageHeader, AgreesWithOpenCvForEveryFormatRead) {
  for (const char* ext : {".png", ".jpg", ".pgm", ".ppm", ".pbm", ".pam", ".bmp", ".tiff", ".webp"}) {
    for (const cv::Size size : {cv::Size(37, 21), cv::Size(640, 481)}) {
      const bool colour = std::string(ext) == ".ppm" || std::string(ext) == ".webp";
      const std::string bytes = encode(ext, pattern(size.width, size.height, colour ? CV_8UC3 : CV_8UC1));
      const ImageHeader h = checkedImageHeader(bytes, ext);
      EXPECT_EQ(h.width, size.width) << ext;
      EXPECT_EQ(h.height, size.height) << ext;
      const fs::path p = writeBytes(std::string("image") + ext, bytes);
      EXPECT_EQ(readImage(p).size(), size) << ext;
    }
  }
  // 16-bit PNG and TIFF, and a PGM header with a comment between its numbers.
  EXPECT_EQ(checkedImageHeader(encode(".png", pattern(300, 200, CV_16UC1)), "p").width, 300);
  EXPECT_EQ(checkedImageHeader(encode(".tiff", pattern(300, 200, CV_16UC1)), "t").height, 200);
  const ImageHeader pgm = checkedImageHeader("P5\n# made by hand\n12 # width\n7\n255\n" + std::string(84, 'x'), "c");
  EXPECT_EQ(pgm.width, 12);
  EXPECT_EQ(pgm.height, 7);
}

TEST(ImageHeader, RefusesADecompressionBombBeforeDecoding) {
  // 20000 x 20000 16-bit: 800 MB decoded (3.1 GB and 38 s before, with OpenCV's scratch).
  const fs::path bomb = writeBytes("bomb.png", pngOfSize(20000, 20000));
  EXPECT_EQ(errorOf([&] { readImage(bomb); }),
            bomb.string() + ": 20000x20000 px = 400000000 pixels, more than the limit of 100000000");
  const fs::path wide = writeBytes("wide.png", pngOfSize(40000, 10));
  EXPECT_EQ(errorOf([&] { readGreyImage(wide); }),
            wide.string() + ": 40000x10 px: more than the limit of 32768 px a side");
}

TEST(ImageHeader, RefusesASizeOtherThanTheRigsBeforeDecoding) {
  RigCamera left;
  left.name = "left";
  left.width = 640, left.height = 480;
  const fs::path big = writeBytes("big.png", pngOfSize(10000, 10000));
  EXPECT_EQ(errorOf([&] { readImage(big, left); }),
            big.string() + ": image is 10000x10000 but camera 'left' is 640x480 in the rig");
  const fs::path ok = writeBytes("ok.png", encode(".png", pattern(640, 480, CV_8UC1)));
  EXPECT_EQ(readImage(ok, left).size(), cv::Size(640, 480));
}

TEST(ImageHeader, CutOffAndCorruptFilesAreOurMessageWithoutLibpngNoise) {
  const std::string png = encode(".png", pattern(200, 100, CV_8UC1));
  const fs::path cut = writeBytes("cut.png", png.substr(0, png.size() / 2));
  std::string corrupt = png;
  corrupt[png.size() / 2] ^= 0x55;  // inside IDAT
  const fs::path bad = writeBytes("corrupt.png", corrupt);
  const fs::path text = writeBytes("text.png", "this is not a PNG");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(errorOf([&] { readImage(cut); }), cut.string() + ": not a readable image (PNG: truncated)");
  EXPECT_EQ(errorOf([&] { readImage(bad); }),
            bad.string() + ": not a readable image (PNG: chunk IDAT is corrupt (CRC mismatch))");
  EXPECT_EQ(errorOf([&] { readImage(text); }),
            text.string() + ": not a readable image (not PNG, JPEG, TIFF, BMP, WebP or PBM/PGM/PPM/PAM)");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  const std::string jpeg = encode(".jpg", pattern(64, 64, CV_8UC1));
  EXPECT_EQ(errorOf([&] { checkedImageHeader(jpeg.substr(0, 10), "j.jpg"); }),
            "j.jpg: not a readable image (JPEG: truncated)");
  EXPECT_EQ(errorOf([&] { checkedImageHeader("P5\n12\n", "h.pgm"); }), "h.pgm: not a readable image (PNM: header cut off)");
}

}  // namespace
}  // namespace fslab
