// SIMD over rays for the stream kernels: the W rays of a group (W = 8 with AVX2, 16 with
// AVX-512) are gathered by id into registers once per node visit, and each of the node's
// children (or each triangle of a leaf) is broadcast and tested against all W rays in one op
// (Embree's packet layout, Barringer and Akenine-Möller's "rays per lane"). The per-(ray, box)
// and per-(ray, triangle) arithmetic is the single-ray kernel's, operation for operation, so
// results are bit-identical except for the order ties are resolved in. What it saves over a
// ray-at-a-time stream: the per-ray setup, stack and loop work at every node and leaf.
// Per-ISA TUs only (RS_INLINE / templates in rs::RS_ISA).
#pragma once
#include <algorithm>
#include <cmath>
#include "traverse/stream_common.h"

namespace rs::RS_ISA {

/// One ray of a lane stream, 64 bytes so that a gather of its fields touches one cache line:
/// the box test's data in the first half, the leaf test's and the result in the second.
struct alignas(64) LaneRay {
  float org[3];
  float tnear;
  float rdir[3];
  float tfar;    ///< shrinks with each hit; -inf once an any-hit ray is occluded
  float sx, sy, sz;  ///< Woop shear (woop_setup)
  int32_t kcode;     ///< Woop axes kx | ky << 2 | kz << 4
  float u, v;        ///< barycentrics of the closest hit so far
  uint32_t prim;     ///< invalid_prim until a hit
  uint32_t id;       ///< the caller's ray id
};
static_assert(sizeof(LaneRay) == 64);
constexpr int lane_ray_stride = 16;  ///< floats per LaneRay (gather index = local ray * 16)

/// Per-thread scratch of a lane stream kernel: the rays, their directions (for the
/// single-ray fallback) and direction octants.
struct LaneScratch {
  aligned_vector<LaneRay> rays;
  aligned_vector<float> dir;  ///< 3 per ray
  aligned_vector<uint8_t> octant;
  aligned_vector<uint8_t> occluded;
};

/// Loads rays ids[first..first+count) (the ids themselves when ids is null) as local rays.
template <bool Any>
RS_INLINE void load_lanes(LaneScratch& sc, const RaySoA& rs, const uint32_t* ids, size_t first, size_t count) {
  if (sc.rays.size() < count) {
    sc.rays.resize(count);
    sc.dir.resize(count * 3);
    sc.octant.resize(count);
    sc.occluded.resize(count + 4);  // + 4: read as 32-bit words by orst_partition16
  }
  if constexpr (Any) std::fill(sc.occluded.begin(), sc.occluded.begin() + ptrdiff_t(count), uint8_t(0));
  for (size_t i = 0; i < count; ++i) {
    const size_t j = first + i;
    const uint32_t id = ids ? ids[j] : uint32_t(j);
    LaneRay& s = sc.rays[i];
    const Vec3 d{rs.dir_x[id], rs.dir_y[id], rs.dir_z[id]};
    s.org[0] = rs.org_x[id];
    s.org[1] = rs.org_y[id];
    s.org[2] = rs.org_z[id];
    s.tnear = rs.tnear[id];
    s.tfar = rs.tfar[id];
    // 1/0 = +-inf on purpose, as in make_trav_ray1: see lane_box_hits.
    for (int a = 0; a < 3; ++a) s.rdir[a] = 1.0f / d[a];
    const WoopSetup w = woop_setup(d);
    s.sx = w.sx;
    s.sy = w.sy;
    s.sz = w.sz;
    s.kcode = w.kx | w.ky << 2 | w.kz << 4;
    s.u = s.v = 0.0f;
    s.prim = invalid_prim;
    s.id = id;
    float* dd = sc.dir.data() + 3 * i;
    dd[0] = d.x;
    dd[1] = d.y;
    dd[2] = d.z;
    sc.octant[i] = uint8_t(uint32_t(std::signbit(s.rdir[0])) | uint32_t(std::signbit(s.rdir[1])) << 1 |
                           uint32_t(std::signbit(s.rdir[2])) << 2);
  }
}

RS_INLINE void store_lane_hits(const LaneScratch& sc, size_t count, const HitSoA& out) {
  for (size_t i = 0; i < count; ++i) {
    const LaneRay& s = sc.rays[i];
    const bool hit = s.prim != invalid_prim;
    out.t[s.id] = hit ? s.tfar : inf;
    out.u[s.id] = s.u;
    out.v[s.id] = s.v;
    out.prim[s.id] = s.prim;
  }
}
RS_INLINE void store_lane_occluded(const LaneScratch& sc, size_t count, uint8_t* out) {
  for (size_t i = 0; i < count; ++i) out[sc.rays[i].id] = sc.occluded[i];
}

/// Traces ids[0..count) chunk by chunk of at most stream_max_chunk rays.
template <bool Any, class Trace>
RS_INLINE void trace_lane_chunks(LaneScratch& sc, const RaySoA& rays, const uint32_t* ids, size_t count,
                                 const HitSoA* hits, uint8_t* occluded, Trace&& trace) {
  for (size_t first = 0; first < count; first += stream_max_chunk) {
    const uint32_t n = uint32_t(std::min(stream_max_chunk, count - first));
    load_lanes<Any>(sc, rays, ids, first, n);
    trace(n);
    if constexpr (Any) store_lane_occluded(sc, n, occluded);
    else store_lane_hits(sc, n, *hits);
  }
}

/// Float field f of the rays at gather indices rec (local ray * lane_ray_stride).
template <int W>
RS_INLINE vfloat<W> lane_field(const LaneRay* rays, vint<W> rec, int f) {
  return gather(reinterpret_cast<const float*>(rays) + f, rec);
}

/// Box-test data of W rays (SoA registers).
template <int W>
struct LaneBox {
  vfloat<W> ox, oy, oz, rx, ry, rz, tnear, tfar;
};

template <int W>
RS_INLINE LaneBox<W> gather_box(const LaneRay* rays, vint<W> rec) {
  return {lane_field<W>(rays, rec, 0), lane_field<W>(rays, rec, 1), lane_field<W>(rays, rec, 2),
          lane_field<W>(rays, rec, 4), lane_field<W>(rays, rec, 5), lane_field<W>(rays, rec, 6),
          lane_field<W>(rays, rec, 3), lane_field<W>(rays, rec, 7)};
}

/// Gather indices of the rays ids[0..W) (ids must have W readable entries; lanes past the
/// group are masked by the caller).
template <int W>
RS_INLINE vint<W> lane_records(const uint32_t* ids) {
  return loadu<W>(reinterpret_cast<const int32_t*>(ids)) << 4;
}

/// Child c of n against W rays of one direction octant: the slab test of ray_box_hits
/// (and the single-ray kernel) lane for lane: (plane - org) * rdir, 3-ulp padding of the
/// distances (box_round_down/up, conservative against the watertight triangle test), and
/// max/min that return the second operand for NaN, so that 0 * inf (origin on a plane,
/// direction 0 along it) ignores the axis. Returns the hitting lanes and their entry distances.
template <int W>
RS_INLINE vmask<W> lane_box_child(const Bvh8Node& n, uint32_t octant, uint32_t c, const LaneBox<W>& r, vfloat<W>& tn) {
  const float* nx = (octant & 1) ? n.hi_x : n.lo_x;
  const float* fx = (octant & 1) ? n.lo_x : n.hi_x;
  const float* ny = (octant & 2) ? n.hi_y : n.lo_y;
  const float* fy = (octant & 2) ? n.lo_y : n.hi_y;
  const float* nz = (octant & 4) ? n.hi_z : n.lo_z;
  const float* fz = (octant & 4) ? n.lo_z : n.hi_z;
  const vfloat<W> tnx = (vfloat<W>(nx[c]) - r.ox) * r.rx;
  const vfloat<W> tny = (vfloat<W>(ny[c]) - r.oy) * r.ry;
  const vfloat<W> tnz = (vfloat<W>(nz[c]) - r.oz) * r.rz;
  const vfloat<W> tfx = (vfloat<W>(fx[c]) - r.ox) * r.rx;
  const vfloat<W> tfy = (vfloat<W>(fy[c]) - r.oy) * r.ry;
  const vfloat<W> tfz = (vfloat<W>(fz[c]) - r.oz) * r.rz;
  tn = vmax(tnx, vmax(tny, vmax(tnz, r.tnear)));
  const vfloat<W> tf = vmin(tfx, vmin(tfy, vmin(tfz, r.tfar)));
  return tn * vfloat<W>(box_round_down) <= tf * vfloat<W>(box_round_up);
}

/// Bits of the non-empty child slots of n.
RS_INLINE uint32_t node_slots(const Bvh8Node& n) {
  const vint8 c = vint8::load(reinterpret_cast<const int32_t*>(n.child));
  return movemask(vmask8(_mm256_cmpeq_epi32(c, vint8(int32_t(bvh8_empty))))) ^ 0xFFu;
}

/// The watertight test (Woop et al. 2013) of one triangle against W rays that share the axis
/// permutation kx, ky, kz: intersect_tri8's operations lane for lane (fma only in the shear,
/// edges without, exact-zero edges redone in double). p points at the triangle's v0x in its
/// TriBlock4 (components 4 floats apart). Returns the lanes of `act` hit in [tnear, tfar] and
/// for them t and the barycentrics. dir (3 floats per local ray) and lane_ids give the lanes'
/// unsheared directions for plane_distance's rare exact path.
template <int W>
RS_INLINE vmask<W> lane_tri(const float* p, int kx, int ky, int kz, const vfloat<W> (&o)[3], vfloat<W> sx,
                            vfloat<W> sy, vfloat<W> sz, vfloat<W> tnear, vfloat<W> tfar, vmask<W> act, vfloat<W>& t,
                            vfloat<W>& bu, vfloat<W>& bv, const float* dir, const uint32_t* lane_ids) {
  auto comp = [&](int vtx, int axis) { return vfloat<W>(p[(vtx * 3 + axis) * 4]); };
  const vfloat<W> okx = o[kx], oky = o[ky], okz = o[kz];
  const vfloat<W> a_kz = comp(0, kz) - okz, b_kz = comp(1, kz) - okz, c_kz = comp(2, kz) - okz;
  const vfloat<W> ax = fnmadd(sx, a_kz, comp(0, kx) - okx), ay = fnmadd(sy, a_kz, comp(0, ky) - oky);
  const vfloat<W> bx = fnmadd(sx, b_kz, comp(1, kx) - okx), by = fnmadd(sy, b_kz, comp(1, ky) - oky);
  const vfloat<W> cx = fnmadd(sx, c_kz, comp(2, kx) - okx), cy = fnmadd(sy, c_kz, comp(2, ky) - oky);
  vfloat<W> u = cx * by - cy * bx;
  vfloat<W> v = ax * cy - ay * cx;
  vfloat<W> w = bx * ay - by * ax;
  const vfloat<W> zero(0.0f);
  if (uint32_t z = movemask(((u == zero) | (v == zero) | (w == zero)) & act); RS_UNLIKELY(z)) {
    alignas(64) float f[9][W];
    ax.store(f[0]); ay.store(f[1]); bx.store(f[2]); by.store(f[3]); cx.store(f[4]); cy.store(f[5]);
    u.store(f[6]); v.store(f[7]); w.store(f[8]);
    for (; z; z &= z - 1) {
      const int i = __builtin_ctz(z);
      woop_edges_double(f[0][i], f[1][i], f[2][i], f[3][i], f[4][i], f[5][i], f[6][i], f[7][i], f[8][i]);
    }
    u = vfloat<W>::load(f[6]); v = vfloat<W>::load(f[7]); w = vfloat<W>::load(f[8]);
  }
  const vfloat<W> det = u + v + w;
  const vmask<W> inside = ((vmin(vmin(u, v), w) >= zero) | (vmax(vmax(u, v), w) <= zero)) & (det != zero) & act;
  if (none(inside)) return inside;
  // t from the plane (plane_distance), in the permuted frame where d = d_kz * (sx, sy, 1)
  const vfloat<W> va[3] = {comp(0, kx), comp(0, ky), comp(0, kz)}, vb[3] = {comp(1, kx), comp(1, ky), comp(1, kz)},
                  vc[3] = {comp(2, kx), comp(2, ky), comp(2, kz)};
  const vfloat<W> op[3] = {okx, oky, okz}, d[3] = {sx, sy, vfloat<W>(1.0f)};
  vmask<W> redo;
  t = plane_distance(va, vb, vc, op, d, redo) * sz;
  if (const uint32_t m = movemask(redo & inside); RS_UNLIKELY(m)) {
    alignas(64) float de[3][W] = {};  // the lanes' unsheared directions, order kx, ky, kz
    for (uint32_t b = m; b; b &= b - 1) {
      const int i = __builtin_ctz(b);
      const float* di = dir + 3 * size_t(lane_ids[i]);
      de[0][i] = di[kx]; de[1][i] = di[ky]; de[2][i] = di[kz];
    }
    const vfloat<W> dk[3] = {vfloat<W>::loadu(de[0]), vfloat<W>::loadu(de[1]), vfloat<W>::loadu(de[2])};
    plane_distance_redo(t, m, va, vb, vc, op, dk);
  }
  const vmask<W> ok = inside & (t >= tnear) & (t <= tfar);
  if (none(ok)) return ok;
  bu = v / det;
  bv = w / det;
  return ok;
}

/// Tests the k rays ids[0..k) (ids padded to W readable entries) against the triangles of
/// leaf ref, W rays per op. Closest hit: shrinks tfar and records the hit in the rays. Any
/// hit: marks hit rays occluded and retires them (tfar = -inf, below any tnear, so no later
/// box or triangle test accepts them).
template <int W, bool Any, bool Stats>
RS_INLINE void lane_leaf(const Bvh8& bvh, NodeRef ref, LaneScratch& sc, const uint32_t* ids, uint32_t k,
                         TraversalStats& st) {
  const uint32_t first = leaf_first_block(ref), nblocks = leaf_block_count(ref);
  const TriBlock4* blocks = bvh.blocks.data() + first;
  LaneRay* rays = sc.rays.data();
  float* base = reinterpret_cast<float*>(rays);
  if constexpr (Stats) {
    uint32_t valid = 0;
    for (uint32_t b = 0; b < nblocks; ++b)
      for (int j = 0; j < 4; ++j) valid += blocks[b].prim[j] != invalid_prim ? 1u : 0u;
    st.leaf_visits += k;
    st.tri_tests += uint64_t(valid) * k;
  }
  for (uint32_t i = 0; i < k; i += W) {
    const vint<W> rec = lane_records<W>(ids + i);
    const vmask<W> lanes = first_lanes<W>(int(k - i));
    const vfloat<W> o[3] = {lane_field<W>(rays, rec, 0), lane_field<W>(rays, rec, 1), lane_field<W>(rays, rec, 2)};
    const vfloat<W> tnear = lane_field<W>(rays, rec, 3);
    vfloat<W> tfar = lane_field<W>(rays, rec, 7);
    const vfloat<W> sx = lane_field<W>(rays, rec, 8), sy = lane_field<W>(rays, rec, 9), sz = lane_field<W>(rays, rec, 10);
    const vint<W> kcode = gather(reinterpret_cast<const int32_t*>(rays) + 11, rec);
    alignas(64) int32_t kc[W];
    kcode.store(kc);
    vfloat<W> hu(0.0f), hv(0.0f);
    vint<W> hprim(0);
    vmask<W> hit(false);
    // one pass per distinct axis permutation among the lanes (one for coherent rays)
    vmask<W> remaining = lanes;
    while (any(remaining)) {
      const int32_t code = kc[__builtin_ctz(movemask(remaining))];
      vmask<W> act = remaining & (kcode == vint<W>(code));
      remaining = andnot(act, remaining);
      const int kx = code & 3, ky = (code >> 2) & 3, kz = (code >> 4) & 3;
      bool done = false;  // any hit: every lane of the pass occluded
      for (uint32_t b = 0; b < nblocks && !done; ++b) {
        const TriBlock4& blk = blocks[b];
        for (int j = 0; j < 4 && !done; ++j) {
          const uint32_t prim = blk.prim[j];
          if (prim == invalid_prim) continue;
          vfloat<W> t, bu, bv;
          const vmask<W> ok = lane_tri<W>(blk.v0x + j, kx, ky, kz, o, sx, sy, sz, tnear, tfar, act, t, bu, bv,
                                                  sc.dir.data(), ids + i);
          if (none(ok)) continue;
          hit |= ok;
          if constexpr (Any) {
            act = andnot(ok, act);
            done = none(act);
          } else {
            tfar = select(ok, t, tfar);
            hu = select(ok, bu, hu);
            hv = select(ok, bv, hv);
            hprim = select(ok, vint<W>(int32_t(prim)), hprim);
          }
        }
      }
    }
    if (none(hit)) continue;
    if constexpr (Any) {
      scatter(hit, base + 7, rec, vfloat<W>(-inf));
      for (uint32_t bits = movemask(hit); bits; bits &= bits - 1) sc.occluded[ids[i + uint32_t(__builtin_ctz(bits))]] = 1;
    } else {
      scatter(hit, base + 7, rec, tfar);
      scatter(hit, base + 12, rec, hu);
      scatter(hit, base + 13, rec, hv);
      scatter(hit, reinterpret_cast<int32_t*>(base) + 14, rec, hprim);
    }
  }
}

/// Traverses the subtree at ref for local ray r with the single-ray kernel (small groups).
template <bool Any, bool Stats>
RS_INLINE void lane_finish_single(const Bvh8& bvh, LaneScratch& sc, uint32_t r, NodeRef ref, TraversalStats& st) {
  LaneRay& s = sc.rays[r];
  const float* d = sc.dir.data() + 3 * r;
  const TravRay1 tr = make_trav_ray1(Ray{{s.org[0], s.org[1], s.org[2]}, s.tnear, {d[0], d[1], d[2]}, s.tfar});
  if constexpr (Any) {
    Hit unused;
    if (traverse1<true, Stats>(bvh, tr, ref, s.tfar, unused, st)) {
      sc.occluded[r] = 1;
      s.tfar = -inf;
    }
  } else {
    Hit h;
    h.u = s.u;
    h.v = s.v;
    h.prim = s.prim;
    traverse1<false, Stats>(bvh, tr, ref, s.tfar, h, st);
    s.u = h.u;
    s.v = h.v;
    s.prim = h.prim;
  }
}

}  // namespace rs::RS_ISA

namespace rs::RS_ISA {

/// Child hit bits of one ray record with org, tnear, rdir, tfar (a LaneRay) at node n, with
/// entry distances in tn; SIMD over the 8 children. The single-ray kernel's slab test in its
/// plain form: (plane - org) * rdir, near planes by octant, the 3-ulp padding of
/// box_round_down/up (conservative against the watertight triangle test, Woop et al. 4.1), and
/// max/min returning the second operand for NaN so that 0 * inf (origin on a plane, direction
/// 0 along it) ignores the axis.
template <class R>
RS_INLINE uint32_t ray_box_hits(const Bvh8Node& n, const R& s, uint32_t octant, vfloat8& tn) {
  const uint32_t nx = near_x(octant), ny = near_y(octant), nz = near_z(octant);
  const vfloat8 ox(s.org[0]), oy(s.org[1]), oz(s.org[2]), rx(s.rdir[0]), ry(s.rdir[1]), rz(s.rdir[2]);
  const vfloat8 tnx = (node_plane(n, nx) - ox) * rx;
  const vfloat8 tny = (node_plane(n, ny) - oy) * ry;
  const vfloat8 tnz = (node_plane(n, nz) - oz) * rz;
  const vfloat8 tfx = (node_plane(n, nx ^ 32u) - ox) * rx;
  const vfloat8 tfy = (node_plane(n, ny ^ 32u) - oy) * ry;
  const vfloat8 tfz = (node_plane(n, nz ^ 32u) - oz) * rz;
  tn = vmax(tnx, vmax(tny, vmax(tnz, vfloat8(s.tnear))));
  const vfloat8 tf = vmin(tfx, vmin(tfy, vmin(tfz, vfloat8(s.tfar))));
  return movemask(tn * vfloat8(box_round_down) <= tf * vfloat8(box_round_up));
}

#if defined(RS_ISA_avx512)
/// ray_box_hits of two rays (octants oa, ob) in one 16-wide op (bits 0..7: a, 8..15: b),
/// bit-identical to two ray_box_hits calls. A node's lo and hi planes of an axis are one
/// 64-byte line, so each axis is one load and two permutes.
template <class R>
RS_INLINE uint32_t ray_box_hits2(const Bvh8Node& n, const R& a, const R& b, uint32_t oa, uint32_t ob, vfloat16& tn) {
  const __m512i nx = near_index(oa & 1, ob & 1), ny = near_index(oa & 2, ob & 2), nz = near_index(oa & 4, ob & 4);
  const __m512i eight = _mm512_set1_epi32(8);
  const __m512 px = _mm512_load_ps(n.lo_x), py = _mm512_load_ps(n.lo_y), pz = _mm512_load_ps(n.lo_z);
  const vfloat16 ox = pair_lanes(a.org[0], b.org[0]), oy = pair_lanes(a.org[1], b.org[1]),
                 oz = pair_lanes(a.org[2], b.org[2]);
  const vfloat16 rx = pair_lanes(a.rdir[0], b.rdir[0]), ry = pair_lanes(a.rdir[1], b.rdir[1]),
                 rz = pair_lanes(a.rdir[2], b.rdir[2]);
  const vfloat16 tnx = (vfloat16(_mm512_permutexvar_ps(nx, px)) - ox) * rx;
  const vfloat16 tny = (vfloat16(_mm512_permutexvar_ps(ny, py)) - oy) * ry;
  const vfloat16 tnz = (vfloat16(_mm512_permutexvar_ps(nz, pz)) - oz) * rz;
  const vfloat16 tfx = (vfloat16(_mm512_permutexvar_ps(_mm512_xor_si512(nx, eight), px)) - ox) * rx;
  const vfloat16 tfy = (vfloat16(_mm512_permutexvar_ps(_mm512_xor_si512(ny, eight), py)) - oy) * ry;
  const vfloat16 tfz = (vfloat16(_mm512_permutexvar_ps(_mm512_xor_si512(nz, eight), pz)) - oz) * rz;
  tn = vmax(tnx, vmax(tny, vmax(tnz, vfloat16(pair_lanes(a.tnear, b.tnear)))));
  const vfloat16 tf = vmin(tfx, vmin(tfy, vmin(tfz, vfloat16(pair_lanes(a.tfar, b.tfar)))));
  return movemask(tn * vfloat16(box_round_down) <= tf * vfloat16(box_round_up));
}
#endif

/// Child hit bits of LaneRays with their octants: f(i, bits, tn) for rays rays[idx[i]],
/// i < count, W / 8 rays per box-test instruction.
template <int W, class F>
RS_INLINE void for_each_lane_ray_box_hits(const Bvh8Node& n, const LaneRay* rays, const uint8_t* octant, const uint32_t* idx,
                                          uint32_t count, F&& f) {
  uint32_t i = 0;
#if defined(RS_ISA_avx512)
  if constexpr (W == 16) {
    alignas(64) float tn[16];
    for (; i + 1 < count; i += 2) {
      vfloat16 t;
      const uint32_t a = idx[i], b = idx[i + 1];
      const uint32_t bits = ray_box_hits2(n, rays[a], rays[b], octant[a], octant[b], t);
      t.store(tn);
      f(i, bits & 0xFFu, tn);
      f(i + 1, bits >> 8, tn + 8);
    }
  }
#endif
  alignas(32) float tn[8];
  for (; i < count; ++i) {
    vfloat8 t;
    const uint32_t bits = ray_box_hits(n, rays[idx[i]], octant[idx[i]], t);
    t.store(tn);
    f(i, bits, tn);
  }
}

/// Bounds over a group of rays of one octant (a frustum in interval form).
struct RayBounds {
  float omin[3], omax[3], rmin[3], rmax[3];
  float tnear_min, tfar_max;
};

/// Children of n that some ray inside `b` may hit: a conservative superset of the union of the
/// rays' lane_box_child results. Float subtraction and multiplication round monotonically, so
/// the corner products of the intervals bound every ray's rounded slab distances and the same
/// padding and comparison keep the bound. An axis whose rdir interval is not finite and
/// non-zero (direction 0 along it) is left unconstrained, so no NaN or 0 * inf enters.
RS_INLINE uint32_t bounds_box_hits(const Bvh8Node& n, uint32_t octant, const RayBounds& b) {
  vfloat8 tn(b.tnear_min), tf(b.tfar_max);
  for (int a = 0; a < 3; ++a) {
    const float r0 = b.rmin[a], r1 = b.rmax[a];
    if (!(std::isfinite(r0) && std::isfinite(r1) && r0 != 0.0f && r1 != 0.0f)) continue;
    const uint32_t nb = (a == 0 ? near_x(octant) : a == 1 ? near_y(octant) : near_z(octant));
    const vfloat8 pn = node_plane(n, nb), pf = node_plane(n, nb ^ 32u);
    const vfloat8 lo(b.omin[a]), hi(b.omax[a]), vr0(r0), vr1(r1);
    const vfloat8 an = pn - hi, bn = pn - lo, af = pf - hi, bf = pf - lo;
    tn = vmax(tn, vmin(vmin(an * vr0, an * vr1), vmin(bn * vr0, bn * vr1)));
    tf = vmin(tf, vmax(vmax(af * vr0, af * vr1), vmax(bf * vr0, bf * vr1)));
  }
  return movemask(tn * vfloat8(box_round_down) <= tf * vfloat8(box_round_up));
}

}  // namespace rs::RS_ISA
