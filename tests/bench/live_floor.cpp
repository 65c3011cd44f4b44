// fslab-live-bench: the floor pipeline live, on every pair two GigE Vision cameras deliver
// (docs/performance.md, "Capture"; issue 5's live measurement).
//
// The cameras are Aravis's GigE Vision fake camera — the code arv-fake-gv-camera-0.8 runs
// (ArvGvFakeCamera: real GVCP/GVSP over loopback) — in a child process of this program, in
// a private network namespace (GV01 on 127.0.0.1, GV02 on 127.0.0.2, as the peer tests
// run them). The child is needed because the process arv-fake-gv-camera-0.8 has no option
// for a fill pattern: here each camera's fill pattern is the given stereo pair (e.g. the
// demo floor scene's left.png / right.png from `fslab-cli synth --scene floor`).
//
// The parent opens them as `aravis:Aravis-Fake-GV01,Aravis-Fake-GV02` (openSource, as
// fslab-cli record does) and runs FloorPipeline::process on each pair as `fslab-cli
// floor` does (sample grid, default or --params parameters). When the pipeline is slower
// than the cameras, pairs that arrived while it was busy are skipped (latest wins, as in
// the GUI) and counted. Reports the pipeline rate, pairs skipped, the source's counts, CPU
// (getrusage user + sys over wall for this process; the cameras' process from /proc).
//
// --size WxH fits the pair into W x H (scaled with INTER_AREA by min(W/w, H/h), centred,
// black padding) with the rig's intrinsics and masks changed alike, so that e.g. the
// 1536² floor scene becomes a 640×480 camera whose image circle fits the height.
//
// Exit: 0 done (with --check: pairs were processed, none incomplete, every pair equal to
// the fill images and its result equal to the offline result), 1 check failed or error,
// 2 bad arguments, 77 no private network namespace or no fake camera (ctest: skipped).
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <arv.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/capture/detached_jobs.h"
#include "core/capture/source_spec.h"
#include "core/floor/floor_pipeline.h"
#include "core/io/floor_params.h"
#include "core/io/image_io.h"
#include "core/io/rig.h"
#include "core/util/error.h"
#include "tests/core/capture/peer_support.h"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

namespace {

// ---- the cameras' process ------------------------------------------------------------

// The camera side's buffer reports no data size before it is filled (received size 0);
// it is allocated for the camera's payload, width x height at Mono8 — as Aravis's own
// default pattern assumes.
void fillFromImage(ArvBuffer* buffer, void* data, guint32, guint32, ArvPixelFormat format) {
  const cv::Mat& img = *static_cast<const cv::Mat*>(data);
  auto* out = static_cast<unsigned char*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
  const int w = arv_buffer_get_image_width(buffer), h = arv_buffer_get_image_height(buffer);
  if (!out || w <= 0 || h <= 0 || format != ARV_PIXEL_FORMAT_MONO_8) return;
  std::memset(out, 0, static_cast<size_t>(w) * h);
  const int cw = std::min(w, img.cols), ch = std::min(h, img.rows);
  for (int y = 0; y < ch; ++y) std::memcpy(out + static_cast<size_t>(y) * w, img.ptr(y), cw);
}

// Two GigE Vision fake cameras filled with the two images until SIGTERM/SIGINT.
int serveCameras(const std::string& left_path, const std::string& right_path) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // before Aravis starts its threads
  const cv::Mat left = cv::imread(left_path, cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread(right_path, cv::IMREAD_GRAYSCALE);
  if (left.empty() || right.empty()) {
    std::cerr << "serve-cameras: cannot read " << left_path << " / " << right_path << "\n";
    return 1;
  }
  ArvGvFakeCamera* gv01 = arv_gv_fake_camera_new("127.0.0.1", "GV01");
  ArvGvFakeCamera* gv02 = arv_gv_fake_camera_new("127.0.0.2", "GV02");
  if (!gv01 || !gv02 || !arv_gv_fake_camera_is_running(gv01) || !arv_gv_fake_camera_is_running(gv02)) {
    std::cerr << "serve-cameras: the fake cameras did not start\n";
    return 1;
  }
  arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(gv01), fillFromImage,
                                   const_cast<cv::Mat*>(&left));
  arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(gv02), fillFromImage,
                                   const_cast<cv::Mat*>(&right));
  int sig = 0;
  sigwait(&set, &sig);
  g_object_unref(gv01);
  g_object_unref(gv02);
  return 0;
}

// ---- the rig at another image size ---------------------------------------------------

// Scales by s (pixel centres at integers: the outer corner scales) and shifts by (dx, dy).
void fitCamera(fslab::RigCamera& cam, cv::Mat& image, int W, int H) {
  const double s = std::min(double(W) / cam.width, double(H) / cam.height);
  const int w = static_cast<int>(std::lround(cam.width * s)), h = static_cast<int>(std::lround(cam.height * s));
  const int dx = (W - w) / 2, dy = (H - h) / 2;
  const double sx = double(w) / cam.width, sy = double(h) / cam.height;
  auto fit = [&](const cv::Mat& m, int interp) {
    cv::Mat small, out(H, W, m.type(), cv::Scalar::all(0));
    cv::resize(m, small, cv::Size(w, h), 0, 0, interp);
    small.copyTo(out(cv::Rect(dx, dy, w, h)));
    return out;
  };
  image = fit(image, cv::INTER_AREA);
  if (!cam.mask.empty()) cam.mask = fit(cam.mask, cv::INTER_NEAREST);
  cam.mask_path.clear();
  cam.model.fx *= sx;
  cam.model.fy *= sy;
  cam.model.cx = (cam.model.cx + 0.5) * sx - 0.5 + dx;
  cam.model.cy = (cam.model.cy + 0.5) * sy - 0.5 + dy;
  cam.width = W;
  cam.height = H;
}

// ---- CPU -----------------------------------------------------------------------------

double selfCpuSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
}

// utime + stime of another process (fields 14 and 15 of /proc/PID/stat), in seconds.
double processCpuSeconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(f)), {});
  const auto p = text.rfind(')');
  if (p == std::string::npos) return 0;
  std::istringstream rest(text.substr(p + 2));
  std::string field;
  long long ut = 0, st = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) ut = std::stoll(field);
    if (i == 15) st = std::stoll(field);
  }
  return double(ut + st) / sysconf(_SC_CLK_TCK);
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// The same heights sample by sample (the pipeline is deterministic on the same pair).
bool sameHeights(const fslab::FloorResult& a, const fslab::FloorResult& b) {
  if (a.samples.size() != b.samples.size()) return false;
  for (size_t i = 0; i < a.samples.size(); ++i) {
    const fslab::FloorSample &p = a.samples[i], &q = b.samples[i];
    if (p.valid != q.valid || (p.valid && (p.disparity != q.disparity || p.point != q.point))) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--serve-cameras") return serveCameras(argv[2], argv[3]);

  CLI::App app{"the floor pipeline live on two GigE Vision fake cameras fed a stereo pair"};
  std::string rig_path, left_path, right_path, params_path, size, json_out;
  double seconds = 20, fps = 30, offline_seconds = 3;
  int packet_size = 8192;
  bool check = false;
  app.add_option("--rig", rig_path, "rig file (fslab.rig.v1)")->required();
  app.add_option("--left", left_path, "left image: the left camera's fill pattern")->required();
  app.add_option("--right", right_path, "right image: the right camera's fill pattern")->required();
  app.add_option("--params", params_path, "floor parameters (fslab.floor.v1); else fslab-cli floor's default");
  app.add_option("--size", size, "WxH: fit the pair and the rig into this image size");
  app.add_option("--seconds", seconds, "live measurement time (default 20)");
  app.add_option("--offline-seconds", offline_seconds, "pipeline alone on the pair first (default 3)");
  app.add_option("--fps", fps, "camera frame rate (default 30)");
  app.add_option("--packet-size", packet_size, "GigE packet size (default 8192)");
  app.add_option("--json", json_out, "write the figures as JSON");
  app.add_flag("--check", check, "exit 1 unless pairs were processed, none incomplete, all exact");
  CLI11_PARSE(app, argc, argv);

  // Before any thread exists (OpenCV's pool, Aravis).
  std::string why;
  if (!fslab::testing::enterPrivateNetwork(&why)) {
    std::cerr << "skipped: " << why << "\n";
    return 77;
  }

  try {
    fslab::Rig rig = fslab::readRig(rig_path);
    fslab::RigCamera& L = rig.left();
    fslab::RigCamera& R = rig.right();
    cv::Mat left = fslab::toGrey8(fslab::readImage(left_path), L, left_path);
    cv::Mat right = fslab::toGrey8(fslab::readImage(right_path), R, right_path);
    if (!size.empty()) {
      int W = 0, H = 0;
      if (std::sscanf(size.c_str(), "%dx%d", &W, &H) != 2 || W < 16 || H < 16 || W > 2048 || H > 2048)
        throw fslab::InputError("--size: give WxH within 16..2048 (the fake camera's sensor)");
      fitCamera(L, left, W, H);
      fitCamera(R, right, W, H);
    }
    fslab::FloorParams params;
    if (!params_path.empty()) {
      params = fslab::readFloorParams(params_path);
    } else {  // fslab-cli floor's default: the floor-plane rectification paper's target area
      params.target_area = fslab::TargetArea{Eigen::Vector3d(-0.4, 0.0, -1.0), 1.6, 2.0, 0.0};
    }
    params.check();

    // The fill images, for the cameras' process.
    const fs::path work = fs::temp_directory_path() / ("fslab_live_" + std::to_string(::getpid()));
    fs::create_directories(work);
    cv::imwrite((work / "left.pgm").string(), left);
    cv::imwrite((work / "right.pgm").string(), right);

    // Offline: the pipeline alone on the pair (also builds the maps).
    fslab::FloorPipeline pipeline;
    pipeline.configure(L, R, params);
    const auto t_first = SteadyClock::now();
    const fslab::FloorResult reference = pipeline.process(left, right);
    const double first_ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - t_first).count();
    long offline_n = 0;
    const auto t_off = SteadyClock::now();
    const double cpu_off0 = selfCpuSeconds();
    while (std::chrono::duration<double>(SteadyClock::now() - t_off).count() < offline_seconds) {
      pipeline.process(left, right);
      ++offline_n;
    }
    const double off_wall = std::chrono::duration<double>(SteadyClock::now() - t_off).count();
    const double off_cpu = selfCpuSeconds() - cpu_off0;

    const std::string self = fs::read_symlink("/proc/self/exe").string();
    fslab::testing::PeerProcess cameras(
        {self, "--serve-cameras", (work / "left.pgm").string(), (work / "right.pgm").string()},
        (work / "cameras.log").string());
    if (!cameras.running()) throw std::runtime_error("cannot start the cameras' process");

    fslab::SourceOptions o;
    o.aravis.width = L.width;
    o.aravis.height = L.height;
    o.aravis.fps = fps;
    o.aravis.pixel_format = "Mono8";
    o.aravis.packet_size = packet_size;  // the fake camera does not negotiate
    const std::string spec = "aravis:Aravis-Fake-GV01,Aravis-Fake-GV02";
    std::unique_ptr<fslab::FrameSource> src;
    for (const auto until = SteadyClock::now() + 15s; !src;) {
      try {
        auto s = fslab::openSource(fslab::parseSourceSpec(spec), o);
        s->start();
        src = std::move(s);
      } catch (const fslab::InputError& e) {
        if (SteadyClock::now() > until) {
          std::cerr << "skipped: the fake cameras do not answer: " << e.what() << "\n";
          return 77;
        }
        std::this_thread::sleep_for(300ms);
      }
    }
    // The first pair, then the measured window.
    for (const auto until = SteadyClock::now() + 10s;
         SteadyClock::now() < until && src->pop(500ms).status != fslab::PopStatus::Frame;) {
    }
    const fslab::CaptureStats st0 = src->stats();
    const double cpu0 = selfCpuSeconds(), cam_cpu0 = processCpuSeconds(cameras.pid());
    const auto t0 = SteadyClock::now();
    long processed = 0, skipped = 0, mismatched = 0, result_differs = 0, timeouts = 0;
    double total_ms = 0, max_ms = 0, valid_sum = 0;
    while (std::chrono::duration<double>(SteadyClock::now() - t0).count() < seconds) {
      fslab::PopResult p = src->pop(200ms);
      if (p.status != fslab::PopStatus::Frame) {
        ++timeouts;
        continue;
      }
      // Latest wins: pairs that arrived while the pipeline was busy are skipped.
      for (fslab::PopResult q; (q = src->pop(0ms)).status == fslab::PopStatus::Frame;) {
        p = std::move(q);
        ++skipped;
      }
      const bool exact = same(p.frame.left, left) && same(p.frame.right, right);
      mismatched += !exact;
      const auto t = SteadyClock::now();
      const fslab::FloorResult r = pipeline.process(p.frame.left, p.frame.right);
      const double ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - t).count();
      total_ms += ms;
      max_ms = std::max(max_ms, ms);
      valid_sum += r.valid_fraction;
      if (exact && !sameHeights(r, reference)) ++result_differs;
      ++processed;
    }
    const double wall = std::chrono::duration<double>(SteadyClock::now() - t0).count();
    const double cpu = selfCpuSeconds() - cpu0, cam_cpu = processCpuSeconds(cameras.pid()) - cam_cpu0;
    const fslab::CaptureStats st = src->stats();
    src->stop();
    src.reset();
    fslab::waitForBackgroundJobs(20s);  // the cameras are released before they go
    cameras.stop(SIGTERM);
    fs::remove_all(work);

    double load[3] = {0, 0, 0};
    getloadavg(load, 3);
    const long pairs = st.pairs - st0.pairs;
    const long queue_dropped = st.unread_dropped - st0.unread_dropped;
    nlohmann::json j = {
        {"image_size", {L.width, L.height}},
        {"fps", fps},
        {"seconds", wall},
        {"load_average", {load[0], load[1], load[2]}},
        {"offline", {{"pairs", offline_n}, {"pairs_per_s", offline_n / off_wall},
                     {"cpu_cores", off_cpu / off_wall}, {"first_pair_ms", first_ms}}},
        {"live",
         {{"pairs_delivered", pairs},
          {"pairs_processed", processed},
          {"pairs_per_s", processed / wall},
          {"pairs_skipped", skipped},
          {"pairs_dropped_by_queue", queue_dropped},
          {"pipeline_ms_mean", processed ? total_ms / processed : 0.0},
          {"pipeline_ms_max", max_ms},
          {"valid_fraction_mean", processed ? valid_sum / processed : 0.0},
          {"pairs_not_exact", mismatched},
          {"results_differing_from_offline", result_differs},
          {"empty_pops", timeouts},
          {"cpu_cores", cpu / wall},
          {"cameras_cpu_cores", cam_cpu / wall}}},
        {"source",
         {{"frames_left", st.frames_left - st0.frames_left},
          {"frames_right", st.frames_right - st0.frames_right},
          {"incomplete_left", st.incomplete_left - st0.incomplete_left},
          {"incomplete_right", st.incomplete_right - st0.incomplete_right},
          {"missed_left", st.missed_left - st0.missed_left},
          {"missed_right", st.missed_right - st0.missed_right},
          {"unpaired_left", st.unpaired_left - st0.unpaired_left},
          {"unpaired_right", st.unpaired_right - st0.unpaired_right},
          {"lost_events", st.lost_events - st0.lost_events},
          {"skew_max_ms", st.skew_max_ns / 1e6},
          {"skew_mean_ms", st.skew_mean_ns / 1e6}}}};
    std::cout << j.dump(2) << "\n";
    if (!json_out.empty()) std::ofstream(json_out) << j.dump(2) << "\n";
    if (check) {
      const long incomplete = j["source"]["incomplete_left"].get<long>() + j["source"]["incomplete_right"].get<long>();
      if (processed == 0 || incomplete != 0 || mismatched != 0 || result_differs != 0) {
        std::cerr << "check failed: " << processed << " processed, " << incomplete << " incomplete, " << mismatched
                  << " not exact, " << result_differs << " results differing from offline\n";
        return 1;
      }
    }
    return 0;
  } catch (const fslab::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
