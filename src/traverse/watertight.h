// Per-ray setup of the watertight ray/triangle test (Woop, Benthin and Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2013) and its double-precision edge fallback. Shared by the
// baseline scalar kernel and the per-ISA kernels, hence RS_INLINE only.
#pragma once
#include <cmath>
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

/// Distance to the plane of a triangle, dot(n, a) / dot(n, d) with n = e1 x e2: e1, e2 its edges
/// from vertex a, a relative to the ray origin, d the direction, all in one axis order (any
/// permutation: num and den change sign together). The watertight test decides hit or miss
/// from the signs of U, V, W; its t = sum(U * z) / det, though, loses most bits on long thin
/// triangles (U, V, W are tiny differences of large products), up to 1e-2 relative on the
/// shared scenes' trim strips. The plane form, as Embree's robust kernel uses, keeps a few
/// ulps. T is float or a SIMD float type.
template <class T>
RS_INLINE T plane_distance(T e1x, T e1y, T e1z, T e2x, T e2y, T e2z, T ax, T ay, T az, T dx, T dy, T dz) {
  const T nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
  return (nx * ax + ny * ay + nz * az) / (nx * dx + ny * dy + nz * dz);
}

/// Slab padding for boxes (Woop et al. 4.1, Embree's robust mode): scaling the near distance
/// down and the far distance up by 3 ulps covers the rounding of (plane - org) * (1 / dir), so
/// the box test never rejects a ray that the watertight triangle test would accept.
constexpr float box_round_down = 1.0f - 3.0f * 1.1920929e-7f;
constexpr float box_round_up = 1.0f + 3.0f * 1.1920929e-7f;

}  // namespace rs
