// The one ray/box slab test of every kernel, in the two shapes Embree's intersectNode has:
// "1 ray x 8 children" (F = vfloat8, the ray's constants broadcast, a node's planes loaded)
// and "W rays x 1 box" (F = vfloat<W>, one ray per lane, a child's planes broadcast); W = 1 is
// the scalar kernel. Every shape computes the same per-(ray, box) arithmetic.
//
// Robustness (Woop et al. 2013, 4.1; Embree's robust mode), for the watertight test's BVHs: a
// box the ray truly meets within [tnear, tfar] is never rejected, so the watertight triangle
// test inside it is never skipped. (The Moller test's BVHs take the plain fast form, as
// Embree's default kernels do: that test lets rays through edges anyway.)
// Two forms, chosen once per ray (slab_exact):
//  - fast: t = fma(plane, rdir, c) per plane with c = -org * rdir (Embree's form: 6 fma, then a
//    tree of 3 max and 3 min). Its error is at most 2 eps |t| + 1.01 eps |org * rdir| (eps =
//    2^-24: the roundings of 1 / dir, of c and of the fma), so the interval is widened to
//    [tn (1 - s) - E, tf (1 + s) + E] with s = 2^-20 and E = 2^-20 max |org * rdir| (two more
//    fma): conservative by a factor of 8, and the boxes grow by about 1e-6 of their distance.
//  - exact: t = (plane - org) * rdir, widened by (1 -/+ s): for rays with a zero or tiny
//    direction component, where the fma form's products would overflow or lose the axis.
//    rdir = 1/0 = +-inf there, and (plane - org) * inf is -inf, +inf, or NaN (origin on the
//    plane); max/min return their second operand for NaN, so a NaN slab is ignored.
// Per-ISA TUs and the baseline scalar kernel (RS_INLINE templates only).
#pragma once
#include <cmath>
#include <cstdint>
#include "bvh/bvh8.h"
#include "core/platform.h"
#include "core/ray.h"
#include "simd/vtypes.h"

namespace rs {

/// Relative widening s of the slab interval (see the file comment).
constexpr float slab_pad = 0x1p-20f;
constexpr float slab_scale_near = 1.0f - slab_pad, slab_scale_far = 1.0f + slab_pad;

/// Whether a ray needs the exact slab form: a direction component of zero, or so small that
/// plane * (1 / dir) could overflow for the scene's coordinates (`reach`: max |coordinate| of
/// the BVH bounds and the origin, slab_reach). Per lane, F = vfloat<W> (the stream kernels'
/// setup of W rays); the one-ray forms below do the same operations: vmin / vmax are
/// a < b ? a : b (minss / maxss) in both, so they give the same answer, NaN included. Plain
/// compares: std::fmin is a libm call, and the nested form ax < ay ? (ax < az ? ax : az) : ...
/// compiled to branches that random directions mispredict.
template <class F>
RS_INLINE auto slab_exact_of(const F (&dir)[3], F reach) {
  const F m = vmin(vmin(vabs(dir[0]), vabs(dir[1])), vabs(dir[2]));
  return !(m * F(0x1p100f) > reach);  // also true for NaN
}

/// Largest |coordinate| the box test of a ray multiplies by 1 / dir: the origin's and the
/// BVH's (Bvh8::reach). Per lane, as slab_exact_of.
template <class F>
RS_INLINE F slab_reach_of(const F (&org)[3], float bvh_reach) {
  return vmax(vmax(vmax(vabs(org[0]), vabs(org[1])), vabs(org[2])), F(bvh_reach));
}

// The one-ray forms, written out: through the templates at F = float single mode rendered 1-2 %
// slower (GCC 12; pinned A/B, three interiors).
RS_INLINE bool slab_exact(Vec3 dir, float reach) {
  const float ax = std::fabs(dir.x), ay = std::fabs(dir.y), az = std::fabs(dir.z);
  float m = ax < ay ? ax : ay;
  m = m < az ? m : az;
  return !(m * 0x1p100f > reach);  // also true for NaN
}

RS_INLINE float slab_reach(const Bvh8& bvh, Vec3 org) {
  const float ax = std::fabs(org.x), ay = std::fabs(org.y), az = std::fabs(org.z);
  float m = ax > ay ? ax : ay;  // maxss, as in slab_exact
  m = m > az ? m : az;
  return m > bvh.reach ? m : bvh.reach;
}

/// Slab constants of one ray (scalar; broadcast or gathered into lanes by the kernels). Fast
/// form: rdir, c = -org * rdir and the absolute widening E. Exact form: rdir, c = org, E = 0.
struct SlabRay {
  float rdir[3], c[3], e;
};

/// The fast form's slab constants per lane (F = vfloat<W>): slab_ray's operations.
template <class F>
RS_INLINE void slab_constants_fast(const F (&org)[3], const F (&dir)[3], F (&rdir)[3], F (&c)[3], F& e) {
  F qmax(0.0f);
  for (int a = 0; a < 3; ++a) {
    rdir[a] = F(1.0f) / dir[a];
    const F q = org[a] * rdir[a];
    c[a] = -q;
    qmax = vmax(vabs(q), qmax);  // fabs(q) > qmax ? fabs(q) : qmax
  }
  e = qmax * F(slab_pad);
}

/// Slab constants of one ray, fast or exact form (written out, as slab_exact).
RS_INLINE SlabRay slab_ray(Vec3 org, Vec3 dir, bool exact) {
  SlabRay r;
  float qmax = 0.0f;
  for (int a = 0; a < 3; ++a) {
    r.rdir[a] = 1.0f / dir[a];  // +-inf for dir = 0 (exact form only)
    const float q = org[a] * r.rdir[a];
    r.c[a] = exact ? org[a] : -q;
    qmax = std::fabs(q) > qmax ? std::fabs(q) : qmax;
  }
  r.e = exact ? 0.0f : qmax * slab_pad;
  return r;
}

/// Bit a set: dir[a] < 0 (that axis enters through the box's hi plane). -0 counts as negative,
/// as 1 / -0 = -inf.
RS_INLINE uint32_t dir_octant(Vec3 dir) {
  return uint32_t(std::signbit(dir.x)) | uint32_t(std::signbit(dir.y)) << 1 | uint32_t(std::signbit(dir.z)) << 2;
}

/// The slab test of one (ray, box) pair per lane: entry and exit planes pn, pf per axis, the
/// ray's constants (SlabRay in lanes), and [tnear, tfar]. Returns the lanes whose interval is
/// not empty; tn gets its lower end. Robust (the watertight test's BVHs): the interval is
/// widened as the file comment says, so tn is a lower bound of the true entry distance.
/// Otherwise (the Moller test's, like Embree's default kernels) the plain fma form.
template <bool Exact, bool Robust, class F>
RS_INLINE auto slab_test(const F (&pn)[3], const F (&pf)[3], const F (&rdir)[3], const F (&c)[3], F e, F tnear,
                         F tfar, F& tn) {
  if constexpr (!Exact) {
    // trees of max/min: two levels of latency instead of three
    const F a = vmax(vmax(fmadd(pn[0], rdir[0], c[0]), fmadd(pn[1], rdir[1], c[1])), vmax(fmadd(pn[2], rdir[2], c[2]), tnear));
    const F b = vmin(vmin(fmadd(pf[0], rdir[0], c[0]), fmadd(pf[1], rdir[1], c[1])), vmin(fmadd(pf[2], rdir[2], c[2]), tfar));
    if constexpr (!Robust) {
      tn = a;
      return a <= b;
    } else {
      tn = fmsub(a, F(slab_scale_near), e);
      return tn <= fmadd(b, F(slab_scale_far), e);
    }
  } else {
    // NaN-able terms first in each max/min (see the file comment)
    const F a = vmax((pn[0] - c[0]) * rdir[0], vmax((pn[1] - c[1]) * rdir[1], vmax((pn[2] - c[2]) * rdir[2], tnear)));
    const F b = vmin((pf[0] - c[0]) * rdir[0], vmin((pf[1] - c[1]) * rdir[1], vmin((pf[2] - c[2]) * rdir[2], tfar)));
    tn = a * F(slab_scale_near);
    return tn <= b * F(slab_scale_far);
  }
}

/// Whether BVHs for triangle test t get the widened (robust) box test.
constexpr bool robust_boxes(TriangleTest t) { return t == TriangleTest::watertight; }

}  // namespace rs
