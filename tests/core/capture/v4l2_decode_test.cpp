// The V4L2 backend's conversions on known frames: MJPEG (with and without Huffman
// tables, truncated, padded as drivers pad their buffers) against OpenCV's own decoder
// of the same complete file, and YUYV luma. vivid (the VM test) has no MJPEG format.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/capture/v4l2_camera.h"

namespace fslab {
namespace {

// A grey test picture with structure at every scale.
cv::Mat knownPicture() {
  cv::Mat m(120, 160, CV_8UC3);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      m.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uchar>((r * 3) ^ c), static_cast<uchar>(c * 2),
                                        static_cast<uchar>((r + c) % 256));
  cv::circle(m, {80, 60}, 30, cv::Scalar(255, 255, 255), 3);
  return m;
}

// Removes every DHT segment before the first scan, as many UVC cameras send MJPEG.
std::vector<unsigned char> withoutHuffmanTables(const std::vector<unsigned char>& jpg) {
  std::vector<unsigned char> out(jpg.begin(), jpg.begin() + 2);
  std::size_t i = 2;
  while (jpg[i] == 0xFF && jpg[i + 1] != 0xDA) {
    const std::size_t len = (jpg[i + 2] << 8) | jpg[i + 3];
    if (jpg[i + 1] != 0xC4) out.insert(out.end(), jpg.begin() + i, jpg.begin() + i + 2 + len);
    i += 2 + len;
  }
  out.insert(out.end(), jpg.begin() + i, jpg.end());
  return out;
}

class MjpegDecode : public ::testing::TestWithParam<bool> {};  // colour or grey JPEG

TEST_P(MjpegDecode, MatchesOpenCvOnTheCompleteFile) {
  cv::Mat pic = knownPicture();
  if (!GetParam()) cv::cvtColor(pic, pic, cv::COLOR_BGR2GRAY);
  std::vector<unsigned char> jpg;
  ASSERT_TRUE(cv::imencode(".jpg", pic, jpg, {cv::IMWRITE_JPEG_QUALITY, 90}));
  const cv::Mat expected = cv::imdecode(jpg, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(expected.empty());

  const cv::Mat got = decodeMjpegFrame(jpg.data(), jpg.size());
  ASSERT_EQ(got.size(), expected.size());
  EXPECT_EQ(cv::norm(got, expected, cv::NORM_INF), 0.0);

  const auto bare = withoutHuffmanTables(jpg);
  ASSERT_LT(bare.size(), jpg.size());
  const cv::Mat got_bare = decodeMjpegFrame(bare.data(), bare.size());
  ASSERT_EQ(got_bare.size(), expected.size());
  EXPECT_EQ(cv::norm(got_bare, expected, cv::NORM_INF), 0.0);

  // Drivers hand out the whole buffer: zeros after the end-of-image marker.
  std::vector<unsigned char> padded = jpg;
  padded.resize(jpg.size() + 4096, 0);
  const cv::Mat got_padded = decodeMjpegFrame(padded.data(), padded.size());
  ASSERT_FALSE(got_padded.empty());
  EXPECT_EQ(cv::norm(got_padded, expected, cv::NORM_INF), 0.0);
}

TEST_P(MjpegDecode, ATruncatedFrameIsNotAnImage) {
  cv::Mat pic = knownPicture();
  if (!GetParam()) cv::cvtColor(pic, pic, cv::COLOR_BGR2GRAY);
  std::vector<unsigned char> jpg;
  cv::imencode(".jpg", pic, jpg);
  EXPECT_TRUE(decodeMjpegFrame(jpg.data(), jpg.size() / 2).empty());
  EXPECT_TRUE(decodeMjpegFrame(jpg.data(), 3).empty());
  std::vector<unsigned char> not_jpeg(1000, 0x55);
  EXPECT_TRUE(decodeMjpegFrame(not_jpeg.data(), not_jpeg.size()).empty());
}

INSTANTIATE_TEST_SUITE_P(ColourAndGrey, MjpegDecode, ::testing::Values(true, false));

TEST(Yuyv, LumaIsEveryOtherByteRespectingTheStride) {
  const int w = 6, h = 3, stride = 16;  // 12 bytes of pixels + 4 of padding per line
  std::vector<unsigned char> buf(stride * h, 0xEE);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      buf[r * stride + 2 * c] = static_cast<unsigned char>(10 * r + c);  // Y
      buf[r * stride + 2 * c + 1] = 128;                                  // U or V
    }
  const cv::Mat g = yuyvToGrey(buf.data(), w, h, stride);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) EXPECT_EQ(g.at<uchar>(r, c), 10 * r + c);
}

}  // namespace
}  // namespace fslab
