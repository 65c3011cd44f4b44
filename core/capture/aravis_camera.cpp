#include "core/capture/aravis_camera.h"
#include "core/capture/frame_source.h"

#include <arv.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace fslab {
namespace {

// Aravis's device list is process-global: discovery and opening are serialised.
std::mutex& discoveryMutex() {
  static std::mutex m;
  return m;
}

// Throws InputError if `err` is set, naming the camera and what was being done.
void check(GError* err, const std::string& id, const std::string& what) {
  if (!err) return;
  std::string msg = "aravis camera '" + id + "': " + what + ": " + err->message;
  g_clear_error(&err);
  throw InputError(msg);
}

class AravisStream : public CameraStream {
 public:
  AravisStream(const std::string& id, const AravisOptions& o) : id_(id), options_(o) {
    GError* err = nullptr;
    {
      std::lock_guard lock(discoveryMutex());
      camera_ = arv_camera_new(id.c_str(), &err);
    }
    if (!camera_) {
      std::string msg = "aravis camera '" + id + "': not found";
      if (err) msg += std::string(" (") + err->message + ")";
      g_clear_error(&err);
      throw InputError(msg);
    }
    try {
      configure();
    } catch (...) {
      g_object_unref(camera_);
      throw;
    }
  }

  ~AravisStream() override { release(); }

  std::string id() const override { return id_; }

  void start() override {
    GError* err = nullptr;
    stream_ = arv_camera_create_stream(camera_, nullptr, nullptr, &err);
    check(err, id_, "creating the stream");
    if (ARV_IS_GV_STREAM(stream_))
      g_object_set(stream_, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_FIXED, "socket-buffer-size",
                   options_.socket_buffer_bytes, nullptr);
    const guint payload = arv_camera_get_payload(camera_, &err);
    check(err, id_, "reading the payload size");
    payload_ = payload;
    const int n = options_.buffers > 0 ? options_.buffers
                                       : std::max(8, static_cast<int>(std::ceil(fps_ * 0.5)));
    for (int i = 0; i < n; ++i) arv_stream_push_buffer(stream_, arv_buffer_new(payload, nullptr));
    arv_camera_start_acquisition(camera_, &err);
    check(err, id_, "starting acquisition");
    acquiring_ = true;
  }

  StreamPop pop(std::chrono::milliseconds timeout) override {
    StreamPop p;
    if (!stream_) return p;
    if (control_lost_) {
      p.status = StreamPop::Status::Lost;
      return p;
    }
    ArvBuffer* b = arv_stream_timeout_pop_buffer(stream_, static_cast<guint64>(timeout.count()) * 1000);
    if (!b) return p;
    p.status = StreamPop::Status::Frame;
    MonoFrame& f = p.frame;
    f.frame_id = arv_buffer_get_frame_id(b);
    f.device_t_ns = static_cast<std::int64_t>(arv_buffer_get_timestamp(b));
    f.host_t_ns = static_cast<std::int64_t>(arv_buffer_get_system_timestamp(b));
    if (f.host_t_ns == 0) f.host_t_ns = epochNowNs();
    f.complete = arv_buffer_get_status(b) == ARV_BUFFER_STATUS_SUCCESS &&
                 arv_buffer_get_payload_type(b) == ARV_BUFFER_PAYLOAD_TYPE_IMAGE;
    if (f.complete) f.complete = convert(b, f.image);
    arv_stream_push_buffer(stream_, b);
    return p;
  }

  void stop() override { release(); }

  bool softwareTrigger() override {
    if (!options_.software_trigger || !camera_) return false;
    GError* err = nullptr;
    arv_camera_software_trigger(camera_, &err);
    const bool ok = !err;
    g_clear_error(&err);
    return ok;
  }

  nlohmann::json settings() const override { return settings_; }
  double frameRate() const override { return fps_; }
  bool gigeBlockIds() const override { return gige_; }

 private:
  void configure() {
    GError* err = nullptr;
    gige_ = arv_camera_is_gv_device(camera_);
    if (!options_.pixel_format.empty()) {
      arv_camera_set_pixel_format_from_string(camera_, options_.pixel_format.c_str(), &err);
      check(err, id_, "pixel format " + options_.pixel_format);
    }
    if (options_.width > 0 && options_.height > 0) {
      arv_camera_set_region(camera_, options_.x, options_.y, options_.width, options_.height, &err);
      check(err, id_, "region " + std::to_string(options_.width) + "x" + std::to_string(options_.height) +
                          "+" + std::to_string(options_.x) + "+" + std::to_string(options_.y));
    }
    if (options_.exposure_us > 0) {
      arv_camera_set_exposure_time(camera_, options_.exposure_us, &err);
      check(err, id_, "exposure");
    }
    if (options_.gain >= 0) {
      arv_camera_set_gain(camera_, options_.gain, &err);
      check(err, id_, "gain");
    }
    if (options_.software_trigger) {
      arv_camera_set_trigger(camera_, "Software", &err);
      check(err, id_, "software trigger");
    } else {
      // Free run; a camera without trigger features is free-running already.
      arv_camera_clear_triggers(camera_, &err);
      g_clear_error(&err);
      arv_camera_set_acquisition_mode(camera_, ARV_ACQUISITION_MODE_CONTINUOUS, &err);
      check(err, id_, "continuous acquisition");
    }
    if (options_.fps > 0) {
      arv_camera_set_frame_rate(camera_, options_.fps, &err);
      check(err, id_, "frame rate " + std::to_string(options_.fps));
    }
    fps_ = arv_camera_get_frame_rate(camera_, &err);
    g_clear_error(&err);
    if (!(fps_ > 0)) fps_ = options_.fps > 0 ? options_.fps : 25.0;
    if (gige_) {
      if (options_.packet_size > 0) {
        arv_camera_gv_set_packet_size(camera_, options_.packet_size, &err);
        check(err, id_, "packet size " + std::to_string(options_.packet_size));
      } else {
        arv_camera_gv_auto_packet_size(camera_, &err);
        g_clear_error(&err);  // cameras that cannot negotiate keep their size
      }
    }
    lost_handler_ = g_signal_connect(arv_camera_get_device(camera_), "control-lost",
                                     G_CALLBACK(&AravisStream::onControlLost), this);
    int x = 0, y = 0, w = 0, h = 0;
    arv_camera_get_region(camera_, &x, &y, &w, &h, &err);
    g_clear_error(&err);
    width_ = w;
    height_ = h;
    const char* fmt = arv_camera_get_pixel_format_as_string(camera_, &err);
    g_clear_error(&err);
    settings_ = options_.toJson();
    settings_["id"] = id_;
    settings_["region"] = {x, y, w, h};
    settings_["pixel_format"] = fmt ? fmt : "";
    settings_["fps"] = fps_;
    settings_["protocol"] = gige_ ? "GigEVision" : (arv_camera_is_uv_device(camera_) ? "USB3Vision" : "other");
  }

  static void onControlLost(ArvDevice*, gpointer self) {
    static_cast<AravisStream*>(self)->control_lost_ = true;
  }

  // Copies a complete buffer into `out` as grey; false if its size does not add up.
  bool convert(ArvBuffer* b, cv::Mat& out) const {
    size_t size = 0;
    const void* data = arv_buffer_get_image_data(b, &size);
    int w = arv_buffer_get_image_width(b);
    int h = arv_buffer_get_image_height(b);
    if (w <= 0 || h <= 0) {  // Aravis's in-process fake device reports no image size
      w = width_;
      h = height_;
    }
    const ArvPixelFormat fmt = arv_buffer_get_image_pixel_format(b);
    const int bytes = ARV_PIXEL_FORMAT_BIT_PER_PIXEL(fmt) / 8;
    if (!data || w <= 0 || h <= 0 || size < static_cast<size_t>(w) * h * std::max(bytes, 1)) return false;
    switch (fmt) {
      case ARV_PIXEL_FORMAT_MONO_8:
        cv::Mat(h, w, CV_8UC1, const_cast<void*>(data)).copyTo(out);
        return true;
      case ARV_PIXEL_FORMAT_MONO_16:
        cv::Mat(h, w, CV_16UC1, const_cast<void*>(data)).copyTo(out);
        return true;
      // GenICam names the first two pixels of the first row; OpenCV names the second and
      // third pixels of the second row: GenICam RG is OpenCV's BG, and so on.
      case ARV_PIXEL_FORMAT_BAYER_RG_8:
        cv::cvtColor(cv::Mat(h, w, CV_8UC1, const_cast<void*>(data)), out, cv::COLOR_BayerBG2GRAY);
        return true;
      case ARV_PIXEL_FORMAT_BAYER_BG_8:
        cv::cvtColor(cv::Mat(h, w, CV_8UC1, const_cast<void*>(data)), out, cv::COLOR_BayerRG2GRAY);
        return true;
      case ARV_PIXEL_FORMAT_BAYER_GR_8:
        cv::cvtColor(cv::Mat(h, w, CV_8UC1, const_cast<void*>(data)), out, cv::COLOR_BayerGB2GRAY);
        return true;
      case ARV_PIXEL_FORMAT_BAYER_GB_8:
        cv::cvtColor(cv::Mat(h, w, CV_8UC1, const_cast<void*>(data)), out, cv::COLOR_BayerGR2GRAY);
        return true;
      default:
        return false;  // not a format this backend converts: never handed on
    }
  }

  void release() {
    if (!camera_) return;
    if (lost_handler_) g_signal_handler_disconnect(arv_camera_get_device(camera_), lost_handler_);
    lost_handler_ = 0;
    if (acquiring_) {
      GError* err = nullptr;
      arv_camera_stop_acquisition(camera_, &err);
      g_clear_error(&err);
      acquiring_ = false;
    }
    if (stream_) g_object_unref(stream_);
    stream_ = nullptr;
    g_object_unref(camera_);
    camera_ = nullptr;
  }

  std::string id_;
  AravisOptions options_;
  ArvCamera* camera_ = nullptr;
  ArvStream* stream_ = nullptr;
  gulong lost_handler_ = 0;
  std::atomic<bool> control_lost_{false};
  bool acquiring_ = false, gige_ = false;
  double fps_ = 0;
  int width_ = 0, height_ = 0;
  guint payload_ = 0;
  nlohmann::json settings_;
};

}  // namespace

nlohmann::json AravisOptions::toJson() const {
  return {{"requested_pixel_format", pixel_format},
          {"requested_region", {x, y, width, height}},
          {"exposure_us", exposure_us},
          {"gain", gain},
          {"requested_fps", fps},
          {"packet_size", packet_size},
          {"trigger", software_trigger ? "software" : "free_run"},
          {"buffers", buffers},
          {"socket_buffer_bytes", socket_buffer_bytes}};
}

std::vector<AravisDeviceInfo> listAravisCameras() {
  std::lock_guard lock(discoveryMutex());
  arv_update_device_list();
  std::vector<AravisDeviceInfo> out;
  const unsigned n = arv_get_n_devices();
  auto str = [](const char* s) { return std::string(s ? s : ""); };
  for (unsigned i = 0; i < n; ++i)
    out.push_back({str(arv_get_device_id(i)), str(arv_get_device_vendor(i)), str(arv_get_device_model(i)),
                   str(arv_get_device_serial_nbr(i)), str(arv_get_device_protocol(i)),
                   str(arv_get_device_address(i))});
  return out;
}

StreamFactory aravisCamera(const std::string& id, AravisOptions options) {
  return [id, options]() -> std::unique_ptr<CameraStream> { return std::make_unique<AravisStream>(id, options); };
}

}  // namespace fslab
