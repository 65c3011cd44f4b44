#include "core/capture/v4l2_camera.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "core/util/error.h"

namespace fslab {
namespace {

std::string fourccString(std::uint32_t f) {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((f >> (8 * i)) & 0xFF);
  return s;
}

std::uint32_t fourccCode(const std::string& s) {
  if (s.size() != 4) throw InputError("v4l2: pixel format '" + s + "': expected four characters (GREY, YUYV, MJPG)");
  return v4l2_fourcc(s[0], s[1], s[2], s[3]);
}

bool convertible(std::uint32_t f) {
  return f == V4L2_PIX_FMT_GREY || f == V4L2_PIX_FMT_YUYV || f == V4L2_PIX_FMT_MJPEG || f == V4L2_PIX_FMT_JPEG;
}

int xioctl(int fd, unsigned long request, void* arg) {
  int r;
  do r = ioctl(fd, request, arg);
  while (r == -1 && errno == EINTR);
  return r;
}

std::int64_t clockNs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError("v4l2 device " + path + ": " + what + ": " + std::strerror(errno));
}

V4l2DeviceInfo query(int fd, const std::string& path) {
  V4l2DeviceInfo info;
  info.path = path;
  v4l2_capability cap{};
  if (xioctl(fd, VIDIOC_QUERYCAP, &cap) < 0) fail(path, "VIDIOC_QUERYCAP (not a V4L2 device?)");
  info.driver = reinterpret_cast<const char*>(cap.driver);
  info.card = reinterpret_cast<const char*>(cap.card);
  info.bus = reinterpret_cast<const char*>(cap.bus_info);
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  info.capture = (caps & V4L2_CAP_VIDEO_CAPTURE) && (caps & V4L2_CAP_STREAMING);
  if (!info.capture) return info;
  for (std::uint32_t i = 0;; ++i) {
    v4l2_fmtdesc d{};
    d.index = i;
    d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd, VIDIOC_ENUM_FMT, &d) < 0) break;
    V4l2Format f;
    f.fourcc = fourccString(d.pixelformat);
    f.description = reinterpret_cast<const char*>(d.description);
    f.supported = convertible(d.pixelformat);
    for (std::uint32_t k = 0;; ++k) {
      v4l2_frmsizeenum s{};
      s.index = k;
      s.pixel_format = d.pixelformat;
      if (xioctl(fd, VIDIOC_ENUM_FRAMESIZES, &s) < 0 || s.type != V4L2_FRMSIZE_TYPE_DISCRETE) break;
      f.sizes.emplace_back(s.discrete.width, s.discrete.height);
    }
    info.formats.push_back(std::move(f));
  }
  return info;
}

// The JPEG standard's default Huffman tables (ITU T.81, Annex K.3), taken from what this
// machine's libjpeg writes for a colour image (it uses exactly those tables unless asked
// to optimise them): every DHT segment of such a file, markers included.
const std::vector<unsigned char>& defaultHuffmanSegments() {
  static const std::vector<unsigned char> segments = [] {
    std::vector<unsigned char> jpg;
    cv::imencode(".jpg", cv::Mat(16, 16, CV_8UC3, cv::Scalar(10, 120, 200)), jpg);
    std::vector<unsigned char> dht;
    std::size_t i = 2;
    while (i + 4 <= jpg.size() && jpg[i] == 0xFF && jpg[i + 1] != 0xDA) {
      const std::size_t len = (jpg[i + 2] << 8) | jpg[i + 3];
      if (jpg[i + 1] == 0xC4) dht.insert(dht.end(), jpg.begin() + i, jpg.begin() + i + 2 + len);
      i += 2 + len;
    }
    return dht;
  }();
  return segments;
}

class V4l2Stream : public CameraStream {
 public:
  V4l2Stream(const std::string& path, const V4l2Options& o) : path_(path), options_(o) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) fail(path, "cannot open");
    try {
      configure();
    } catch (...) {
      ::close(fd_);
      fd_ = -1;
      throw;
    }
  }
  ~V4l2Stream() override { release(); }

  std::string id() const override { return path_; }
  double frameRate() const override { return fps_; }
  nlohmann::json settings() const override { return settings_; }

  void start() override {
    v4l2_requestbuffers req{};
    req.count = static_cast<std::uint32_t>(std::max(2, options_.buffers));
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0) fail(path_, "VIDIOC_REQBUFS (mmap streaming)");
    for (std::uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      b.index = i;
      if (xioctl(fd_, VIDIOC_QUERYBUF, &b) < 0) fail(path_, "VIDIOC_QUERYBUF");
      void* p = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
      if (p == MAP_FAILED) fail(path_, "mmap");
      maps_.push_back({p, b.length});
      if (xioctl(fd_, VIDIOC_QBUF, &b) < 0) fail(path_, "VIDIOC_QBUF");
    }
    realtime_minus_monotonic_ns_ = clockNs(CLOCK_REALTIME) - clockNs(CLOCK_MONOTONIC);
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) fail(path_, "VIDIOC_STREAMON");
    streaming_ = true;
  }

  StreamPop pop(std::chrono::milliseconds timeout) override {
    StreamPop p;
    pollfd pfd{fd_, POLLIN, 0};
    const int r = ::poll(&pfd, 1, static_cast<int>(timeout.count()));
    if (r == 0 || (r < 0 && errno == EINTR)) return p;
    if (r < 0 || (pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) ) {
      p.status = StreamPop::Status::Lost;
      return p;
    }
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
      if (errno == EAGAIN) return p;
      p.status = StreamPop::Status::Lost;  // ENODEV: unplugged
      return p;
    }
    p.status = StreamPop::Status::Frame;
    MonoFrame& f = p.frame;
    f.frame_id = b.sequence;
    f.host_t_ns = clockNs(CLOCK_REALTIME);
    const std::int64_t ts = static_cast<std::int64_t>(b.timestamp.tv_sec) * 1'000'000'000 +
                            static_cast<std::int64_t>(b.timestamp.tv_usec) * 1000;
    const bool monotonic = (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    f.device_t_ns = monotonic ? ts + realtime_minus_monotonic_ns_ : ts;
    f.complete = !(b.flags & V4L2_BUF_FLAG_ERROR) && b.index < maps_.size();
    if (f.complete) f.image = convert(static_cast<const unsigned char*>(maps_[b.index].first), b.bytesused);
    if (f.image.empty()) f.complete = false;
    if (xioctl(fd_, VIDIOC_QBUF, &b) < 0 && errno == ENODEV) {
      // The frame is good; the device is gone: the next pop says so.
    }
    return p;
  }

  void stop() override { release(); }

 private:
  void configure() {
    const V4l2DeviceInfo info = query(fd_, path_);
    if (!info.capture) throw InputError("v4l2 device " + path_ + ": not a video capture device with streaming");
    std::uint32_t want = 0;
    if (!options_.fourcc.empty()) {
      want = fourccCode(options_.fourcc);
      if (!convertible(want)) throw InputError("v4l2 device " + path_ + ": format " + options_.fourcc +
                                               " is not supported (GREY, YUYV, MJPG)");
      bool offered = false;
      for (auto& f : info.formats) offered |= f.fourcc == options_.fourcc;
      if (!offered) throw InputError("v4l2 device " + path_ + ": does not offer format " + options_.fourcc);
    } else {
      for (const char* pref : {"GREY", "YUYV", "MJPG"})
        for (auto& f : info.formats)
          if (!want && f.fourcc == pref) want = fourccCode(pref);
      if (!want) throw InputError("v4l2 device " + path_ + ": offers none of GREY, YUYV, MJPG");
    }
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_G_FMT, &fmt) < 0) fail(path_, "VIDIOC_G_FMT");
    fmt.fmt.pix.pixelformat = want;
    if (options_.width > 0 && options_.height > 0) {
      fmt.fmt.pix.width = static_cast<std::uint32_t>(options_.width);
      fmt.fmt.pix.height = static_cast<std::uint32_t>(options_.height);
    }
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if (xioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) fail(path_, "VIDIOC_S_FMT");
    if (fmt.fmt.pix.pixelformat != want)
      throw InputError("v4l2 device " + path_ + ": refused format " + fourccString(want));
    if (options_.width > 0 && (static_cast<int>(fmt.fmt.pix.width) != options_.width ||
                               static_cast<int>(fmt.fmt.pix.height) != options_.height))
      throw InputError("v4l2 device " + path_ + ": size " + std::to_string(options_.width) + "x" +
                       std::to_string(options_.height) + " not available (the driver offered " +
                       std::to_string(fmt.fmt.pix.width) + "x" + std::to_string(fmt.fmt.pix.height) + ")");
    pixfmt_ = want;
    width_ = static_cast<int>(fmt.fmt.pix.width);
    height_ = static_cast<int>(fmt.fmt.pix.height);
    stride_ = static_cast<int>(fmt.fmt.pix.bytesperline);
    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (options_.fps > 0) {
      parm.parm.capture.timeperframe.numerator = 1000;
      parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(std::lround(options_.fps * 1000));
      if (xioctl(fd_, VIDIOC_S_PARM, &parm) < 0) fail(path_, "VIDIOC_S_PARM (frame rate)");
    }
    parm = {};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fps_ = 0;
    if (xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator > 0)
      fps_ = static_cast<double>(parm.parm.capture.timeperframe.denominator) /
             parm.parm.capture.timeperframe.numerator;
    if (!(fps_ > 0)) fps_ = options_.fps > 0 ? options_.fps : 30.0;
    settings_ = options_.toJson();
    settings_["id"] = path_;
    settings_["driver"] = info.driver;
    settings_["card"] = info.card;
    settings_["pixel_format"] = fourccString(pixfmt_);
    settings_["size"] = {width_, height_};
    settings_["fps"] = fps_;
  }

  cv::Mat convert(const unsigned char* data, std::size_t used) const {
    switch (pixfmt_) {
      case V4L2_PIX_FMT_GREY:
        if (used < static_cast<std::size_t>(stride_) * (height_ - 1) + width_) return {};
        return cv::Mat(height_, width_, CV_8UC1, const_cast<unsigned char*>(data), stride_).clone();
      case V4L2_PIX_FMT_YUYV:
        if (used < static_cast<std::size_t>(stride_) * (height_ - 1) + 2 * width_) return {};
        return yuyvToGrey(data, width_, height_, stride_);
      default: {
        cv::Mat m = decodeMjpegFrame(data, used);
        if (m.cols != width_ || m.rows != height_) return {};
        return m;
      }
    }
  }

  void release() {
    if (fd_ < 0) return;
    if (streaming_) {
      int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      xioctl(fd_, VIDIOC_STREAMOFF, &type);
      streaming_ = false;
    }
    for (auto& [p, len] : maps_) munmap(p, len);
    maps_.clear();
    ::close(fd_);
    fd_ = -1;
  }

  std::string path_;
  V4l2Options options_;
  int fd_ = -1;
  std::uint32_t pixfmt_ = 0;
  int width_ = 0, height_ = 0, stride_ = 0;
  double fps_ = 0;
  bool streaming_ = false;
  std::int64_t realtime_minus_monotonic_ns_ = 0;
  std::vector<std::pair<void*, std::size_t>> maps_;
  nlohmann::json settings_;
};

}  // namespace

nlohmann::json V4l2Options::toJson() const {
  return {{"requested_pixel_format", fourcc},
          {"requested_size", {width, height}},
          {"requested_fps", fps},
          {"buffers", buffers}};
}

V4l2DeviceInfo queryV4l2Device(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail(path, "cannot open");
  try {
    V4l2DeviceInfo info = query(fd, path);
    ::close(fd);
    return info;
  } catch (...) {
    ::close(fd);
    throw;
  }
}

std::vector<V4l2DeviceInfo> listV4l2Devices() {
  namespace fs = std::filesystem;
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("video", 0) == 0) paths.push_back(e.path().string());
  }
  // /dev/video2 before /dev/video10.
  std::sort(paths.begin(), paths.end(), [](const std::string& a, const std::string& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  });
  std::vector<V4l2DeviceInfo> out;
  for (const auto& p : paths) {
    try {
      out.push_back(queryV4l2Device(p));
    } catch (const InputError&) {
      // A node that does not open (busy, permissions) is not listed.
    }
  }
  return out;
}

StreamFactory v4l2Camera(const std::string& path, V4l2Options options) {
  return [path, options]() -> std::unique_ptr<CameraStream> { return std::make_unique<V4l2Stream>(path, options); };
}

cv::Mat decodeMjpegFrame(const unsigned char* data, std::size_t size) {
  if (size < 4 || data[0] != 0xFF || data[1] != 0xD8) return {};
  // Look for Huffman tables before the first scan.
  bool has_dht = false;
  std::size_t sos = 0, i = 2;
  while (i + 4 <= size && data[i] == 0xFF) {
    const unsigned char marker = data[i + 1];
    if (marker == 0xDA) {
      sos = i;
      break;
    }
    if (marker == 0xC4) has_dht = true;
    i += 2 + ((data[i + 2] << 8) | data[i + 3]);
  }
  if (!sos) return {};
  // A truncated frame (the end-of-image marker missing) is not a complete image.
  std::size_t end = size;
  while (end > sos && data[end - 1] == 0) --end;  // drivers pad to the buffer size
  if (end < 2 || data[end - 2] != 0xFF || data[end - 1] != 0xD9) return {};
  std::vector<unsigned char> buf;
  if (has_dht) {
    buf.assign(data, data + end);
  } else {
    const auto& dht = defaultHuffmanSegments();
    buf.reserve(end + dht.size());
    buf.insert(buf.end(), data, data + sos);
    buf.insert(buf.end(), dht.begin(), dht.end());
    buf.insert(buf.end(), data + sos, data + end);
  }
  return cv::imdecode(buf, cv::IMREAD_GRAYSCALE);
}

cv::Mat yuyvToGrey(const unsigned char* data, int width, int height, int bytes_per_line) {
  cv::Mat grey(height, width, CV_8UC1);
  for (int r = 0; r < height; ++r) {
    const unsigned char* src = data + static_cast<std::size_t>(r) * bytes_per_line;
    unsigned char* dst = grey.ptr<unsigned char>(r);
    for (int c = 0; c < width; ++c) dst[c] = src[2 * c];
  }
  return grey;
}

}  // namespace fslab
