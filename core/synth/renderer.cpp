// Ray casting through the camera models, no pinhole step: each output pixel's
// supersample x supersample sub-pixel positions are unprojected through the camera's own
// model (one unprojectMany call per row, so the model dispatch happens once per row),
// turned into world rays with the true pose, and intersected with the scene
// (raycast.h). The pixel is the box-filtered mean of its sub-samples times the camera's
// gain, plus seeded Gaussian noise. Sub-pixels outside the field of view count as black;
// a pixel with no sub-pixel inside stays exactly 0.
#include "core/synth/renderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "core/synth/raycast.h"
#include "core/synth/texture.h"
#include "core/util/error.h"

namespace fslab {
namespace {

struct CameraRender {
  cv::Mat image, mask;
};

void renderRow(const SceneRaycaster& rc, const Scene& scene, const RigCamera& cam, double gain,
               int cam_index, int v, Eigen::Matrix2Xd* px, Eigen::Matrix3Xd* rays,
               std::vector<unsigned char>* ok, CameraRender* out) {
  const int w = cam.width, s = scene.supersample;
  const double step = 1.0 / s;
  for (int sy = 0, k = 0; sy < s; ++sy) {
    const double y = v - 0.5 + (sy + 0.5) * step;
    for (int u = 0; u < w; ++u) {
      for (int sx = 0; sx < s; ++sx, ++k) px->col(k) << u - 0.5 + (sx + 0.5) * step, y;
    }
  }
  cam.model.unprojectMany(*px, rays, ok);

  const Eigen::Matrix3d world_from_cam = cam.pose->orientation.toRotationMatrix();
  const Eigen::Vector3d origin = cam.pose->position;
  std::mt19937_64 rng(mixHash((static_cast<std::uint64_t>(scene.seed) << 40) ^
                              (static_cast<std::uint64_t>(cam_index) << 32) ^
                              static_cast<std::uint64_t>(v)));
  std::normal_distribution<double> noise(0.0, scene.noise_sigma > 0 ? scene.noise_sigma : 1.0);
  unsigned char* row = out->image.ptr<unsigned char>(v);
  unsigned char* mask_row = out->mask.empty() ? nullptr : out->mask.ptr<unsigned char>(v);
  SurfaceHit hit;
  for (int u = 0; u < w; ++u) {
    double sum = 0.0;
    int inside = 0, rig = 0;
    for (int sy = 0; sy < s; ++sy) {
      const int base = (sy * w + u) * s;
      for (int sx = 0; sx < s; ++sx) {
        const int k = base + sx;
        if (!(*ok)[static_cast<std::size_t>(k)]) continue;
        ++inside;
        const Eigen::Vector3d d = world_from_cam * rays->col(k);
        if (rc.cast(origin, d, &hit)) {
          sum += rc.radiance(hit);
          rig += hit.kind == SurfaceKind::kRigPart;
        } else {
          sum += kSkyGrey;
        }
      }
    }
    if (mask_row) mask_row[u] = rig > 0 ? 0 : 255;
    if (inside == 0) {
      row[u] = 0;
      continue;
    }
    double value = gain * sum / (s * s);
    if (scene.noise_sigma > 0) value += noise(rng);
    row[u] = static_cast<unsigned char>(std::clamp(std::lround(value), 0L, 255L));
  }
}

CameraRender renderCamera(const SceneRaycaster& rc, const Scene& scene, const RigCamera& cam,
                          double gain, int cam_index,
                          const std::function<void(int rows_done)>& on_row) {
  CameraRender out;
  out.image = cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(0));
  if (!rc.rigPartCylinders().empty()) out.mask = cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(255));
  std::atomic<int> next_row{0}, rows_done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](bool report) {
    try {
      const int n = cam.width * scene.supersample * scene.supersample;
      Eigen::Matrix2Xd px(2, n);
      Eigen::Matrix3Xd rays(3, n);
      std::vector<unsigned char> ok(static_cast<std::size_t>(n));
      for (int v; !stop && (v = next_row++) < cam.height;) {
        renderRow(rc, scene, cam, gain, cam_index, v, &px, &rays, &ok, &out);
        const int done = ++rows_done;
        if (report && on_row) on_row(done);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  const unsigned n_threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> workers;
  for (unsigned i = 1; i < n_threads; ++i) workers.emplace_back(work, false);
  work(true);  // this thread reports progress (callers need not be thread-safe)
  for (std::thread& t : workers) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

bool insideImage(const RigCamera& cam, const Eigen::Vector2d& px) {
  return px.x() >= -0.5 && px.y() >= -0.5 && px.x() < cam.width - 0.5 && px.y() < cam.height - 0.5;
}

}  // namespace

RenderedScene renderScene(const Scene& scene, const std::function<void(double)>& progress) {
  scene.validate();
  const SceneRaycaster rc(scene);
  RenderedScene out;
  out.rig = scene.rig;
  out.landmarks = scene.landmarks();
  const int n_cams = static_cast<int>(scene.rig.cameras.size());
  for (int i = 0; i < n_cams; ++i) {
    RigCamera& cam = out.rig.cameras[static_cast<std::size_t>(i)];
    const double gain = cam.name == "right" ? scene.gain_right : scene.gain_left;
    CameraRender r = renderCamera(rc, scene, cam, gain, i, [&](int rows_done) {
      if (progress) progress((i + static_cast<double>(rows_done) / cam.height) / n_cams);
    });
    // A single-camera rig's image (any name) goes to `left`.
    if (cam.name == "right") {
      out.right = r.image;
    } else if (cam.name == "left" || out.left.empty()) {
      out.left = r.image;
    }
    if (!r.mask.empty()) {
      cam.mask = r.mask;
      cam.mask_path = cam.name + "-mask.png";
    }

    // True observations: the landmark's centre projects into the image, its marked face
    // turns toward the camera, and nothing stands between (the floor-plane rectification paper, section II's
    // "known 3D position of landmarks").
    for (std::size_t m = 0; m < scene.markers.size(); ++m) {
      const MarkerBoard& board = scene.markers[m];
      const Eigen::Vector3d to_cam = cam.pose->position - board.center;
      if (board.normal.dot(to_cam) <= 0) continue;
      Eigen::Vector2d px;
      if (!cam.model.project(cam.pose->camFromWorld(board.center), &px) || !insideImage(cam, px)) {
        continue;
      }
      SurfaceHit hit;
      const bool seen = rc.cast(cam.pose->position, -to_cam.normalized(), &hit) &&
                        hit.kind == SurfaceKind::kMarker && hit.index == static_cast<int>(m);
      if (seen) out.observations.cameras[cam.name][board.landmark_id] = px;
    }
  }
  if (progress) progress(1.0);
  return out;
}

}  // namespace fslab
