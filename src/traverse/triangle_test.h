// The two ray/triangle tests of every kernel (TriangleTest, bvh/bvh8.h), written once over the
// lane type F: "1 ray x 8 triangles" (F = vfloat8: two TriBlock4 loaded, the ray broadcast),
// "W rays x 1 triangle" (F = vfloat<W>: the triangle broadcast, one ray per lane) and the
// scalar kernel (F = float). The caller loads the triangle data into lanes; everything after
// that is here, so every kernel gets bit-identical hits for the same (ray, triangle).
//
//  - watertight (Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection", JCGT 2013):
//    vertices relative to the origin, sheared so the ray runs along +z, and the 2D edge
//    functions U, V, W; a hit iff they share a sign, zeros included. The edge functions are
//    Kahan's differences of products, whose sign is exact: a shared edge gets opposite signs in
//    its two triangles, and 0 only for a true 0 (a ray exactly through the edge: both
//    triangles report it, the tie rule picks one), so unlike the paper's float products they
//    need no redo in double. Needs -ffp-contract=off: Kahan's form and the neighbour's mirror
//    computation rely on each product being rounded where it is written. t comes from the
//    triangle's plane and its precomputed unit normal; grazing rays, and nearly collinear
//    triangles (no normal), redo it in double from the vertices.
//  - moller (Moller-Trumbore in Embree's form, on precomputed edges and normal): divisions
//    deferred, signs folded by the determinant's sign. Not watertight.
// Per-ISA TUs and the baseline scalar kernel (RS_INLINE templates, static out-of-line helpers).
#pragma once
#include <cmath>
#include <cstdint>
#include <utility>
#include "bvh/bvh8.h"
#include "core/platform.h"
#include "core/ray.h"
#include "simd/vtypes.h"

namespace rs {

template <class F> using MaskOf = decltype(F() < F());

/// Scalar lane access for the rare per-lane paths (W = 1: the value itself).
template <class F> RS_INLINE void store_lanes(F v, float* out) {
  if constexpr (std::is_same_v<F, float>) *out = v;
  else v.storeu(out);
}
template <class F> RS_INLINE F load_lanes(const float* in) {
  if constexpr (std::is_same_v<F, float>) return *in;
  else return F::loadu(in);
}
template <class F> constexpr int lanes_of = std::is_same_v<F, float> ? 1 : int(sizeof(F) / sizeof(float));

/// Whether a closest-hit candidate (t, prim), already inside [tnear, tfar], beats the best so
/// far (tfar, best): nearer, or as near with a smaller triangle index (unsigned: invalid_prim,
/// no hit yet, loses to every triangle). The tie rule makes a ray's hit independent of the
/// order in which a kernel tests triangles, and ORST's order depends on the other rays of its
/// stream: without it a ray through a shared edge could report either triangle, and a render's
/// image would depend on how its tiles were grouped into streams (regions, deferred batches).
template <class F, class I>
RS_INLINE MaskOf<F> closer_hit(F t, I prim, F tfar, I best) {
  if constexpr (std::is_same_v<F, float>) {
    return t < tfar || (t == tfar && uint32_t(prim) < uint32_t(best));
  } else {
    const I bias(int32_t(0x80000000u));  // unsigned order by a signed compare
    return (t < tfar) | ((t == tfar) & ((prim ^ bias) < (best ^ bias)));
  }
}

/// The candidates `ok` (W rays x 1 triangle prim) that beat their best so far (closer_hit), for
/// callers whose triangle test already keeps t <= tfar: the compare runs only when a lane is at
/// or beyond its tfar (a tie, or a Moller t rounded past tfar), which is rare.
template <class M, class F, class I>
RS_INLINE M keep_closer(M ok, F t, uint32_t prim, F tfar, I best) {
  if (RS_UNLIKELY(any(ok & (t >= tfar)))) ok = ok & closer_hit(t, I(int32_t(prim)), tfar, best);
  return ok;
}

// ---- watertight ---------------------------------------------------------------------------

/// Per-ray setup of the watertight test: kz is the axis of the largest |dir| component; kx, ky
/// follow it cyclically and are swapped when dir[kz] < 0, which keeps the winding.
struct WatertightSetup {
  int k[3];         ///< kx, ky, kz
  float sx, sy;  ///< shear: dir[kx] / dir[kz], dir[ky] / dir[kz]
  float org[3], dir[3];  ///< in the order kx, ky, kz
  float dd;              ///< |dir|^2
};

RS_INLINE WatertightSetup watertight_setup(Vec3 org, Vec3 dir) {
  WatertightSetup s;
  const float ax = std::fabs(dir.x), ay = std::fabs(dir.y), az = std::fabs(dir.z);
  // kz = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2), NaN included, the swap of kx and ky
  // by the sign of dir[kz], and the lookups by axis, as arithmetic and array loads: written as
  // selects (and through Vec3::operator[]) GCC made them branches that random directions
  // mispredict, once per ray
  const int gxy = ax >= ay, gxz = ax >= az, gyz = ay >= az;
  const int kz = 2 - 2 * (gxy & gxz) - ((gxy ^ 1) & gyz);
  const float o[3] = {org.x, org.y, org.z}, d[3] = {dir.x, dir.y, dir.z};
  static constexpr int next[3] = {1, 2, 0};
  const int neg = d[kz] < 0.0f;
  const int k1 = next[kz], k2 = next[k1];
  const int kx = neg * k2 + (1 - neg) * k1, ky = neg * k1 + (1 - neg) * k2;
  s.k[0] = kx, s.k[1] = ky, s.k[2] = kz;
  // one division: the shear only has to be the same for every triangle the ray meets
  const float sz = 1.0f / d[kz];
  s.sx = d[kx] * sz;
  s.sy = d[ky] * sz;
  for (int i = 0; i < 3; ++i) s.org[i] = o[s.k[i]], s.dir[i] = d[s.k[i]];
  s.dd = dot(dir, dir);
  return s;
}

/// watertight_setup of W rays per instruction (F = vfloat<W>, I = vint<W>; the stream kernels'
/// local rays): the same values, with selects where the scalar form looks up by axis. rdir =
/// 1 / dir per axis (the slab constants'), so sz = rdir[kz] is the scalar form's one division.
/// Gives the shear, |dir|^2 and the axis code kx | ky << 2 | kz << 4.
template <class F, class I>
RS_INLINE void watertight_setup_lanes(const F (&dir)[3], const F (&rdir)[3], F& sx, F& sy, F& dd, I& kcode) {
  using M = decltype(F() < F());
  const F ad[3] = {vabs(dir[0]), vabs(dir[1]), vabs(dir[2])};
  const M gxy = ad[0] >= ad[1], gxz = ad[0] >= ad[2], gyz = ad[1] >= ad[2];
  const I kz = select(gxy, select(gxz, I(0), I(2)), select(gyz, I(1), I(2)));
  const M z0 = kz == I(0), z1 = kz == I(1);
  const auto pick = [](M k0, M k1, const F (&v)[3]) { return select(k0, v[0], select(k1, v[1], v[2])); };
  const M neg = pick(z0, z1, dir) < F(0.0f);
  const I k1 = select(z0, I(1), select(z1, I(2), I(0))), k2 = select(z0, I(2), select(z1, I(0), I(1)));
  const I kx = select(neg, k2, k1), ky = select(neg, k1, k2);
  const F sz = pick(z0, z1, rdir);
  sx = pick(kx == I(0), kx == I(1), dir) * sz;
  sy = pick(ky == I(0), ky == I(1), dir) * sz;
  dd = dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2];  // dot(dir, dir), same order
  kcode = kx | ky << 2 | kz << 4;
}

/// t = dot(n, a - o) / dot(n, d) of one lane in double, with n = (b - a) x (c - a) from the
/// exact float inputs: for grazing rays, where the float form loses up to eps / cos(n, d).
/// Out of line (rare) and static (internal linkage), so every TU, of whatever ISA, has its own.
RS_NOINLINE static inline float watertight_t_exact(const float (&a)[3], const float (&b)[3], const float (&c)[3],
                                                   const float (&o)[3], const float (&d)[3]) {
  double p[3], q[3], r[3];
  for (int i = 0; i < 3; ++i) p[i] = double(b[i]) - a[i], q[i] = double(c[i]) - a[i], r[i] = double(a[i]) - o[i];
  const double n[3] = {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
  return float((n[0] * r[0] + n[1] * r[1] + n[2] * r[2]) / (n[0] * double(d[0]) + n[1] * double(d[1]) + n[2] * double(d[2])));
}

/// One ray against one triangle per lane, after the edge stage: the edge functions, for the
/// hit stage (det) and the barycentrics of the lanes that pass.
template <class F>
struct WatertightEdges {
  F u, v, w;
};

/// a * b - c * d within 2 ulps (Kahan's difference of products: c * d's rounding error is
/// recovered by an fma and subtracted). The edge functions of long thin triangles cancel: with
/// plain float products their barycentrics were off by up to 1e-4 (oracle: a 6 m x 0.7 mm
/// sliver). The sign is exact (0 only for a true 0; a relative error of 2 ulps, short of
/// products that underflow to subnormals), so shared edges still get opposite signs in their
/// two triangles and the test stays watertight. (The sign-exact form also makes the paper's
/// redo of zero edge functions in double unnecessary: without it the kernels run 1-7 % faster,
/// bench/traverse/RESULTS-traverse.md Traversal XIII.)
template <class F>
RS_INLINE F diff_of_products(F a, F b, F c, F d) {
  const F cd = c * d;
  return fmsub(a, b, cd) - fmsub(c, d, cd);
}

/// Edge stage. tri(k, i) loads component i (in the ray's axis order kx, ky, kz) of vertex k
/// into lanes; o is the origin in that order. Returns the lanes inside all three edges, ties
/// (exact zeros) included: only those can hit.
template <class F, class Tri>
RS_INLINE MaskOf<F> watertight_edges(const Tri& tri, const F (&o)[3], F sx, F sy, WatertightEdges<F>& e) {
  // The shear may use fma: it maps each vertex the same way in every triangle, so shared
  // vertices stay bit-identical.
  const F az = tri(0, 2) - o[2];
  const F ax = fnmadd(sx, az, tri(0, 0) - o[0]), ay = fnmadd(sy, az, tri(0, 1) - o[1]);
  const F bz = tri(1, 2) - o[2];
  const F bx = fnmadd(sx, bz, tri(1, 0) - o[0]), by = fnmadd(sy, bz, tri(1, 1) - o[1]);
  const F cz = tri(2, 2) - o[2];
  const F cx = fnmadd(sx, cz, tri(2, 0) - o[0]), cy = fnmadd(sy, cz, tri(2, 1) - o[1]);
  e.u = diff_of_products(cx, by, cy, bx);
  e.v = diff_of_products(ax, cy, ay, cx);
  e.w = diff_of_products(bx, ay, by, ax);
  const F zero(0.0f);
  return (vmin(vmin(e.u, e.v), e.w) >= zero) | (vmax(vmax(e.u, e.v), e.w) <= zero);
}

/// Hit stage of the lanes `cand` (from watertight_edges): the determinant, t from the unit
/// normal (nrm(i): component i in the ray's axis order), and [tnear, tfar]. o, d are the ray
/// in that axis order, dd = |d|^2. Returns the hit lanes with t and det (barycentrics of v1,
/// v2: e.v / det, e.w / det).
template <class F, class Tri, class Nrm>
RS_INLINE MaskOf<F> watertight_hit(MaskOf<F> cand, const WatertightEdges<F>& e, const Tri& tri, const Nrm& nrm,
                                   const F (&o)[3], const F (&d)[3], F dd, F tnear, F tfar, F& t, F& det) {
  using M = MaskOf<F>;
  constexpr int W = lanes_of<F>;
  const F zero(0.0f);
  det = e.u + e.v + e.w;
  const F n0 = nrm(0), n1 = nrm(1), n2 = nrm(2);
  const F den = fmadd(n2, d[2], fmadd(n1, d[1], n0 * d[0]));
  const F num = fmadd(n2, tri(0, 2) - o[2], fmadd(n1, tri(0, 1) - o[1], n0 * (tri(0, 0) - o[0])));
  t = num / den;
  const M ok = cand & (det != zero);
  // grazing (|cos(n, d)| < 1e-3; n is a unit vector), or a cap triangle (n is NaN, bvh8.h):
  // t in double
  if (const uint32_t g = movemask(andnot(den * den >= F(1e-6f) * dd, ok)); RS_UNLIKELY(g)) {
    alignas(64) float f[16][W];
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) store_lanes(tri(k, i), f[3 * k + i]);
    for (int i = 0; i < 3; ++i) store_lanes(o[i], f[9 + i]), store_lanes(d[i], f[12 + i]);
    store_lanes(t, f[15]);
    for (uint32_t m = g; m; m &= m - 1) {
      const int i = __builtin_ctz(m);
      const float ai[3] = {f[0][i], f[1][i], f[2][i]}, bi[3] = {f[3][i], f[4][i], f[5][i]},
                  ci[3] = {f[6][i], f[7][i], f[8][i]}, oi[3] = {f[9][i], f[10][i], f[11][i]},
                  di[3] = {f[12][i], f[13][i], f[14][i]};
      f[15][i] = watertight_t_exact(ai, bi, ci, oi, di);
    }
    t = load_lanes<F>(f[15]);
  }
  return ok & (t >= tnear) & (t <= tfar);
}

// ---- Moller-Trumbore ----------------------------------------------------------------------

/// One ray against one triangle per lane (Embree's MoellerTrumboreIntersector1). tri(k, a)
/// loads axis a of v0 (k = 0), e1 = v0 - v1 (k = 1) or e2 = v2 - v0 (k = 2), nrm(a) of ng =
/// (v1 - v0) x (v2 - v0); o and d are the ray. Returns the hit lanes in [tnear, tfar] with T,
/// U, V and |den|: t = T / |den|, u = U / |den|, v = V / |den|.
template <class F, class Tri, class Nrm>
RS_INLINE MaskOf<F> moller_test(const Tri& tri, const Nrm& nrm, const F (&o)[3], const F (&d)[3], F tnear, F tfar,
                                F& T, F& U, F& V, F& absden) {
  using M = MaskOf<F>;
  const F cx = tri(0, 0) - o[0], cy = tri(0, 1) - o[1], cz = tri(0, 2) - o[2];
  const F rx = fmsub(cy, d[2], cz * d[1]), ry = fmsub(cz, d[0], cx * d[2]), rz = fmsub(cx, d[1], cy * d[0]);
  const F n0 = nrm(0), n1 = nrm(1), n2 = nrm(2);
  const F den = fmadd(n2, d[2], fmadd(n1, d[1], n0 * d[0]));
  absden = vabs(den);
  U = xorsign(fmadd(rz, tri(2, 2), fmadd(ry, tri(2, 1), rx * tri(2, 0))), den);
  V = xorsign(fmadd(rz, tri(1, 2), fmadd(ry, tri(1, 1), rx * tri(1, 0))), den);
  const F zero(0.0f);
  const M edge = (den != zero) & (U >= zero) & (V >= zero) & (U + V <= absden);
  if (none(edge)) return edge;
  T = xorsign(fmadd(n2, cz, fmadd(n1, cy, n0 * cx)), den);
  return edge & (T >= absden * tnear) & (T <= absden * tfar);
}

}  // namespace rs
