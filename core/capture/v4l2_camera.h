// V4L2 backend: video capture devices (/dev/video*) through plain V4L2 ioctls, with mmap
// streaming. Formats: GREY (8-bit grey), YUYV (its luma is the grey image) and MJPG
// (decoded to grey; frames without Huffman tables, as many UVC cameras send them, get
// the JPEG standard's default tables). The frame rate is set with VIDIOC_S_PARM.
// Timestamps: the driver's (CLOCK_MONOTONIC for every current driver), mapped to the Unix
// epoch with the offset between CLOCK_REALTIME and CLOCK_MONOTONIC at stream start.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "core/capture/camera_stream.h"

namespace fslab {

struct V4l2Format {
  std::string fourcc;       // "GREY", "YUYV", "MJPG", ...
  std::string description;  // the driver's
  std::vector<std::pair<int, int>> sizes;  // discrete sizes; empty when stepwise
  bool supported = false;   // this backend can convert it
};

struct V4l2DeviceInfo {
  std::string path, driver, card, bus;
  bool capture = false;     // a video capture node (single-planar)
  std::vector<V4l2Format> formats;
};

// Every /dev/video* node that opens, in name order (capture nodes and others).
std::vector<V4l2DeviceInfo> listV4l2Devices();
// One node; throws InputError naming the path if it cannot be opened or queried.
V4l2DeviceInfo queryV4l2Device(const std::string& path);

struct V4l2Options {
  std::string fourcc;       // "" = GREY if offered, else YUYV, else MJPG
  int width = 0, height = 0;  // 0 = leave the device's
  double fps = 0;           // 0 = leave
  int buffers = 4;
  nlohmann::json toJson() const;
};

StreamFactory v4l2Camera(const std::string& path, V4l2Options options);

// Decodes one MJPEG frame to 8-bit grey; empty if it is not a complete JPEG image.
cv::Mat decodeMjpegFrame(const unsigned char* data, std::size_t size);
// The luma of a YUYV (Y0 U Y1 V) image.
cv::Mat yuyvToGrey(const unsigned char* data, int width, int height, int bytes_per_line);

}  // namespace fslab
