// Per-ray setup of the watertight ray/triangle test (Woop, Benthin and Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2013) and its double-precision edge fallback. Shared by the
// baseline scalar kernel and the per-ISA kernels, hence RS_INLINE only.
#pragma once
#include <cmath>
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
/// cancels. T is float or a SIMD float type.
template <class T>
RS_INLINE T plane_distance(const T (&a)[3], const T (&b)[3], const T (&c)[3], const T (&ao)[3], const T (&d)[3]) {
  const auto pick = [](auto m, T x, T y) {
    if constexpr (std::is_same_v<T, float>) return m ? x : y;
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
  return (nx * ao[0] + ny * ao[1] + nz * ao[2]) / (nx * d[0] + ny * d[1] + nz * d[2]);
}

/// Slab padding for boxes (Woop et al. 4.1, Embree's robust mode): scaling the near distance
/// down and the far distance up by 3 ulps covers the rounding of (plane - org) * (1 / dir), so
/// the box test never rejects a ray that the watertight triangle test would accept.
constexpr float box_round_down = 1.0f - 3.0f * 1.1920929e-7f;
constexpr float box_round_up = 1.0f + 3.0f * 1.1920929e-7f;

}  // namespace rs
