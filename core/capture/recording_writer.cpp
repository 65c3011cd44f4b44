#include "core/capture/recording_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cstring>
#include <ctime>

#include <opencv2/imgcodecs.hpp>

#include "core/io/recording.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace fslab {
namespace fs = std::filesystem;
namespace {

std::string frameName(long index, const std::string& ext) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06ld.%s", index, ext.c_str());
  return buf;
}

// Writes all of `data` to a new file, optionally synced; throws std::runtime_error.
void writeWhole(const fs::path& path, const std::vector<unsigned char>& data, bool sync) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot create: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      throw std::runtime_error(path.string() + ": write failed: " + std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  if (sync) ::fsync(fd);
  if (::close(fd) != 0) throw std::runtime_error(path.string() + ": close failed: " + std::strerror(errno));
}

}  // namespace

nlohmann::json toJson(const SourceEvent& e) {
  return {{"kind", toString(e.kind)}, {"camera", e.camera}, {"message", e.message}, {"time", isoTimeUtc(e.t_ns)}};
}

std::string isoTimeUtc(std::int64_t epoch_ns) {
  const std::time_t secs = static_cast<std::time_t>(epoch_ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>((epoch_ns / 1'000'000) % 1000));
  return out;
}

RecordingWriter::RecordingWriter(const fs::path& dir, const CaptureSettings& source, nlohmann::json session,
                                 RecordingOptions options)
    : dir_(dir), options_(std::move(options)), mixed_(source.mixed) {
  if (options_.image_format != "png" && options_.image_format != "pgm")
    throw InputError("recording image format '" + options_.image_format + "': expected png or pgm");
  std::error_code ec;
  if (fs::exists(dir_) && !fs::is_empty(dir_))
    throw InputError(dir_.string() + ": exists and is not empty (a recording needs a new folder)");
  fs::create_directories(dir_, ec);
  if (ec) throw InputError(dir_.string() + ": cannot create folder: " + ec.message());
  for (const char* sub : mixed_ ? std::vector<const char*>{"mixed"} : std::vector<const char*>{"left", "right"}) {
    fs::create_directories(dir_ / sub, ec);
    if (ec) throw InputError((dir_ / sub).string() + ": cannot create folder: " + ec.message());
  }
  if (session.is_null()) session = nlohmann::json::object();
  const std::int64_t now = epochNowNs();
  start_ns_ = now;
  session["source"] = source.source;
  session["source_settings"] = source.settings;
  session["mixed"] = source.mixed;
  session["swap_fields"] = source.swap_fields;
  session["timestamps"] = source.timestamps;
  session["image_format"] = options_.image_format;
  session["start_time"] = isoTimeUtc(now);
  session["start_time_ns"] = now;
  session_ = std::move(session);
  writeFileAtomic(dir_ / "session.json", session_.dump(2) + "\n");
  csv_ = std::fopen((dir_ / "frames.csv").c_str(), "wb");
  if (!csv_) throw InputError((dir_ / "frames.csv").string() + ": cannot create: " + std::strerror(errno));
  std::fprintf(csv_, "%s\n", mixed_ ? kMixedFramesHeader : kStereoFramesHeader);
  std::fflush(csv_);
  thread_ = std::thread([this] { run(); });
}

RecordingWriter::~RecordingWriter() {
  try {
    finish();
  } catch (...) {
  }
}

bool RecordingWriter::push(const StereoFrame& frame) {
  std::lock_guard lock(mutex_);
  if (closing_ || !error_.empty() || queue_.size() >= options_.queue_capacity) {
    ++dropped_;
    return false;
  }
  queue_.push_back(frame);
  cv_.notify_one();
  return true;
}

std::string RecordingWriter::error() const {
  std::lock_guard lock(const_cast<std::mutex&>(mutex_));
  return error_;
}

void RecordingWriter::run() {
  for (;;) {
    StereoFrame frame;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      writeFrame(frame);
      ++written_;
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      if (error_.empty()) error_ = e.what();
      dropped_ += 1 + static_cast<long>(queue_.size());
      queue_.clear();
      return;
    }
  }
}

void RecordingWriter::writeImage(const fs::path& rel, const cv::Mat& image) {
  std::vector<unsigned char> data;
  std::vector<int> params;
  if (options_.image_format == "png") params = {cv::IMWRITE_PNG_COMPRESSION, options_.png_compression};
  if (!cv::imencode("." + options_.image_format, image, data, params))
    throw std::runtime_error((dir_ / rel).string() + ": cannot encode the image");
  const fs::path final_path = dir_ / rel;
  fs::path tmp = final_path;
  tmp += ".part";
  writeWhole(tmp, data, options_.durable);
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec) throw std::runtime_error(final_path.string() + ": cannot rename into place: " + ec.message());
}

void RecordingWriter::writeFrame(const StereoFrame& f) {
  const std::string name = frameName(f.index, options_.image_format);
  char row[512];
  if (mixed_) {
    const std::string rel = "mixed/" + name;
    writeImage(rel, f.mixed);
    std::snprintf(row, sizeof row, "%ld,%" PRId64 ",%s\n", f.index, f.t_left_ns, rel.c_str());
  } else {
    const std::string l = "left/" + name, r = "right/" + name;
    writeImage(l, f.left);
    writeImage(r, f.right);
    std::snprintf(row, sizeof row, "%ld,%" PRId64 ",%" PRId64 ",%s,%s\n", f.index, f.t_left_ns, f.t_right_ns,
                  l.c_str(), r.c_str());
  }
  // The images are in place: now the row, in one write, flushed.
  if (std::fputs(row, csv_) < 0 || std::fflush(csv_) != 0)
    throw std::runtime_error((dir_ / "frames.csv").string() + ": append failed: " + std::strerror(errno));
  if (options_.durable) ::fsync(fileno(csv_));
}

void RecordingWriter::finish(const nlohmann::json& stats) {
  {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
    closing_ = true;
    cv_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
  if (csv_) std::fclose(csv_);
  csv_ = nullptr;
  session_["end_time"] = isoTimeUtc(epochNowNs());
  session_["frames_written"] = written_.load();
  session_["frames_dropped_by_writer"] = dropped_.load();
  if (!error_.empty()) session_["write_error"] = error_;
  if (!stats.is_null()) session_["capture_stats"] = stats;
  writeFileAtomic(dir_ / "session.json", session_.dump(2) + "\n");
}

}  // namespace fslab
