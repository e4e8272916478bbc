// Per-ray setup of the watertight ray/triangle test (Woop, Benthin and Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2013) and its double-precision edge fallback. Shared by the
// baseline scalar kernel and the per-ISA kernels, hence RS_INLINE only.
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

/// Distance to the plane of triangle (a, b, c) along d, dot(n, a - org) / dot(n, d): vertices
/// a, b, c, the offset ao = a - org and d all in one axis order (any permutation: numerator and
/// denominator change sign together). The watertight test decides hit or miss from the signs of
/// U, V, W; its t = sum(U * z) / det, though, loses most bits on long thin triangles, up to 1e-2
/// relative on the shared scenes' trim strips. The plane form keeps a few ulps provided n is
/// taken at the corner opposite the longest edge: there the two edges meet at 60 degrees or
/// more, while the two long edges of a sliver are nearly parallel and their cross product
/// cancels. Nearly collinear "caps" have no good corner (the angle is near 180 degrees): where
/// |p x q|^2 < 1e-3 |p|^2 |q|^2 the lane is redone in double (rare; within `lanes` only).
/// T is float, double, or a SIMD float type.
template <class T>
RS_INLINE T plane_distance(const T (&a)[3], const T (&b)[3], const T (&c)[3], const T (&ao)[3], const T (&d)[3],
                           [[maybe_unused]] uint32_t lanes = ~0u) {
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
  T t = (nx * ao[0] + ny * ao[1] + nz * ao[2]) / (nx * d[0] + ny * d[1] + nz * d[2]);
  if constexpr (!std::is_same_v<T, double>) {
    const T lp = pick(at_a, lab, pick(at_b, lbc, lca)), lq = pick(at_a, lca, pick(at_b, lab, lbc));
    const auto thin = (nx * nx + ny * ny + nz * nz) < T(1e-3f) * lp * lq;
    const auto redo = [](const float* a3, const float* b3, const float* c3, const float* ao3, const float* d3) {
      const double da[3] = {a3[0], a3[1], a3[2]}, db[3] = {b3[0], b3[1], b3[2]}, dc[3] = {c3[0], c3[1], c3[2]},
                   dao[3] = {ao3[0], ao3[1], ao3[2]}, dd[3] = {d3[0], d3[1], d3[2]};
      return float(plane_distance<double>(da, db, dc, dao, dd));
    };
    if constexpr (scalar) {
      if (RS_UNLIKELY(thin)) {
        const float a3[3] = {a[0], a[1], a[2]}, b3[3] = {b[0], b[1], b[2]}, c3[3] = {c[0], c[1], c[2]};
        const float ao3[3] = {ao[0], ao[1], ao[2]}, d3[3] = {d[0], d[1], d[2]};
        t = redo(a3, b3, c3, ao3, d3);
      }
    } else if (uint32_t m = movemask(thin) & lanes; RS_UNLIKELY(m)) {
      constexpr int W = int(sizeof(T) / sizeof(float));
      alignas(64) float f[16][W];  // a, b, c, ao, d (x, y, z each), t
      for (int k = 0; k < 3; ++k) {
        a[k].storeu(f[k]); b[k].storeu(f[3 + k]); c[k].storeu(f[6 + k]); ao[k].storeu(f[9 + k]); d[k].storeu(f[12 + k]);
      }
      t.storeu(f[15]);
      for (; m; m &= m - 1) {
        const int i = __builtin_ctz(m);
        const float a3[3] = {f[0][i], f[1][i], f[2][i]}, b3[3] = {f[3][i], f[4][i], f[5][i]},
                    c3[3] = {f[6][i], f[7][i], f[8][i]}, ao3[3] = {f[9][i], f[10][i], f[11][i]},
                    d3[3] = {f[12][i], f[13][i], f[14][i]};
        f[15][i] = redo(a3, b3, c3, ao3, d3);
      }
      t = T::loadu(f[15]);
    }
  }
  return t;
}

/// Slab padding for boxes (Woop et al. 4.1, Embree's robust mode): scaling the near distance
/// down and the far distance up by 3 ulps covers the rounding of (plane - org) * (1 / dir), so
/// the box test never rejects a ray that the watertight triangle test would accept.
constexpr float box_round_down = 1.0f - 3.0f * 1.1920929e-7f;
constexpr float box_round_up = 1.0f + 3.0f * 1.1920929e-7f;

}  // namespace rs
