// Shared parts of the ray-stream kernels (DRST, ORST): the 64-byte per-ray record a stream
// traverses with, per-thread scratch memory, the slab test of one (W = 8) or two (W = 16)
// rays against the 8 children of a node, and the hand-over to single-ray traversal for leaves
// and small ray groups. Per-ISA TUs only (RS_INLINE / templates in rs::RS_ISA).
//
// SIMD layout: over the 8 children of a Bvh8Node, as in the single-ray kernel, so a ray's
// hit mask and entry distances come out in one register (no gathers, no transposes, and the
// per-ray ordering the algorithms need stays a lane operation). The AVX-512 build tests two
// rays per 16-wide op (DRST's "two rays per AVX op" on its BVH2). What the stream adds over
// single rays is that a node is fetched once per group of rays.
#pragma once
#include <algorithm>
#include <cmath>
#include "traverse/single_impl.h"

namespace rs::RS_ISA {

/// Streams longer than this are traced in consecutive chunks of this many rays.
constexpr size_t stream_max_chunk = 16384;

/// One ray of a stream: what the box test needs plus the direction for the single-ray kernel;
/// tfar shrinks with each hit.
struct alignas(64) StreamRay {
  float org[3];
  float tnear;
  float rdir[3];
  float tfar;
  float dir[3];
  uint32_t octant;  ///< sign bits of dir, as Bvh8Node::order
  uint32_t id;      ///< the caller's ray id
};
static_assert(sizeof(StreamRay) == 64);

RS_INLINE StreamRay make_stream_ray(const RaySoA& rs, uint32_t id) {
  StreamRay s;
  s.org[0] = rs.org_x[id];
  s.org[1] = rs.org_y[id];
  s.org[2] = rs.org_z[id];
  s.tnear = rs.tnear[id];
  s.tfar = rs.tfar[id];
  s.dir[0] = rs.dir_x[id];
  s.dir[1] = rs.dir_y[id];
  s.dir[2] = rs.dir_z[id];
  // 1/0 = +-inf on purpose, as in make_trav_ray1: see stream_box_hits.
  for (int a = 0; a < 3; ++a) s.rdir[a] = 1.0f / s.dir[a];
  s.octant = uint32_t(std::signbit(s.rdir[0])) | uint32_t(std::signbit(s.rdir[1])) << 1 |
             uint32_t(std::signbit(s.rdir[2])) << 2;
  s.id = id;
  return s;
}

RS_INLINE uint32_t near_x(uint32_t octant) { return (octant & 1) ? 32u : 0u; }
RS_INLINE uint32_t near_y(uint32_t octant) { return (octant & 2) ? 96u : 64u; }
RS_INLINE uint32_t near_z(uint32_t octant) { return (octant & 4) ? 160u : 128u; }

/// Child hit bits of ray s at node n, with entry distances in tn. The slab test of the
/// single-ray kernel in its plain form: (plane - org) * rdir, near planes by octant, the 3-ulp
/// padding of box_round_down/up (conservative against the watertight triangle test, Woop et
/// al. 4.1), and max/min returning the second operand for NaN so that 0 * inf (origin on a
/// plane, direction 0 along it) ignores the axis. Kept here rather than shared with
/// box_hits8 because a stream stores 64-byte rays, not broadcast TravRay1 registers.
RS_INLINE uint32_t stream_box_hits(const Bvh8Node& n, const StreamRay& s, vfloat8& tn) {
  const uint32_t nx = near_x(s.octant), ny = near_y(s.octant), nz = near_z(s.octant);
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
RS_INLINE __m512 pair_lanes(float a, float b) { return _mm512_mask_blend_ps(0xFF00, _mm512_set1_ps(a), _mm512_set1_ps(b)); }

/// Lane permutation picking, per half, the near (lanes 0..7 of lo|hi) or far planes of an axis.
RS_INLINE __m512i near_index(bool neg_a, bool neg_b) {
  const __m512i base = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7);
  const __mmask16 k = __mmask16((neg_a ? 0x00FFu : 0u) | (neg_b ? 0xFF00u : 0u));
  return _mm512_mask_add_epi32(base, k, base, _mm512_set1_epi32(8));
}

/// stream_box_hits of two rays at once: bits 0..7 (tn lanes 0..7) for a, bits 8..15 for b, the
/// same operations lane for lane, so bit-identical to two stream_box_hits calls. A node's
/// lo and hi planes of an axis are one 64-byte line, so each axis is one load and two permutes.
RS_INLINE uint32_t stream_box_hits2(const Bvh8Node& n, const StreamRay& a, const StreamRay& b, vfloat16& tn) {
  const __m512i nx = near_index(a.octant & 1, b.octant & 1), ny = near_index(a.octant & 2, b.octant & 2),
                nz = near_index(a.octant & 4, b.octant & 4);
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

/// Calls f(i, bits, tn) for rays rays[idx[0..count)] with their child hit bits at node n and
/// tn[0..8) their entry distances, W / 8 rays per box-test instruction.
template <int W, class Idx, class F>
RS_INLINE void for_each_box_hits(const Bvh8Node& n, const StreamRay* rays, const Idx* idx, uint32_t count, F&& f) {
  uint32_t i = 0;
#if defined(RS_ISA_avx512)
  if constexpr (W == 16) {
    alignas(64) float tn[16];
    for (; i + 1 < count; i += 2) {
      vfloat16 t;
      const uint32_t bits = stream_box_hits2(n, rays[idx[i]], rays[idx[i + 1]], t);
      t.store(tn);
      f(i, bits & 0xFFu, tn);
      f(i + 1, bits >> 8, tn + 8);
    }
  }
#endif
  alignas(32) float tn[8];
  for (; i < count; ++i) {
    vfloat8 t;
    const uint32_t bits = stream_box_hits(n, rays[idx[i]], t);
    t.store(tn);
    f(i, bits, tn);
  }
}

/// Starts loading the node or leaf blocks behind ref (up to 4 cache lines). A stream knows
/// every child it will visit when it splits a node, long before the visit; the single-ray
/// kernel's leaf and node loads are latency-bound (perf: the first load of a TriBlock4).
RS_INLINE void prefetch_ref(const Bvh8& bvh, NodeRef ref) {
  const char* p;
  if (is_inner(ref)) p = reinterpret_cast<const char*>(bvh.nodes.data() + node_index(ref));
  else if (ref != bvh8_empty) p = reinterpret_cast<const char*>(bvh.blocks.data() + leaf_first_block(ref));
  else return;
  for (int l = 0; l < 4; ++l) _mm_prefetch(p + 64 * l, _MM_HINT_T0);
}

/// Per-thread scratch of a stream kernel, grown on demand and reused across calls.
struct StreamScratch {
  aligned_vector<StreamRay> rays;
  aligned_vector<Hit> hits;
  aligned_vector<uint8_t> occluded;
};

/// Loads rays ids[first..first+count) (the ids themselves when ids is null) into scratch as
/// local rays 0..count-1, their results cleared.
template <bool Any>
RS_INLINE void load_stream(StreamScratch& sc, const RaySoA& rays, const uint32_t* ids, size_t first, size_t count) {
  if (sc.rays.size() < count) sc.rays.resize(count);
  if constexpr (Any) {
    if (sc.occluded.size() < count) sc.occluded.resize(count);
    std::fill(sc.occluded.begin(), sc.occluded.begin() + ptrdiff_t(count), uint8_t(0));
  } else {
    if (sc.hits.size() < count) sc.hits.resize(count);
    std::fill(sc.hits.begin(), sc.hits.begin() + ptrdiff_t(count), Hit{});
  }
  for (size_t i = 0; i < count; ++i) {
    const size_t j = first + i;
    sc.rays[i] = make_stream_ray(rays, ids ? ids[j] : uint32_t(j));
  }
}

/// Writes the results of the count loaded rays at their caller ids.
RS_INLINE void store_hits(const StreamScratch& sc, size_t count, const HitSoA& out) {
  for (size_t i = 0; i < count; ++i) {
    const uint32_t id = sc.rays[i].id;
    const Hit& h = sc.hits[i];
    out.t[id] = h.t;
    out.u[id] = h.u;
    out.v[id] = h.v;
    out.prim[id] = h.prim;
  }
}
RS_INLINE void store_occluded(const StreamScratch& sc, size_t count, uint8_t* out) {
  for (size_t i = 0; i < count; ++i) out[sc.rays[i].id] = sc.occluded[i];
}

/// Traces ids[0..count) chunk by chunk: loads a chunk into sc, runs trace(n) on its n local
/// rays, stores the results (hits for closest hit, occluded for Any).
template <bool Any, class Trace>
RS_INLINE void trace_chunks(StreamScratch& sc, const RaySoA& rays, const uint32_t* ids, size_t count,
                            const HitSoA* hits, uint8_t* occluded, Trace&& trace) {
  for (size_t first = 0; first < count; first += stream_max_chunk) {
    const uint32_t n = uint32_t(std::min(stream_max_chunk, count - first));
    load_stream<Any>(sc, rays, ids, first, n);
    trace(n);
    if constexpr (Any) store_occluded(sc, n, occluded);
    else store_hits(sc, n, *hits);
  }
}

/// Traverses the subtree at ref for local ray r single-ray style. An occluded ray is retired:
/// tfar = -inf, below any tnear, so no later box or triangle test accepts it.
template <bool Any, bool Stats>
RS_INLINE void finish_single(const Bvh8& bvh, StreamScratch& sc, uint32_t r, NodeRef ref, TraversalStats& st) {
  StreamRay& s = sc.rays[r];
  const TravRay1 tr = make_trav_ray1(Ray{{s.org[0], s.org[1], s.org[2]}, s.tnear, {s.dir[0], s.dir[1], s.dir[2]}, s.tfar});
  if constexpr (Any) {
    Hit unused;
    if (traverse1<true, Stats>(bvh, tr, ref, s.tfar, unused, st)) {
      sc.occluded[r] = 1;
      s.tfar = -inf;
    }
  } else {
    traverse1<false, Stats>(bvh, tr, ref, s.tfar, sc.hits[r], st);
  }
}

}  // namespace rs::RS_ISA
