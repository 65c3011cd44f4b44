// The renderer against ground truth that does not come from the renderer: the camera
// model's projection of landmark centres, OpenCV's ArUco detector, independent analytic
// ray-object intersections, left/right photometric agreement, the rig part's geometry.
#include "core/synth/renderer.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "core/synth/raycast.h"
#include "core/synth/scene.h"

namespace fslab {
namespace {

// The scene with every camera reduced by `factor` (same field of view).
Scene reduced(Scene s, int factor) {
  for (RigCamera& c : s.rig.cameras) {
    c.width /= factor;
    c.height /= factor;
    c.model.fx /= factor;
    c.model.fy /= factor;
    c.model.cx = (c.model.cx + 0.5) / factor - 0.5;
    c.model.cy = (c.model.cy + 0.5) / factor - 0.5;
  }
  return s;
}

double bilinear(const cv::Mat& img, const Eigen::Vector2d& p) {
  const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
  const double fx = p.x() - x, fy = p.y() - y;
  auto at = [&](int r, int c) { return static_cast<double>(img.at<unsigned char>(r, c)); };
  return (1 - fy) * ((1 - fx) * at(y, x) + fx * at(y, x + 1)) +
         fy * ((1 - fx) * at(y + 1, x) + fx * at(y + 1, x + 1));
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Renders shared by the tests (each is rendered once).
struct Renders {
  Scene full_scene, exact_scene, gain_scene;
  RenderedScene full;   // the built-in floor scene as `fslab-cli synth` renders it
  RenderedScene exact;  // half size, one sample per pixel, no noise: pixel = centre ray
  RenderedScene gain;   // half size, no noise, right camera 15 % brighter
};

const Renders& renders() {
  static const std::unique_ptr<Renders> r = [] {
    auto out = std::make_unique<Renders>();
    out->full_scene = builtinScene("floor");
    out->full = renderScene(out->full_scene);
    out->exact_scene = reduced(builtinScene("floor"), 2);
    out->exact_scene.supersample = 1;
    out->exact_scene.noise_sigma = 0;
    out->exact = renderScene(out->exact_scene);
    out->gain_scene = reduced(builtinScene("floor"), 2);
    out->gain_scene.noise_sigma = 0;
    out->gain_scene.gain_right = 1.15;
    out->gain = renderScene(out->gain_scene);
    return out;
  }();
  return *r;
}

// Centre pixel ray of (u, v) in the world.
bool pixelRay(const RigCamera& cam, double u, double v, Eigen::Vector3d* origin, Eigen::Vector3d* dir) {
  Eigen::Vector3d ray;
  if (!cam.model.unproject(Eigen::Vector2d(u, v), &ray)) return false;
  *origin = cam.pose->position;
  *dir = cam.pose->rayToWorld(ray).normalized();
  return true;
}

TEST(Renderer, ImagesHaveTheRigSizeAndBlackOutsideTheFieldOfView) {
  const Renders& r = renders();
  ASSERT_EQ(r.full.left.rows, 1536);
  ASSERT_EQ(r.full.left.cols, 1536);
  ASSERT_EQ(r.full.right.type(), CV_8UC1);
  // The 214-degree circle touches the image edges: corners are outside it.
  for (const cv::Mat* img : {&r.full.left, &r.full.right}) {
    EXPECT_EQ(img->at<unsigned char>(0, 0), 0);
    EXPECT_EQ(img->at<unsigned char>(40, 1500), 0);
    EXPECT_EQ(cv::countNonZero((*img)(cv::Rect(0, 0, 100, 100))), 0);
    EXPECT_GT(img->at<unsigned char>(767, 767), 0);
  }
}

TEST(Renderer, ObservationsAreTheProjectionsOfVisibleLandmarks) {
  const Renders& r = renders();
  int in_both = 0;
  double min_u = 1e9, max_u = -1e9, min_v = 1e9, max_v = -1e9;
  for (const Landmark& l : r.full.landmarks.landmarks) {
    bool both = true;
    for (const RigCamera& cam : r.full.rig.cameras) {
      const auto& obs = r.full.observations.cameras.at(cam.name);
      const auto it = obs.find(l.id);
      if (it == obs.end()) {
        both = false;
        continue;
      }
      Eigen::Vector2d px;
      ASSERT_TRUE(cam.model.project(cam.pose->camFromWorld(l.position), &px));
      EXPECT_NEAR((px - it->second).norm(), 0.0, 1e-9) << l.id;
      min_u = std::min(min_u, px.x());
      max_u = std::max(max_u, px.x());
      min_v = std::min(min_v, px.y());
      max_v = std::max(max_v, px.y());
    }
    in_both += both;
  }
  EXPECT_GE(in_both, 10);
  // Spread over the image, not clustered.
  EXPECT_GT(max_u - min_u, 600);
  EXPECT_GT(max_v - min_v, 150);
}

TEST(Renderer, ArucoDetectorFindsTheMarkersAtTheirObservations) {
  const Renders& r = renders();
  const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  for (const RigCamera& cam : r.full.rig.cameras) {
    const cv::Mat& img = cam.name == "left" ? r.full.left : r.full.right;
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(img, dict, corners, ids, params);
    const auto& obs = r.full.observations.cameras.at(cam.name);
    int central = 0, central_found = 0;
    for (const auto& [id, px] : obs) {
      if ((px - Eigen::Vector2d(cam.model.cx, cam.model.cy)).norm() < 450) ++central;
    }
    for (std::size_t i = 0; i < ids.size(); ++i) {
      // Every detected id is one of the scene's markers, seen by this camera.
      const Landmark* lm = nullptr;
      for (const Landmark& l : r.full.landmarks.landmarks) {
        if (l.marker->id == ids[i]) lm = &l;
      }
      ASSERT_NE(lm, nullptr) << "unknown marker id " << ids[i];
      ASSERT_TRUE(obs.count(lm->id)) << lm->id << " detected but not observed in " << cam.name;
      const Eigen::Vector2d expected = obs.at(lm->id);
      // Centre = intersection of the diagonals (the marker's centre under a homography).
      const auto& c = corners[i];
      const Eigen::Vector3d p0(c[0].x, c[0].y, 1), p1(c[1].x, c[1].y, 1), p2(c[2].x, c[2].y, 1),
          p3(c[3].x, c[3].y, 1);
      const Eigen::Vector3d x = p0.cross(p2).cross(p1.cross(p3));
      const Eigen::Vector2d centre = x.hnormalized();
      if ((expected - Eigen::Vector2d(cam.model.cx, cam.model.cy)).norm() < 450) {
        ++central_found;
        EXPECT_LT((centre - expected).norm(), 1.0) << cam.name << " " << lm->id;
      } else {
        EXPECT_LT((centre - expected).norm(), 3.0) << cam.name << " " << lm->id;
      }
    }
    EXPECT_GE(central, 5) << cam.name;
    EXPECT_EQ(central_found, central) << cam.name << ": central markers not all detected";
  }
}

// Independent analytic intersections with the tops of three objects of the floor scene.
struct TopHit {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
};

bool hitAxisAlignedTop(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                       double margin, TopHit* hit) {
  if (d.y() >= 0) return false;
  const double t = (b.height - o.y()) / d.y();
  const Eigen::Vector3d p = o + t * d;
  if (std::abs(p.x() - b.x) > b.width / 2 - margin || std::abs(p.z() - b.z) > b.length / 2 - margin) {
    return false;
  }
  *hit = {p, Eigen::Vector3d::UnitY()};
  return true;
}

bool hitYawedTop(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double margin,
                 TopHit* hit) {
  if (d.y() >= 0) return false;
  const double t = (b.height - o.y()) / d.y();
  const Eigen::Vector3d p = o + t * d;
  const double a = b.yaw_deg * 3.14159265358979323846 / 180;
  const double s = (p.x() - b.x) * std::sin(a) + (p.z() - b.z) * std::cos(a);
  const double w = (p.x() - b.x) * std::cos(a) - (p.z() - b.z) * std::sin(a);
  if (std::abs(s) > b.length / 2 - margin || std::abs(w) > b.width / 2 - margin) return false;
  *hit = {p, Eigen::Vector3d::UnitY()};
  return true;
}

// Ramp with yaw 0: top plane y = h (z - z0) / L, z0 = zc - L/2.
bool hitRampTop(const Ramp& r, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double margin,
                TopHit* hit) {
  const double k = r.height / r.length, z0 = r.z - r.length / 2;
  const double denom = d.y() - k * d.z();
  if (std::abs(denom) < 1e-12) return false;
  const double t = (k * (o.z() - z0) - o.y()) / denom;
  if (t <= 0) return false;
  const Eigen::Vector3d p = o + t * d;
  if (std::abs(p.x() - r.x) > r.width / 2 - margin || std::abs(p.z() - r.z) > r.length / 2 - margin) {
    return false;
  }
  *hit = {p, Eigen::Vector3d(0, 1, -k).normalized()};
  return true;
}

TEST(Renderer, PixelsOnObjectTopsShowTheTopTextureAtTheAnalyticHit) {
  const Renders& r = renders();
  const Scene& s = r.exact_scene;
  ASSERT_EQ(s.ramps[0].yaw_deg, 0.0);
  ASSERT_EQ(s.boxes[0].yaw_deg, 0.0);
  ASSERT_EQ(s.boxes[1].yaw_deg, 30.0);
  const SurfaceTexture texture(s.texture_scale, s.seed);
  for (int object = 0; object < 3; ++object) {
    for (const RigCamera& cam : r.exact.rig.cameras) {
      const cv::Mat& img = cam.name == "left" ? r.exact.left : r.exact.right;
      const double gain = cam.name == "left" ? s.gain_left : s.gain_right;
      int n = 0, matches = 0;
      double floor_diff = 0;
      for (int v = 0; v < cam.height; v += 2) {
        for (int u = 0; u < cam.width; u += 2) {
          Eigen::Vector3d o, d;
          if (!pixelRay(cam, u, v, &o, &d)) continue;
          TopHit hit;
          const bool ok = object == 0   ? hitAxisAlignedTop(s.boxes[0], o, d, 0.01, &hit)
                          : object == 1 ? hitYawedTop(s.boxes[1], o, d, 0.01, &hit)
                                        : hitRampTop(s.ramps[0], o, d, 0.01, &hit);
          if (!ok) continue;
          ++n;
          EXPECT_NEAR(s.heightAt(hit.point.x(), hit.point.z()), hit.point.y(), 1e-9);
          const double expected = gain * texture.solid(hit.point) * SceneRaycaster::shade(hit.normal);
          const double got = img.at<unsigned char>(v, u);
          matches += std::abs(got - expected) <= 1.0;
          // What the pixel would show if the renderer had missed the object: the floor.
          const Eigen::Vector3d f = o - o.y() / d.y() * d;
          floor_diff += std::abs(got - gain * texture.floor(f.x(), f.z()));
        }
      }
      ASSERT_GT(n, 100) << "object " << object << " " << cam.name;
      EXPECT_GE(matches, n * 99 / 100) << "object " << object << " " << cam.name;
      EXPECT_GT(floor_diff / n, 15.0) << "object " << object << " " << cam.name;
    }
  }
}

// Base-plane points at least 0.25 m from every object and outside every shadow, in the
// part of the target area in front of the cameras.
std::vector<Eigen::Vector3d> flatFloorPoints(const Scene& s) {
  std::vector<Eigen::Vector3d> pts;
  for (double z = -1.6; z <= 0.0; z += 0.011) {
    for (double x = -1.2; x <= 0.4; x += 0.013) {
      bool clear = true;
      for (double dz = -0.25; dz <= 0.25 && clear; dz += 0.05) {
        for (double dx = -0.25; dx <= 0.25 && clear; dx += 0.05) clear = s.heightAt(x + dx, z + dz) == 0.0;
      }
      if (clear) pts.emplace_back(x, 0.0, z);
    }
  }
  return pts;
}

TEST(Renderer, LeftAndRightSeeTheSameFloorTextureAndTheGainScalesIt) {
  const Renders& r = renders();
  const RigCamera& lc = r.gain.rig.left();
  const RigCamera& rc = r.gain.rig.right();
  // The two cameras integrate a pixel over slightly different floor footprints, so the
  // finest texture differs pixel by pixel; the surface's appearance at the scale of a
  // few pixels must agree.
  cv::Mat left, right;
  cv::GaussianBlur(r.gain.left, left, cv::Size(0, 0), 1.5);
  cv::GaussianBlur(r.gain.right, right, cv::Size(0, 0), 1.5);
  std::vector<double> diff, shifted_diff, ratio;
  for (const Eigen::Vector3d& p : flatFloorPoints(r.gain_scene)) {
    Eigen::Vector2d pl, pr, pr_shift;
    if (!lc.model.project(lc.pose->camFromWorld(p), &pl) ||
        !rc.model.project(rc.pose->camFromWorld(p), &pr) ||
        !rc.model.project(rc.pose->camFromWorld(p + Eigen::Vector3d(0.02, 0, 0)), &pr_shift)) {
      continue;
    }
    const double gl = bilinear(left, pl);
    const double gr = bilinear(right, pr) / 1.15;
    diff.push_back(std::abs(gl - gr));
    shifted_diff.push_back(std::abs(gl - bilinear(right, pr_shift) / 1.15));
    if (gl > 40 && gl < 190) ratio.push_back(bilinear(right, pr) / gl);
  }
  ASSERT_GT(diff.size(), 800u);
  EXPECT_LT(median(diff), 3.0);
  // A point 2 cm away shows a different texture: the agreement is not a flat image.
  EXPECT_GT(median(shifted_diff), 4 * median(diff));
  EXPECT_NEAR(median(ratio), 1.15, 0.02);
}

TEST(Renderer, RigMaskIsBlackExactlyWhereTheTripodIs) {
  const Renders& r = renders();
  const std::vector<Cylinder> parts = rigParts(r.gain_scene);
  ASSERT_EQ(parts.size(), 1u);
  const Cylinder& col = parts[0];
  for (const RigCamera& cam : r.gain.rig.cameras) {
    ASSERT_EQ(cam.mask.rows, cam.height);
    EXPECT_EQ(cam.mask_path, cam.name + "-mask.png");
    const cv::Mat& img = cam.name == "left" ? r.gain.left : r.gain.right;
    const double gain = cam.name == "left" ? r.gain_scene.gain_left : r.gain_scene.gain_right;
    // Independent test: does the ray through pixel position (x, y) pass through the
    // column below its top?
    auto hitsColumn = [&](double x, double y) {
      Eigen::Vector3d o, d;
      if (!pixelRay(cam, x, y, &o, &d)) return false;
      const double ox = o.x() - col.x, oz = o.z() - col.z;
      const double a = d.x() * d.x() + d.z() * d.z(), b = ox * d.x() + oz * d.z();
      const double disc = b * b - a * (ox * ox + oz * oz - col.radius * col.radius);
      if (disc < 0) return false;
      const double t = (-b - std::sqrt(disc)) / a;
      const double y_hit = o.y() + t * d.y();
      return t > 0 && y_hit >= 0 && y_hit <= col.height;
    };
    const int s = r.gain_scene.supersample;
    int masked = 0, centre_hits = 0, mismatches = 0;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        const unsigned char m = cam.mask.at<unsigned char>(v, u);
        ASSERT_TRUE(m == 0 || m == 255);
        // The mask's definition: 0 where any of the pixel's s x s sub-samples sees the rig.
        bool any = false, all = true;
        for (int sy = 0; sy < s; ++sy) {
          for (int sx = 0; sx < s; ++sx) {
            const bool h = hitsColumn(u - 0.5 + (sx + 0.5) / s, v - 0.5 + (sy + 0.5) / s);
            any = any || h;
            all = all && h;
          }
        }
        masked += m == 0;
        centre_hits += hitsColumn(u, v);
        mismatches += (m == 0) != any;
        // Fully covered: rendered in the rig's grey.
        if (all) {
          EXPECT_NEAR(img.at<unsigned char>(v, u), gain * kRigGrey, 1.0);
        }
      }
    }
    EXPECT_EQ(mismatches, 0) << cam.name;
    EXPECT_GT(centre_hits, 300) << cam.name;
    // Near the bottom edge of the image.
    cv::Mat rows;
    cv::reduce(cam.mask == 0, rows, 1, cv::REDUCE_MAX);
    EXPECT_EQ(cv::countNonZero(rows(cv::Rect(0, 0, 1, cam.height / 2))), 0) << cam.name;
    EXPECT_GE(masked, centre_hits);
  }
}

TEST(Renderer, SeededNoiseIsReproducibleAndHasTheRequestedSigma) {
  Scene s = reduced(builtinScene("road-background"), 4);
  s.noise_sigma = 0;
  const RenderedScene clean = renderScene(s);
  s.noise_sigma = 3.0;
  const RenderedScene a = renderScene(s);
  const RenderedScene b = renderScene(s);
  EXPECT_EQ(cv::countNonZero(a.left != b.left), 0);
  cv::Mat d;
  a.left.convertTo(d, CV_64F);
  cv::Mat c;
  clean.left.convertTo(c, CV_64F);
  d -= c;
  cv::Scalar mean, sd;
  cv::meanStdDev(d, mean, sd, (clean.left > 10) & (clean.left < 245));
  EXPECT_NEAR(sd[0], 3.0, 0.2);
  EXPECT_NEAR(mean[0], 0.0, 0.1);
}

}  // namespace
}  // namespace fslab
