// The V4L2 backend against the kernel's vivid driver, run inside a qemu VM by
// run-vm-test.sh (vivid: n_devs=2 node_types=0x101,0x101, i.e. two instances, each with
// a capture node and an output node). On a machine without vivid every test skips.
//  - formats are enumerated, frames captured (GREY, YUYV);
//  - known frames streamed into an output node come back identical through vivid's
//    loop_video (HDMI output and HDMI input with the same timings, no OSD text);
//  - two capture devices are paired, recorded and replayed.
#include <fcntl.h>
#include <linux/v4l2-dv-timings.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "core/capture/detached_jobs.h"
#include "core/capture/camera_source.h"
#include "core/capture/recording_writer.h"
#include "core/capture/replay_source.h"
#include "core/capture/v4l2_camera.h"

namespace fslab {
namespace {

using namespace std::chrono_literals;

struct Nodes {
  std::vector<std::string> capture, output;  // vivid nodes by instance order
};

Nodes vividNodes() {
  Nodes n;
  for (int i = 0; i < 16; ++i) {
    const std::string path = "/dev/video" + std::to_string(i);
    const int fd = ::open(path.c_str(), O_RDWR);
    if (fd < 0) continue;
    v4l2_capability cap{};
    if (ioctl(fd, VIDIOC_QUERYCAP, &cap) == 0 && std::strcmp(reinterpret_cast<char*>(cap.driver), "vivid") == 0) {
      if (cap.device_caps & V4L2_CAP_VIDEO_CAPTURE) n.capture.push_back(path);
      if (cap.device_caps & V4L2_CAP_VIDEO_OUTPUT) n.output.push_back(path);
    }
    ::close(fd);
  }
  return n;
}

class Vivid : public ::testing::Test {
 protected:
  void SetUp() override {
    nodes_ = vividNodes();
    if (nodes_.capture.size() < 2 || nodes_.output.size() < 2)
      GTEST_SKIP() << "needs vivid with n_devs=2 node_types=0x101,0x101 (run by tests/vm/run-vm-test.sh)";
  }
  void TearDown() override { EXPECT_TRUE(waitForBackgroundJobs(30s)); }
  Nodes nodes_;
};

// Control id by its name ("Loop Video", "OSD Text Mode"), 0 if there is none.
std::uint32_t controlId(int fd, const std::string& name) {
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0) {
    if (name == reinterpret_cast<const char*>(q.name)) return q.id;
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  return 0;
}

bool setControl(int fd, const std::string& name, int value) {
  v4l2_control c{controlId(fd, name), value};
  return c.id && ioctl(fd, VIDIOC_S_CTRL, &c) == 0;
}

// Selects the input (or output) whose name contains `what`.
bool selectPort(int fd, bool output, const std::string& what) {
  for (std::uint32_t i = 0; i < 16; ++i) {
    std::string name;
    if (output) {
      v4l2_output o{};
      o.index = i;
      if (ioctl(fd, VIDIOC_ENUMOUTPUT, &o) != 0) break;
      name = reinterpret_cast<char*>(o.name);
    } else {
      v4l2_input in{};
      in.index = i;
      if (ioctl(fd, VIDIOC_ENUMINPUT, &in) != 0) break;
      name = reinterpret_cast<char*>(in.name);
    }
    if (name.find(what) != std::string::npos) {
      int idx = static_cast<int>(i);
      return ioctl(fd, output ? VIDIOC_S_OUTPUT : VIDIOC_S_INPUT, &idx) == 0;
    }
  }
  return false;
}

bool selectWebcam(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR);
  const bool ok = fd >= 0 && selectPort(fd, false, "Webcam");
  if (fd >= 0) ::close(fd);
  return ok;
}

TEST_F(Vivid, FormatsAreEnumerated) {
  const auto devices = listV4l2Devices();
  int vivid_capture = 0;
  for (const auto& d : devices) {
    if (d.driver != "vivid" || !d.capture) continue;
    ++vivid_capture;
    std::set<std::string> supported;
    for (const auto& f : d.formats)
      if (f.supported) supported.insert(f.fourcc);
    EXPECT_TRUE(supported.count("GREY")) << d.path;
    EXPECT_TRUE(supported.count("YUYV")) << d.path;
    EXPECT_FALSE(supported.count("MJPG")) << d.path << ": vivid has no MJPEG";
    bool has_640 = false;
    for (const auto& f : d.formats)
      for (auto [w, h] : f.sizes) has_640 |= f.fourcc == "YUYV" && w == 640 && h == 480;
    EXPECT_TRUE(has_640) << d.path << ": webcam input sizes";
  }
  EXPECT_EQ(vivid_capture, 2);
}

TEST_F(Vivid, CapturesGreyAndYuyvFramesWithDriverTimestamps) {
  ASSERT_TRUE(selectWebcam(nodes_.capture[0]));
  for (const char* fourcc : {"GREY", "YUYV"}) {
    V4l2Options o;
    o.fourcc = fourcc;
    o.width = 640;
    o.height = 480;
    o.fps = 25;
    auto stream = v4l2Camera(nodes_.capture[0], o)();
    EXPECT_DOUBLE_EQ(stream->frameRate(), 25.0);
    stream->start();
    std::uint64_t last_id = 0;
    std::int64_t last_t = 0;
    int got = 0;
    for (int i = 0; i < 50 && got < 10; ++i) {
      StreamPop p = stream->pop(1000ms);
      if (p.status != StreamPop::Status::Frame) continue;
      ASSERT_TRUE(p.frame.complete);
      EXPECT_EQ(p.frame.image.size(), cv::Size(640, 480));
      EXPECT_EQ(p.frame.image.type(), CV_8UC1);
      // CLOCK_MONOTONIC mapped to the epoch: near the host's time, advancing.
      EXPECT_LT(std::llabs(p.frame.device_t_ns - p.frame.host_t_ns), 1'000'000'000);
      if (got) {
        EXPECT_GT(p.frame.frame_id, last_id);
        EXPECT_GT(p.frame.device_t_ns, last_t);
      }
      last_id = p.frame.frame_id;
      last_t = p.frame.device_t_ns;
      ++got;
    }
    EXPECT_EQ(got, 10) << fourcc;
    stream->stop();
  }
}

// Frame k of the known sequence, YUYV: Y = (x + 3 y + 37 k) mod 256, U = 64 + k, V = 192 - k.
void fillKnown(unsigned char* p, int w, int h, int stride, int k) {
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      p[y * stride + 2 * x] = static_cast<unsigned char>((x + 3 * y + 37 * k) & 0xFF);
      p[y * stride + 2 * x + 1] = static_cast<unsigned char>(x % 2 ? 192 - k : 64 + k);
    }
}

cv::Mat knownLuma(int w, int h, int k) {
  cv::Mat m(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<uchar>(y, x) = static_cast<uchar>((x + 3 * y + 37 * k) & 0xFF);
  return m;
}

TEST_F(Vivid, KnownFramesThroughLoopVideoComeBackIdentical) {
  const std::string cap_path = nodes_.capture[1], out_path = nodes_.output[1];
  const int w = 640, h = 480, kFrames = 6;
  const int cap = ::open(cap_path.c_str(), O_RDWR);
  const int out = ::open(out_path.c_str(), O_RDWR);
  ASSERT_GE(cap, 0);
  ASSERT_GE(out, 0);
  ASSERT_TRUE(selectPort(cap, false, "HDMI")) << "no HDMI input on " << cap_path;
  ASSERT_TRUE(selectPort(out, true, "HDMI")) << "no HDMI output on " << out_path;
  v4l2_dv_timings t = V4L2_DV_BT_CEA_640X480P59_94;
  ASSERT_EQ(ioctl(cap, VIDIOC_S_DV_TIMINGS, &t), 0) << std::strerror(errno);
  t = V4L2_DV_BT_CEA_640X480P59_94;
  ASSERT_EQ(ioctl(out, VIDIOC_S_DV_TIMINGS, &t), 0) << std::strerror(errno);
  v4l2_format cf{};
  cf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  ASSERT_EQ(ioctl(cap, VIDIOC_G_FMT, &cf), 0);
  cf.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
  cf.fmt.pix.width = w;
  cf.fmt.pix.height = h;
  cf.fmt.pix.field = V4L2_FIELD_NONE;
  ASSERT_EQ(ioctl(cap, VIDIOC_S_FMT, &cf), 0);
  v4l2_format of{};
  of.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  ASSERT_EQ(ioctl(out, VIDIOC_G_FMT, &of), 0);
  of.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
  of.fmt.pix.width = w;
  of.fmt.pix.height = h;
  of.fmt.pix.field = V4L2_FIELD_NONE;
  // Looping needs the same colour description on both sides.
  of.fmt.pix.colorspace = cf.fmt.pix.colorspace;
  of.fmt.pix.xfer_func = cf.fmt.pix.xfer_func;
  of.fmt.pix.ycbcr_enc = cf.fmt.pix.ycbcr_enc;
  of.fmt.pix.quantization = cf.fmt.pix.quantization;
  ASSERT_EQ(ioctl(out, VIDIOC_S_FMT, &of), 0);
  ASSERT_EQ(of.fmt.pix.width, static_cast<unsigned>(w));
  ASSERT_TRUE(setControl(cap, "OSD Text Mode", 2));
  ASSERT_TRUE(setControl(cap, "Loop Video", 1));

  // The output side: mmap buffers, filled with the known frames in turn.
  v4l2_requestbuffers req{};
  req.count = 4;
  req.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  req.memory = V4L2_MEMORY_MMAP;
  ASSERT_EQ(ioctl(out, VIDIOC_REQBUFS, &req), 0);
  std::vector<std::pair<unsigned char*, std::size_t>> maps;
  int next_k = 0;
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = i;
    ASSERT_EQ(ioctl(out, VIDIOC_QUERYBUF, &b), 0);
    void* p = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, out, b.m.offset);
    ASSERT_NE(p, MAP_FAILED);
    maps.emplace_back(static_cast<unsigned char*>(p), b.length);
    fillKnown(maps.back().first, w, h, static_cast<int>(of.fmt.pix.bytesperline), next_k++ % kFrames);
    b.bytesused = of.fmt.pix.sizeimage;
    ASSERT_EQ(ioctl(out, VIDIOC_QBUF, &b), 0);
  }
  int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  ASSERT_EQ(ioctl(out, VIDIOC_STREAMON, &type), 0);
  std::atomic<bool> stop{false};
  std::thread feeder([&] {
    while (!stop) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
      b.memory = V4L2_MEMORY_MMAP;
      if (ioctl(out, VIDIOC_DQBUF, &b) != 0) {
        std::this_thread::sleep_for(2ms);
        continue;
      }
      fillKnown(maps[b.index].first, w, h, static_cast<int>(of.fmt.pix.bytesperline), next_k++ % kFrames);
      b.bytesused = of.fmt.pix.sizeimage;
      ioctl(out, VIDIOC_QBUF, &b);
    }
  });

  // The capture side through the backend under test (it leaves input and timings alone).
  V4l2Options o;
  o.fourcc = "YUYV";
  o.width = w;
  o.height = h;
  auto stream = v4l2Camera(cap_path, o)();
  stream->start();
  std::vector<cv::Mat> known;
  for (int k = 0; k < kFrames; ++k) known.push_back(knownLuma(w, h, k));
  std::set<int> seen;
  int frames = 0, identical = 0;
  for (int i = 0; i < 200 && frames < 40; ++i) {
    StreamPop p = stream->pop(1000ms);
    if (p.status != StreamPop::Status::Frame || !p.frame.complete) continue;
    ++frames;
    for (int k = 0; k < kFrames; ++k)
      if (cv::norm(p.frame.image, known[k], cv::NORM_INF) == 0) {
        ++identical;
        seen.insert(k);
        break;
      }
  }
  stream->stop();
  stop = true;
  feeder.join();
  ioctl(out, VIDIOC_STREAMOFF, &type);
  for (auto& [p, len] : maps) munmap(p, len);
  ::close(out);
  ::close(cap);
  EXPECT_EQ(frames, 40);
  EXPECT_EQ(identical, frames) << "captured frames that are not one of the known frames";
  EXPECT_GE(seen.size(), 3u);
  std::printf("loop_video: %d frames captured, %d identical to a known frame, %zu distinct\n", frames, identical,
              seen.size());
}

TEST_F(Vivid, TwoDevicesArePairedRecordedAndReplayed) {
  ASSERT_TRUE(selectWebcam(nodes_.capture[0]));
  ASSERT_TRUE(selectWebcam(nodes_.capture[1]));
  V4l2Options o;
  o.fourcc = "GREY";
  o.width = 640;
  o.height = 480;
  o.fps = 25;
  CameraSourceOptions co;
  co.source = "v4l2:" + nodes_.capture[0] + "," + nodes_.capture[1];
  auto src = makeStereoCameraSource(v4l2Camera(nodes_.capture[0], o), v4l2Camera(nodes_.capture[1], o), co);
  src->start();
  const std::filesystem::path dir = "/tmp/fslab_vm_pairs";
  std::filesystem::remove_all(dir);
  std::vector<StereoFrame> frames;
  {
    RecordingWriter writer(dir, src->settings(), nullptr);
    for (int i = 0; i < 200 && frames.size() < 20; ++i) {
      PopResult p = src->pop(1000ms);
      if (p.status != PopStatus::Frame) continue;
      frames.push_back(p.frame);
      writer.push(p.frame);
    }
    src->stop();
    writer.finish(src->stats().toJson());
    EXPECT_EQ(writer.written(), 20);
  }
  const CaptureStats st = src->stats();
  EXPECT_EQ(frames.size(), 20u);
  EXPECT_EQ(st.incomplete_left + st.incomplete_right, 0);
  EXPECT_LE(st.skew_max_ns, 20'000'000);  // within the tolerance: half a period at 25 fps
  EXPECT_EQ(src->settings().timestamps, "device");
  std::printf("two vivid devices: %ld pairs, skew max %.2f ms mean %.2f ms, unpaired %ld/%ld\n", st.pairs,
              st.skew_max_ns / 1e6, st.skew_mean_ns / 1e6, st.unpaired_left, st.unpaired_right);
  auto replay = makeReplaySource(dir);
  replay->start();
  for (const auto& f : frames) {
    PopResult r = replay->pop(100ms);
    ASSERT_EQ(r.status, PopStatus::Frame);
    EXPECT_EQ(r.frame.t_left_ns, f.t_left_ns);
    EXPECT_EQ(r.frame.t_right_ns, f.t_right_ns);
    EXPECT_EQ(cv::norm(r.frame.left, f.left, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(r.frame.right, f.right, cv::NORM_INF), 0.0);
  }
}

TEST_F(Vivid, MixedSourceSplitsOneDevicesFrames) {
  ASSERT_TRUE(selectWebcam(nodes_.capture[0]));
  V4l2Options o;
  o.fourcc = "GREY";
  o.width = 640;
  o.height = 480;
  CameraSourceOptions co;
  co.swap_fields = true;
  auto src = makeMixedCameraSource(v4l2Camera(nodes_.capture[0], o), co);
  src->start();
  PopResult p;
  for (int i = 0; i < 20 && p.status != PopStatus::Frame; ++i) p = src->pop(1000ms);
  ASSERT_EQ(p.status, PopStatus::Frame);
  ASSERT_EQ(p.frame.mixed.rows, 480);
  EXPECT_EQ(p.frame.left.rows, 240);
  // swap_fields: the left image is the odd rows.
  EXPECT_EQ(cv::norm(p.frame.left.row(5), p.frame.mixed.row(11), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(p.frame.right.row(5), p.frame.mixed.row(10), cv::NORM_INF), 0.0);
  src->stop();
}

}  // namespace
}  // namespace fslab
