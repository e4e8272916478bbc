// Per-ray setup of the watertight ray/triangle test (Woop, Benthin and Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2013), its double-precision edge fallback and the plane
// distance t. Shared by the baseline scalar kernel and the per-ISA kernels, hence RS_INLINE or
// static only: no function here may have one out-of-line copy for all ISAs.
#pragma once
#include <cmath>
#include <cstdint>
#include <type_traits>
#include "core/platform.h"
#include "core/vec3.h"

namespace rs {

/// Axis permutation and shear of one ray: kz is the axis of the largest |dir| component, and
/// kx, ky are swapped when dir[kz] < 0 to keep the triangle winding.
struct WoopSetup {
  int kx, ky, kz;
  float sx, sy, sz;
};

RS_INLINE WoopSetup woop_setup(Vec3 d) {
  WoopSetup s;
  float ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
  s.kz = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
  s.kx = s.kz == 2 ? 0 : s.kz + 1;
  s.ky = s.kx == 2 ? 0 : s.kx + 1;
  if (d[s.kz] < 0.0f) std::swap(s.kx, s.ky);
  // one division: the shear only has to be the same for every triangle the ray meets
  s.sz = 1.0f / d[s.kz];
  s.sx = d[s.kx] * s.sz;
  s.sy = d[s.ky] * s.sz;
  return s;
}

/// Edge functions U, V, W recomputed in double from the sheared vertex coordinates; used
/// when the float result is exactly 0 and its sign therefore uncertain (Woop et al. 3.3).
/// Products of two floats are exact in double, so only the final subtraction rounds.
RS_INLINE void woop_edges_double(float ax, float ay, float bx, float by, float cx, float cy, float& u, float& v,
                                 float& w) {
  u = float(double(cx) * double(by) - double(cy) * double(bx));
  v = float(double(ax) * double(cy) - double(ay) * double(cx));
  w = float(double(bx) * double(ay) - double(by) * double(ax));
}

/// Distance to the plane of triangle (a, b, c) from origin o along d, dot(n, a - o) / dot(n, d),
/// with all points and d in one axis order (any permutation: numerator and denominator change
/// sign together). The watertight test decides hit or miss from the signs of U, V, W; its
/// t = sum(U * z) / det, though, loses most bits on long thin triangles, up to 1e-2 relative on
/// the shared scenes' trim strips. The plane form keeps a few ulps provided n is taken at the
/// corner opposite the longest edge: there the two edges meet at 60 degrees or more, while the
/// two long edges of a sliver are nearly parallel and their cross product cancels.
///
/// Two cases stay ill-conditioned in float and set `redo` (bool, or a SIMD mask) for the caller
/// to recompute the lane with plane_distance_exact: nearly collinear "caps", which have no good
/// corner (|p x q|^2 < 1e-3 |p|^2 |q|^2), and grazing rays (|cos(n, d)| < 1e-3), where the
/// float dot products lose up to eps / cos relative (1e-3 seen on builtin:cornell). Both are rare.
/// T is float, double, or a SIMD float type.
template <class T, class M>
RS_INLINE T plane_distance(const T (&a)[3], const T (&b)[3], const T (&c)[3], const T (&o)[3], const T (&d)[3],
                           M& redo) {
  constexpr bool scalar = std::is_floating_point_v<T>;
  const auto pick = [](auto m, T x, T y) {
    if constexpr (scalar) return m ? x : y;
    else return select(m, x, y);
  };
  T ab[3], bc[3], ca[3];
  for (int k = 0; k < 3; ++k) ab[k] = b[k] - a[k], bc[k] = c[k] - b[k], ca[k] = a[k] - c[k];
  const T lab = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  const T lbc = bc[0] * bc[0] + bc[1] * bc[1] + bc[2] * bc[2];
  const T lca = ca[0] * ca[0] + ca[1] * ca[1] + ca[2] * ca[2];
  // n = ab x (-ca) at a, bc x (-ab) at b, ca x (-bc) at c: the same vector, exact arithmetic
  const auto at_a = (lbc >= lab) & (lbc >= lca), at_b = (lca >= lab) & !at_a;
  T p[3], q[3];  // the two edges leaving the chosen corner, n = p x q
  for (int k = 0; k < 3; ++k) {
    p[k] = pick(at_a, ab[k], pick(at_b, bc[k], ca[k]));
    q[k] = T(0.0f) - pick(at_a, ca[k], pick(at_b, ab[k], bc[k]));
  }
  const T nx = p[1] * q[2] - p[2] * q[1], ny = p[2] * q[0] - p[0] * q[2], nz = p[0] * q[1] - p[1] * q[0];
  const T den = nx * d[0] + ny * d[1] + nz * d[2];
  const T nn = nx * nx + ny * ny + nz * nz;
  const T lp = pick(at_a, lab, pick(at_b, lbc, lca)), lq = pick(at_a, lca, pick(at_b, lab, lbc));
  const T dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  redo = (nn < T(1e-3f) * lp * lq) | (den * den < T(1e-6f) * nn * dd);
  return (nx * (a[0] - o[0]) + ny * (a[1] - o[1]) + nz * (a[2] - o[2])) / den;
}

/// plane_distance of one lane in double from the exact float inputs (a - o included): the
/// rare path for the lanes plane_distance flags. Out of line to keep the hot test compact, and
/// static (internal linkage) so that every TU keeps its own copy: this header is compiled for
/// several ISAs, and the linker may merge an inline function's copies into one that uses
/// instructions the running CPU lacks.
RS_NOINLINE static inline float plane_distance_exact(const float (&a)[3], const float (&b)[3], const float (&c)[3],
                                                   const float (&o)[3], const float (&d)[3]) {
  double da[3], db[3], dc[3], dz[3] = {0.0, 0.0, 0.0}, dd[3];
  for (int k = 0; k < 3; ++k) da[k] = double(a[k]) - o[k], db[k] = double(b[k]) - o[k], dc[k] = double(c[k]) - o[k], dd[k] = d[k];
  bool unused;
  return float(plane_distance<double>(da, db, dc, dz, dd, unused));
}

/// Recomputes lanes m of the SIMD plane distance t with plane_distance_exact (static for the
/// same reason: vfloat8 instances exist in both the AVX2 and the AVX-512 TUs).
template <class V>
RS_NOINLINE static inline void plane_distance_redo(V& t, uint32_t m, const V (&a)[3], const V (&b)[3], const V (&c)[3],
                                                const V (&o)[3], const V (&d)[3]) {
  constexpr int W = int(sizeof(V) / sizeof(float));
  alignas(64) float f[16][W];  // a, b, c, o, d (x, y, z each), t
  for (int k = 0; k < 3; ++k) {
    a[k].storeu(f[k]); b[k].storeu(f[3 + k]); c[k].storeu(f[6 + k]); o[k].storeu(f[9 + k]); d[k].storeu(f[12 + k]);
  }
  t.storeu(f[15]);
  for (; m; m &= m - 1) {
    const int i = __builtin_ctz(m);
    const float a3[3] = {f[0][i], f[1][i], f[2][i]}, b3[3] = {f[3][i], f[4][i], f[5][i]},
                c3[3] = {f[6][i], f[7][i], f[8][i]}, o3[3] = {f[9][i], f[10][i], f[11][i]},
                d3[3] = {f[12][i], f[13][i], f[14][i]};
    f[15][i] = plane_distance_exact(a3, b3, c3, o3, d3);
  }
  t = V::loadu(f[15]);
}

/// Slab padding for boxes (Woop et al. 4.1, Embree's robust mode): scaling the near distance
/// down and the far distance up by 3 ulps covers the rounding of (plane - org) * (1 / dir), so
/// the box test never rejects a ray that the watertight triangle test would accept.
constexpr float box_round_down = 1.0f - 3.0f * 1.1920929e-7f;
constexpr float box_round_up = 1.0f + 3.0f * 1.1920929e-7f;

}  // namespace rs
