// Procedural solid noise templated on the lane width: value noise, gradient (Perlin) noise,
// fBm and turbulence. Lattice values come from an integer hash (core/rng.h hash32) instead of
// a permutation table, so SIMD lanes need no gathers and every width computes the same bits.
#pragma once
#include "core/rng.h"
#include "shade/vec3v.h"

namespace rs {

/// Per-axis lattice hash terms for cells ix and ix + 1: (ix + 1) * P = ix * P + P (mod 2^32),
/// so the 8 corners of a cell cost 3 multiplies instead of 24.
constexpr uint32_t lattice_px = 0x8da6b343u, lattice_py = 0xd8163841u, lattice_pz = 0xcb1ab31fu;

/// Hash of the lattice point whose per-axis terms are hx, hy, hz.
template <int W>
RS_INLINE vuint<W> lattice_hash(vuint<W> hx, vuint<W> hy, vuint<W> hz) {
  return hash32(hx ^ hy ^ hz);
}

/// Quintic fade 6t^5 - 15t^4 + 10t^3.
template <int W> RS_INLINE vfloat<W> noise_fade(vfloat<W> t) {
  using F = vfloat<W>;
  return t * t * t * fmadd(t, fmadd(t, F(6.0f), F(-15.0f)), F(10.0f));
}

namespace detail {
/// Perlin's 16 gradient vectors (12 cube edges, 4 repeated), as the selects below pick them.
struct GradTable {
  float g[16][3];
  constexpr GradTable() : g{} {
    for (int h = 0; h < 16; ++h) {
      int u = h < 8 ? 0 : 1, v = h < 4 ? 1 : (h == 12 || h == 14 ? 0 : 2);
      g[h][u] = (h & 1) ? -1.0f : 1.0f;
      g[h][v] = (h & 2) ? -1.0f : 1.0f;
    }
  }
};
inline constexpr GradTable grad_table{};
}  // namespace detail

/// Perlin's gradient: dot of (x, y, z) with one of 12 cube-edge directions picked by h.
/// Wide lanes use selects; W = 1 uses a table, because compiled scalar selects on random hash
/// bits become mispredicted branches. Both give bit-identical sums (one rounding, exact zeros).
template <int W>
RS_INLINE vfloat<W> noise_grad(vuint<W> hu, vfloat<W> x, vfloat<W> y, vfloat<W> z) {
  using I = vint<W>;
  I h = as_int(hu >> 28);  // top 4 bits: the best mixed ones
  if constexpr (W == 1) {
    const float* g = detail::grad_table.g[h];
    return fmadd(g[0], x, fmadd(g[1], y, g[2] * z));
  } else {
    auto lt8 = h < I(8), lt4 = h < I(4), xz = (h == I(12)) | (h == I(14));
    vfloat<W> u = select(lt8, x, y);
    vfloat<W> v = select(lt4, y, select(xz, x, z));
    u = select((h & I(1)) == I(1), -u, u);
    v = select((h & I(2)) == I(2), -v, v);
    return u + v;
  }
}

/// Gradient noise in about [-1, 1], zero at lattice points.
template <int W>
RS_INLINE vfloat<W> gradient_noise(const Vec3v<W>& p) {
  using F = vfloat<W>;
  F fx = vfloor(p.x), fy = vfloor(p.y), fz = vfloor(p.z);
  using U = vuint<W>;
  U ix = as_uint(to_int(fx)) * U(lattice_px), iy = as_uint(to_int(fy)) * U(lattice_py),
    iz = as_uint(to_int(fz)) * U(lattice_pz);
  U ix1 = ix + U(lattice_px), iy1 = iy + U(lattice_py), iz1 = iz + U(lattice_pz);
  F x = p.x - fx, y = p.y - fy, z = p.z - fz;
  F u = noise_fade<W>(x), v = noise_fade<W>(y), w = noise_fade<W>(z);
  F x1 = x - F(1.0f), y1 = y - F(1.0f), z1 = z - F(1.0f);
  F n000 = noise_grad<W>(lattice_hash<W>(ix, iy, iz), x, y, z);
  F n100 = noise_grad<W>(lattice_hash<W>(ix1, iy, iz), x1, y, z);
  F n010 = noise_grad<W>(lattice_hash<W>(ix, iy1, iz), x, y1, z);
  F n110 = noise_grad<W>(lattice_hash<W>(ix1, iy1, iz), x1, y1, z);
  F n001 = noise_grad<W>(lattice_hash<W>(ix, iy, iz1), x, y, z1);
  F n101 = noise_grad<W>(lattice_hash<W>(ix1, iy, iz1), x1, y, z1);
  F n011 = noise_grad<W>(lattice_hash<W>(ix, iy1, iz1), x, y1, z1);
  F n111 = noise_grad<W>(lattice_hash<W>(ix1, iy1, iz1), x1, y1, z1);
  F a = vlerp<W>(u, n000, n100), b = vlerp<W>(u, n010, n110);
  F c = vlerp<W>(u, n001, n101), d = vlerp<W>(u, n011, n111);
  return vlerp<W>(w, vlerp<W>(v, a, b), vlerp<W>(v, c, d));
}

/// Value noise in [0, 1): trilinear (smoothed) interpolation of hashed lattice values.
template <int W>
RS_INLINE vfloat<W> value_noise(const Vec3v<W>& p) {
  using F = vfloat<W>;
  F fx = vfloor(p.x), fy = vfloor(p.y), fz = vfloor(p.z);
  using U = vuint<W>;
  U ix = as_uint(to_int(fx)) * U(lattice_px), iy = as_uint(to_int(fy)) * U(lattice_py),
    iz = as_uint(to_int(fz)) * U(lattice_pz);
  U ix1 = ix + U(lattice_px), iy1 = iy + U(lattice_py), iz1 = iz + U(lattice_pz);
  F u = noise_fade<W>(p.x - fx), v = noise_fade<W>(p.y - fy), w = noise_fade<W>(p.z - fz);
  auto val = [](vuint<W> h) { return to_float(h >> 8) * F(0x1p-24f); };
  F a = vlerp<W>(u, val(lattice_hash<W>(ix, iy, iz)), val(lattice_hash<W>(ix1, iy, iz)));
  F b = vlerp<W>(u, val(lattice_hash<W>(ix, iy1, iz)), val(lattice_hash<W>(ix1, iy1, iz)));
  F c = vlerp<W>(u, val(lattice_hash<W>(ix, iy, iz1)), val(lattice_hash<W>(ix1, iy, iz1)));
  F d = vlerp<W>(u, val(lattice_hash<W>(ix, iy1, iz1)), val(lattice_hash<W>(ix1, iy1, iz1)));
  return vlerp<W>(w, vlerp<W>(v, a, b), vlerp<W>(v, c, d));
}

/// Fractional Brownian motion: sum of `octaves` gradient-noise octaves (lacunarity 2.02, gain
/// 0.5), in about [-1, 1]. Cost grows linearly with octaves (the shader cost knob).
template <int W>
RS_INLINE vfloat<W> fbm(Vec3v<W> p, int octaves) {
  using F = vfloat<W>;
  F sum(0.0f);
  float amp = 0.5f;
  for (int i = 0; i < octaves; ++i) {
    sum = fmadd(F(amp), gradient_noise<W>(p), sum);
    // rotate-free octave offset breaks up lattice alignment between octaves
    p = Vec3v<W>(fmadd(p.x, F(2.02f), F(17.1f)), fmadd(p.y, F(2.02f), F(-5.3f)), fmadd(p.z, F(2.02f), F(9.7f)));
    amp *= 0.5f;
  }
  return sum * F(2.0f);
}

/// Turbulence: sum of |noise| octaves, in about [0, 1].
template <int W>
RS_INLINE vfloat<W> turbulence(Vec3v<W> p, int octaves) {
  using F = vfloat<W>;
  F sum(0.0f);
  float amp = 0.5f;
  for (int i = 0; i < octaves; ++i) {
    sum = fmadd(F(amp), vabs(gradient_noise<W>(p)), sum);
    p = Vec3v<W>(fmadd(p.x, F(2.02f), F(17.1f)), fmadd(p.y, F(2.02f), F(-5.3f)), fmadd(p.z, F(2.02f), F(9.7f)));
    amp *= 0.5f;
  }
  return sum * F(2.0f);
}

}  // namespace rs
