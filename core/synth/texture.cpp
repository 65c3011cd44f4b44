#include "core/synth/texture.h"

#include <cmath>

namespace fslab {
namespace {

// Lattice value in [0, 1) for integer coordinates; a 64-bit mix of all of them, so the
// pattern has no period within the range of int64 lattice indices.
inline double latticeValue(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t salt) {
  const std::uint64_t h =
      mixHash(mixHash(salt + static_cast<std::uint64_t>(i) * 0xD1B54A32D192ED03ull +
                      static_cast<std::uint64_t>(k) * 0xABC98388FB8FAC03ull) +
              static_cast<std::uint64_t>(j) * 0x8CB92BA72F3D8DD7ull);
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

// Quintic fade: C2-continuous interpolation, no visible lattice creases.
inline double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
inline double lerp(double a, double b, double t) { return a + (b - a) * t; }

using Octave = SurfaceTexture::Octave;

// Per-octave lattice offset (in lattice units) and salt, from the seed.
Octave makeOctave(double scale, std::uint32_t seed, int k, std::uint64_t surface) {
  const std::uint64_t s = mixHash((static_cast<std::uint64_t>(seed) << 8) ^ (surface << 4) ^
                                  static_cast<std::uint64_t>(k));
  auto unit = [](std::uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); };
  return {1.0 / (scale * static_cast<double>(1 << k)), unit(mixHash(s + 1)) * 1000.0,
          unit(mixHash(s + 2)) * 1000.0, unit(mixHash(s + 3)) * 1000.0, mixHash(s + 4)};
}

double noise2(double x, double z, const Octave& o) {
  x += o.ox;
  z += o.oz;
  const double fx = std::floor(x), fz = std::floor(z);
  const auto ix = static_cast<std::int64_t>(fx), iz = static_cast<std::int64_t>(fz);
  const double tx = fade(x - fx), tz = fade(z - fz);
  const double v00 = latticeValue(ix, 0, iz, o.salt), v10 = latticeValue(ix + 1, 0, iz, o.salt);
  const double v01 = latticeValue(ix, 0, iz + 1, o.salt), v11 = latticeValue(ix + 1, 0, iz + 1, o.salt);
  return lerp(lerp(v00, v10, tx), lerp(v01, v11, tx), tz);
}

double noise3(double x, double y, double z, const Octave& o) {
  x += o.ox;
  y += o.oy;
  z += o.oz;
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy),
             iz = static_cast<std::int64_t>(fz);
  const double tx = fade(x - fx), ty = fade(y - fy), tz = fade(z - fz);
  double c[2];
  for (int dz = 0; dz < 2; ++dz) {
    const double a = lerp(latticeValue(ix, iy, iz + dz, o.salt), latticeValue(ix + 1, iy, iz + dz, o.salt), tx);
    const double b = lerp(latticeValue(ix, iy + 1, iz + dz, o.salt),
                          latticeValue(ix + 1, iy + 1, iz + dz, o.salt), tx);
    c[dz] = lerp(a, b, ty);
  }
  return lerp(c[0], c[1], tz);
}

// Sum of equally weighted octaves (each centred on 0) -> grey. One octave of value
// noise has a standard deviation near 0.2; the gain below puts the sum's +-1 sigma at
// about +-0.5 of the grey half-range: well textured, but without the near-binary edges
// whose bilinear resampling differs between two cameras by more than real floors do.
double toGrey(double sum) {
  const double n = sum / std::sqrt(static_cast<double>(kTextureOctaves));
  const double mid = 0.5 * (kTextureGreyMin + kTextureGreyMax);
  const double half = 0.5 * (kTextureGreyMax - kTextureGreyMin);
  return mid + half * std::tanh(2.5 * n);
}

}  // namespace

SurfaceTexture::SurfaceTexture(double scale, std::uint32_t seed) {
  for (int k = 0; k < kTextureOctaves; ++k) {
    floor_[k] = makeOctave(scale, seed, k, 1);
    solid_[k] = makeOctave(scale, seed, k, 2);
  }
}

double SurfaceTexture::floor(double x, double z) const {
  double sum = 0.0;
  for (const Octave& o : floor_) sum += noise2(x * o.inv_cell, z * o.inv_cell, o) - 0.5;
  return toGrey(sum);
}

double SurfaceTexture::solid(const Eigen::Vector3d& p) const {
  double sum = 0.0;
  for (const Octave& o : solid_) {
    sum += noise3(p.x() * o.inv_cell, p.y() * o.inv_cell, p.z() * o.inv_cell, o) - 0.5;
  }
  return toGrey(sum);
}

}  // namespace fslab
