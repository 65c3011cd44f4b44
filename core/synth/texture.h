// Procedural surface textures of the synthetic scenes: multi-octave value noise on an
// integer lattice hashed without period, so that block matching along an epipolar line
// never sees the same pattern twice. Textures are functions of the world position, so
// every camera sees the same surface.
//
// Octave k (k = 0..kOctaves-1) has lattice spacing scale * 2^k; all octaves have the same
// weight (features from `scale` up to 16 * scale keep their contrast), each lattice is
// shifted by a seeded offset, and the sum is pushed through tanh for a high-contrast grey
// in roughly [30, 225].
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace fslab {

constexpr int kTextureOctaves = 5;
constexpr double kTextureGreyMin = 30.0, kTextureGreyMax = 225.0;

class SurfaceTexture {
 public:
  // `scale`: finest feature size (m); `seed` picks the pattern.
  SurfaceTexture(double scale, std::uint32_t seed);

  // The base plane's texture at (x, z) on Y = 0, grey value.
  double floor(double x, double z) const;
  // The texture of every other surface (object faces and tops, marker backs): a solid
  // texture in 3D, so faces at any angle are textured alike. Independent of floor().
  double solid(const Eigen::Vector3d& p) const;

  struct Octave {
    double inv_cell;         // 1 / lattice spacing (1/m)
    double ox, oy, oz;       // lattice offset (lattice units)
    std::uint64_t salt;
  };

 private:
  Octave floor_[kTextureOctaves], solid_[kTextureOctaves];
};

// A well-mixed 64-bit hash (splitmix64's finaliser); also seeds the noise generators.
inline std::uint64_t mixHash(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace fslab
