// Ray-scene intersection and surface appearance of a synthetic scene — the part of the
// renderer that knows geometry. Rays are world-frame (origin, unit direction); the
// nearest surface with t > 0 wins. Surfaces:
//   floor     Y = 0, everywhere (rays with d.y < 0 hit it), floor texture x shadows
//   box, ramp convex prisms standing on Y = 0 (scene.h), solid texture on every face
//   cylinder  vertical, solid texture on side and top
//   marker    a square board (ArUco marker with a white quiet zone) facing `normal`;
//             its back is solid-textured
//   rig part  the tripod column when rig_in_view (rigParts()), constant dark grey
// Rays that hit nothing see a constant sky.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/synth/scene.h"
#include "core/synth/texture.h"

namespace fslab {

enum class SurfaceKind { kFloor, kBox, kCylinder, kRamp, kMarker, kRigPart };

struct SurfaceHit {
  double t = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();  // unit, facing the ray's origin side
  SurfaceKind kind = SurfaceKind::kFloor;
  int index = -1;          // into the scene's boxes / cylinders / ramps / markers / rigParts
  bool front = true;       // marker: the ray hit the marked face
};

// Grey levels of the untextured surfaces (before camera gain and noise).
constexpr double kSkyGrey = 150.0;
constexpr double kRigGrey = 22.0;
constexpr double kMarkerBlack = 20.0, kMarkerWhite = 235.0;

class SceneRaycaster {
 public:
  // Keeps a reference to `scene`: the scene must outlive the raycaster.
  explicit SceneRaycaster(const Scene& scene);

  // Nearest hit along origin + t * dir, t > 0. false: the ray sees the sky.
  bool cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, SurfaceHit* hit) const;

  // The grey value (0..255, before gain and noise) that a hit shows.
  double radiance(const SurfaceHit& hit) const;

  // Lambertian-ish shading of a surface with unit normal n: 1 under the light, darker on
  // faces turned away; tops and the floor get the same factor.
  static double shade(const Eigen::Vector3d& n);

  // Product of the factors of the shadow patches covering base-plane point (x, z).
  double shadowFactor(double x, double z) const;

  const SurfaceTexture& texture() const { return texture_; }
  const std::vector<Cylinder>& rigPartCylinders() const { return rig_parts_; }

 private:
  // A convex prism (box or ramp) as half-spaces n . p <= d in its local frame
  // (s along the length axis, y up, w along the width axis).
  struct Prism {
    double cx, cz, sin_yaw, cos_yaw;
    std::vector<std::array<double, 4>> planes;  // ns, ny, nw, d (n unit)
    Eigen::Vector3d bound_center;
    double bound_radius;
    SurfaceKind kind;
    int index;
  };
  struct Board {
    Eigen::Vector3d center, normal, right, down;
    double half_marker, half_board;
    std::array<unsigned char, 36> bits;  // 6 x 6 cells, row-major, 1 = white
  };

  bool castPrism(const Prism& prism, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 SurfaceHit* hit) const;
  static bool castCylinder(const Cylinder& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                           double t_max, double* t, Eigen::Vector3d* normal);

  const Scene& scene_;
  SurfaceTexture texture_;
  std::vector<Prism> prisms_;
  std::vector<Board> boards_;
  std::vector<Cylinder> rig_parts_;
};

// Footprint coordinates of base-plane point (x, z) for an object centred at (cx, cz) with
// heading yaw_deg: s along the length axis (sin yaw, cos yaw), w along the width axis
// (cos yaw, -sin yaw). The matrix is its own inverse.
struct LocalXZ {
  double s, w;
};
inline LocalXZ toFootprint(double x, double z, double cx, double cz, double sin_yaw,
                           double cos_yaw) {
  const double dx = x - cx, dz = z - cz;
  return {dx * sin_yaw + dz * cos_yaw, dx * cos_yaw - dz * sin_yaw};
}

}  // namespace fslab
