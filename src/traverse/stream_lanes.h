// What the ray-stream kernels (DRST, ORST) share: the local ray records, their loading and
// storing, the box test of one ray (or two, AVX-512) against a node's 8 children, the leaf test
// of W rays per triangle ("W rays x 1 triangle"), and the single-ray fallback. The arithmetic
// per (ray, box) and per (ray, triangle) is node_test.h's and triangle_test.h's, so results are
// bit-identical to the single-ray kernel's except for the order equal-t ties are met in.
// Per-ISA TUs only (RS_INLINE / templates in rs::RS_ISA).
#pragma once
#include <algorithm>
#include <cmath>
#include "traverse/scratch_vectors.h"
#include "traverse/single_ray.h"
#include "traverse/stream_single_loop.h"
#include "traverse/stream_tuning.h"

namespace rs::RS_ISA {

/// Rays per instruction of the stream kernels' lane tests: 16 with AVX-512, else 8.
#if defined(RS_ISA_avx512)
constexpr int stream_width = 16;
#else
constexpr int stream_width = 8;
#endif

/// Streams longer than this are traced in consecutive chunks of this many rays.
constexpr size_t stream_max_chunk = 16384;

/// The box-test half of a local ray, 64 bytes so that a gather of its fields touches one cache
/// line: the slab constants (SlabRay), [tnear, tfar] and the closest hit so far.
struct alignas(64) LaneRay {
  float rdir[3], c[3], e;
  float tnear;
  float tfar;  ///< shrinks with each hit; -inf once an any-hit ray is occluded
  float u, v;  ///< barycentrics of the closest hit so far
  uint32_t prim;  ///< invalid_prim until a hit
  uint32_t id;    ///< the caller's ray id
  uint32_t pad[3];
};
static_assert(sizeof(LaneRay) == 64);
constexpr int lane_ray_stride = 16;  ///< floats per record (gather index = local ray * 16)

/// The triangle-test half: origin and direction, the watertight setup and axis code.
struct alignas(64) LaneTri {
  float org[3], dir[3];
  float sx, sy, dd;
  int32_t kcode;  ///< watertight axes kx | ky << 2 | kz << 4
  uint32_t pad[6];
};
static_assert(sizeof(LaneTri) == 64);

/// Per-thread scratch of a lane stream kernel.
struct LaneScratch {
  aligned_vector<LaneRay> rays;
  aligned_vector<LaneTri> tris;
  aligned_vector<uint8_t> octant;
  aligned_vector<uint8_t> occluded;
  aligned_vector<uint32_t> exact;  ///< rays of the chunk traced by the single-ray kernel
  uint32_t occlusions = 0;         ///< any hit: times rays were found occluded (ORST skips a check while it stays)
  /// Bytes of every buffer's capacity (the stream's per-thread memory).
  size_t bytes() const {
    return rays.capacity() * sizeof(LaneRay) + tris.capacity() * sizeof(LaneTri) + octant.capacity() +
           occluded.capacity() + exact.capacity() * sizeof(uint32_t);
  }
};

/// Writes local ray n from origin o, direction d and [tnear, tfar] (a ray of the fast slab
/// form): the scalar setup, for the rays load_lane_group leaves.
template <TriangleTest T, bool Any>
RS_INLINE void store_lane(LaneScratch& sc, uint32_t n, uint32_t id, Vec3 o, Vec3 d, float tnear, float tfar) {
  LaneRay& s = sc.rays[n];
  const SlabRay slab = slab_ray(o, d, false);
  for (int a = 0; a < 3; ++a) s.rdir[a] = slab.rdir[a], s.c[a] = slab.c[a];
  s.e = slab.e;
  s.tnear = tnear;
  s.tfar = tfar;
  s.u = s.v = 0.0f;
  s.prim = invalid_prim;
  s.id = id;
  LaneTri& t = sc.tris[n];
  for (int a = 0; a < 3; ++a) t.org[a] = o[a], t.dir[a] = d[a];
  if constexpr (T == TriangleTest::watertight) {
    const WatertightSetup w = watertight_setup(o, d);
    t.sx = w.sx, t.sy = w.sy, t.dd = w.dd;
    t.kcode = w.k[0] | w.k[1] << 2 | w.k[2] << 4;
  }
  sc.octant[n] = uint8_t(dir_octant(d));
  if constexpr (Any) sc.occluded[n] = 0;
}

/// Stores W 64-byte records from their 16 fields (f[k] holds field k of the W records).
template <int W>
RS_INLINE void store_records(float* records, vfloat<W> (&f)[16]) {
  if constexpr (W == 16) {
    transpose(f);
    for (int l = 0; l < 16; ++l) f[l].store(records + 16 * l);
  } else {
    vfloat8 lo[8], hi[8];  // fields 0..7 and 8..15
    for (int k = 0; k < 8; ++k) lo[k] = f[k], hi[k] = f[8 + k];
    transpose(lo);
    transpose(hi);
    for (int l = 0; l < 8; ++l) lo[l].store(records + 16 * l), hi[l].store(records + 16 * l + 8);
  }
}

/// Local rays n..n+W from rays ids[j..j+W) (j.. when ids is null): store_lane's setup, W rays per
/// instruction, the same operations in the same order, so the records are bit-identical.
/// Writes nothing and returns false when one of the W rays needs the exact slab form.
/// (The scalar setup, with its lookups by axis through stack arrays and four divisions per ray,
/// was 7 % of a stream render of modern-hall; with this form stream renders run 1.03-1.14x faster
/// with AVX-512, 0.99-1.06x with AVX2.)
template <TriangleTest T, bool Any>
RS_INLINE bool load_lane_group(const Bvh8& bvh, LaneScratch& sc, uint32_t n, const RaySoA& rs, const uint32_t* ids,
                               size_t j) {
  constexpr int W = stream_width;
  using F = vfloat<W>;
  using I = vint<W>;
  const I id = ids ? loadu<W>(reinterpret_cast<const int32_t*>(ids) + j) : I(int32_t(j)) + lane_index<W>();
  const auto field = [&](const float* p) { return ids ? gather(p, id) : loadu<W>(p + j); };
  const F o[3] = {field(rs.org_x), field(rs.org_y), field(rs.org_z)};
  const F d[3] = {field(rs.dir_x), field(rs.dir_y), field(rs.dir_z)};
  if (any(slab_exact_of(d, slab_reach_of(o, bvh.reach)))) return false;
  F rdir[3], c[3], e;
  slab_constants_fast(o, d, rdir, c, e);
  F sx(0.0f), sy(0.0f), dd(0.0f);
  I kcode(0);
  if constexpr (T == TriangleTest::watertight) watertight_setup_lanes(d, rdir, sx, sy, dd, kcode);
  // lanes to records: fields in the order of LaneRay and LaneTri, transposed
  const F zero(0.0f);
  F ray[16] = {rdir[0], rdir[1], rdir[2], c[0], c[1], c[2], e, field(rs.tnear), field(rs.tfar), zero, zero,
               as_float(I(int32_t(invalid_prim))), as_float(id), zero, zero, zero};
  F tri[16] = {o[0], o[1], o[2], d[0], d[1], d[2], sx, sy, dd, as_float(kcode), zero, zero, zero, zero, zero, zero};
  store_records<W>(reinterpret_cast<float*>(&sc.rays[n]), ray);
  store_records<W>(reinterpret_cast<float*>(&sc.tris[n]), tri);
  // octants: bit a of ray l is the sign of dir[a] of lane l
  const uint32_t sign[3] = {movemask(as_int(d[0]) < I(0)), movemask(as_int(d[1]) < I(0)),
                            movemask(as_int(d[2]) < I(0))};
  for (int l = 0; l < W; ++l)
    sc.octant[n + l] = uint8_t((sign[0] >> l & 1u) | (sign[1] >> l & 1u) << 1 | (sign[2] >> l & 1u) << 2);
  if constexpr (Any) std::fill_n(sc.occluded.data() + n, W, uint8_t(0));
  return true;
}

/// Loads rays ids[first..first+count) (the ids themselves when ids is null) as local rays.
/// Rays that need the exact slab form (zero or tiny direction components) are listed in
/// sc.exact instead: they are traced by the single-ray kernel, so the lane tests have one form.
/// Returns the number of local rays.
template <TriangleTest T, bool Any>
RS_INLINE uint32_t load_lanes(const Bvh8& bvh, LaneScratch& sc, const RaySoA& rs, const uint32_t* ids, size_t first,
                              size_t count) {
  if (sc.rays.size() < count) {
    sc.rays.resize(count);
    sc.tris.resize(count);
    sc.octant.resize(count + 16);   // + 16: read id_lanes at a time by pack_octant (orst_impl.h)
    sc.occluded.resize(count + 4);  // + 4: read as 32-bit words by orst_filter16
  }
  sc.exact.clear();
  uint32_t n = 0;
  const auto load_one = [&](size_t j) {
    const uint32_t id = ids ? ids[j] : uint32_t(j);
    const Vec3 o{rs.org_x[id], rs.org_y[id], rs.org_z[id]}, d{rs.dir_x[id], rs.dir_y[id], rs.dir_z[id]};
    if (RS_UNLIKELY(slab_exact(d, slab_reach(bvh, o))))
      sc.exact.push_back(id);
    else
      store_lane<T, Any>(sc, n++, id, o, d, rs.tnear[id], rs.tfar[id]);
  };
  size_t i = 0;
  for (; i + stream_width <= count; i += stream_width) {
    if (load_lane_group<T, Any>(bvh, sc, n, rs, ids, first + i))
      n += stream_width;
    else  // a group with an exact-form ray: ray by ray
      for (int l = 0; l < stream_width; ++l) load_one(first + i + l);
  }
  for (; i < count; ++i) load_one(first + i);
  return n;
}

/// Single-ray traversal from `root` of a ray given by its SoA id (the exact-form rays, and the
/// fallback of small groups); closest hit starts from (tfar, acc).
template <TriangleTest T, bool Any, bool Stats>
RS_INLINE bool trace_single(const Bvh8& bvh, const Ray& ray, NodeRef root, float& tfar, HitAcc& acc, TraversalStats& st) {
  const bool exact = slab_exact(ray.dir, slab_reach(bvh, ray.org));
  const Ray1 r = make_ray1<T>(ray, exact);
  return exact ? traverse1<T, Any, true, Stats, Prefetch::pushed_children>(bvh, r, root, tfar, acc, st)
               : traverse1<T, Any, false, Stats, Prefetch::pushed_children>(bvh, r, root, tfar, acc, st);
}

/// Traces ids[0..count) chunk by chunk of at most stream_max_chunk rays: trace(n) runs the
/// kernel on the n local rays, then the results are stored.
template <TriangleTest T, bool Any, bool Stats, class Trace>
RS_INLINE void trace_lane_chunks(const Bvh8& bvh, LaneScratch& sc, const RaySoA& rays, const uint32_t* ids,
                                 size_t count, const HitSoA* hits, uint8_t* occluded, TraversalStats& st,
                                 Trace&& trace) {
  for (size_t first = 0; first < count; first += stream_max_chunk) {
    const size_t m = std::min(stream_max_chunk, count - first);
    const uint32_t n = load_lanes<T, Any>(bvh, sc, rays, ids, first, m);
    if (n > 0) trace(n);
    for (uint32_t i = 0; i < n; ++i) {
      const LaneRay& s = sc.rays[i];
      if constexpr (Any) {
        occluded[s.id] = sc.occluded[i];
      } else {
        const bool hit = s.prim != invalid_prim;
        hits->t[s.id] = hit ? s.tfar : inf;
        hits->u[s.id] = s.u;
        hits->v[s.id] = s.v;
        hits->prim[s.id] = s.prim;
      }
    }
    for (const uint32_t id : sc.exact) {
      const Ray ray = load_soa_ray(rays, id);
      float tfar = ray.tfar;
      HitAcc acc;
      [[maybe_unused]] const TraversalStats before = st;
      const bool occ = trace_single<T, Any, Stats>(bvh, ray, make_inner_ref(0), tfar, acc, st);
      if constexpr (Stats) st.charge_ray(id, st.cost_since(before));
      if constexpr (Any) {
        occluded[id] = occ ? 1 : 0;
      } else {
        const bool hit = acc.prim != invalid_prim;
        hits->t[id] = hit ? tfar : inf;
        hits->u[id] = hit ? acc.bu / acc.bd : 0.0f;
        hits->v[id] = hit ? acc.bv / acc.bd : 0.0f;
        hits->prim[id] = acc.prim;
      }
    }
  }
}

/// Float field f of the records at gather indices rec (local ray * lane_ray_stride).
template <int W, class Rec>
RS_INLINE vfloat<W> lane_field(const Rec* recs, vint<W> rec, int f) {
  return gather(reinterpret_cast<const float*>(recs) + f, rec);
}

/// Gather indices of the rays ids[0..W) (ids must have W readable entries; lanes past the
/// group are masked by the caller).
template <int W>
RS_INLINE vint<W> lane_records(const uint32_t* ids) {
  return loadu<W>(reinterpret_cast<const int32_t*>(ids)) << 4;
}

/// A node's planes for the rays of one octant (single_ray.h's node_planes), loaded once for
/// all the rays a visit tests.
RS_INLINE NodePlanes8 node_planes(const Bvh8Node& n, uint32_t octant) {
  // near_plane_offsets written out: through its array GCC compiles the ORST loop differently,
  // and that code was not the one measured
  NodePlanes8 p;
  for (int a = 0; a < 3; ++a) {
    const uint32_t near = uint32_t(64 * a) + ((octant >> a) & 1u) * 32u;
    p.pn[a] = node_plane(n, near);
    p.pf[a] = node_plane(n, near ^ 32u);
  }
  return p;
}

/// Child hit bits of local ray s at a node's planes p (of the ray's octant), entry distances
/// in tn: the single-ray kernel's "1 ray x 8 children" test on the ray's record.
template <bool Robust>
RS_INLINE uint32_t ray_box_hits(const NodePlanes8& p, const LaneRay& s, vfloat8& tn) {
  const vfloat8 rdir[3] = {vfloat8(s.rdir[0]), vfloat8(s.rdir[1]), vfloat8(s.rdir[2])};
  const vfloat8 c[3] = {vfloat8(s.c[0]), vfloat8(s.c[1]), vfloat8(s.c[2])};
  return movemask(slab_test<false, Robust>(p.pn, p.pf, rdir, c, vfloat8(s.e), vfloat8(s.tnear), vfloat8(s.tfar), tn));
}

template <bool Robust>
RS_INLINE uint32_t ray_box_hits(const Bvh8Node& n, const LaneRay& s, uint32_t octant, vfloat8& tn) {
  return ray_box_hits<Robust>(node_planes(n, octant), s, tn);
}

#if defined(RS_ISA_avx512)
/// a in lanes 0..7, b in lanes 8..15: two rays per 16-wide box test (DRST's "two rays per AVX op").
RS_INLINE vfloat16 pair_lanes(float a, float b) { return _mm512_mask_blend_ps(0xFF00, _mm512_set1_ps(a), _mm512_set1_ps(b)); }

/// Lane permutation picking, per half, the near (lanes 0..7 of lo|hi) or far planes of an axis.
RS_INLINE __m512i near_index(bool neg_a, bool neg_b) {
  const __m512i base = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7);
  const __mmask16 k = __mmask16((neg_a ? 0x00FFu : 0u) | (neg_b ? 0xFF00u : 0u));
  return _mm512_mask_add_epi32(base, k, base, _mm512_set1_epi32(8));
}

/// A node's entry and exit planes for two rays of octants oa (lanes 0..7) and ob (8..15). A
/// node's lo and hi planes of an axis are one 64-byte line, so each axis is one load and two
/// permutes.
struct NodePlanes16 {
  vfloat16 pn[3], pf[3];
};
RS_INLINE NodePlanes16 node_planes2(const Bvh8Node& n, uint32_t oa, uint32_t ob) {
  const __m512i eight = _mm512_set1_epi32(8);
  const float* planes[3] = {n.lo_x, n.lo_y, n.lo_z};
  NodePlanes16 p;
  for (int k = 0; k < 3; ++k) {
    const __m512i ni = near_index((oa >> k) & 1u, (ob >> k) & 1u);
    const __m512 v = _mm512_load_ps(planes[k]);
    p.pn[k] = _mm512_permutexvar_ps(ni, v);
    p.pf[k] = _mm512_permutexvar_ps(_mm512_xor_si512(ni, eight), v);
  }
  return p;
}

/// ray_box_hits of two rays in one 16-wide op (bits 0..7: a, 8..15: b) at the planes of their
/// octants, bit-identical to two ray_box_hits calls.
template <bool Robust>
RS_INLINE uint32_t ray_box_hits2(const NodePlanes16& p, const LaneRay& a, const LaneRay& b, vfloat16& tn) {
  vfloat16 rdir[3], c[3];
  for (int k = 0; k < 3; ++k) {
    rdir[k] = pair_lanes(a.rdir[k], b.rdir[k]);
    c[k] = pair_lanes(a.c[k], b.c[k]);
  }
  return movemask(slab_test<false, Robust>(p.pn, p.pf, rdir, c, pair_lanes(a.e, b.e), pair_lanes(a.tnear, b.tnear),
                                           pair_lanes(a.tfar, b.tfar), tn));
}

template <bool Robust>
RS_INLINE uint32_t ray_box_hits2(const Bvh8Node& n, const LaneRay& a, const LaneRay& b, uint32_t oa, uint32_t ob,
                                 vfloat16& tn) {
  return ray_box_hits2<Robust>(node_planes2(n, oa, ob), a, b, tn);
}
#endif

/// Child hit bits of local rays with their octants: f(i, bits, tn) for rays rays[idx[i]],
/// i < count, W / 8 rays per box-test instruction.
template <int W, bool Robust, class F>
RS_INLINE void for_each_lane_ray_box_hits(const Bvh8Node& n, const LaneRay* rays, const uint8_t* octant, const uint32_t* idx,
                                          uint32_t count, F&& f) {
  uint32_t i = 0;
#if defined(RS_ISA_avx512)
  if constexpr (W == 16) {
    alignas(64) float tn[16];
    for (; i + 1 < count; i += 2) {
      vfloat16 t;
      const uint32_t a = idx[i], b = idx[i + 1];
      const uint32_t bits = ray_box_hits2<Robust>(n, rays[a], rays[b], octant[a], octant[b], t);
      t.store(tn);
      f(i, bits & 0xFFu, tn);
      f(i + 1, bits >> 8, tn + 8);
    }
  }
#endif
  alignas(32) float tn[8];
  for (; i < count; ++i) {
    vfloat8 t;
    const uint32_t bits = ray_box_hits<Robust>(n, rays[idx[i]], octant[idx[i]], t);
    t.store(tn);
    f(i, bits, tn);
  }
}

/// Tests the k rays ids[0..k) (ids padded to W readable entries) against the triangles of
/// leaf ref, W rays per triangle. Closest hit: shrinks tfar and records the hit in the rays.
/// Any hit: marks hit rays occluded and retires them (tfar = -inf, below any tnear, so no later
/// box or triangle test accepts them).
template <int W, TriangleTest T, bool Any, bool Stats>
RS_INLINE void lane_leaf(const Bvh8& bvh, NodeRef ref, LaneScratch& sc, const uint32_t* ids, uint32_t k,
                         TraversalStats& st) {
  using F = vfloat<W>;
  using M = vmask<W>;
  const uint32_t first = leaf_first_block(ref), nblocks = leaf_block_count(ref);
  const TriBlock4* blocks = bvh.blocks.data() + first;
  float* base = reinterpret_cast<float*>(sc.rays.data());
  const LaneTri* tris = sc.tris.data();
  if constexpr (Stats) {
    uint32_t valid = 0;
    for (uint32_t b = 0; b < nblocks; ++b)
      for (int j = 0; j < 4; ++j) valid += blocks[b].prim[j] != invalid_prim ? 1u : 0u;
    // (an any-hit ray retired inside the leaf counts all of its triangles)
    for (uint32_t i = 0; i < k; ++i) st.charge(sc.rays[ids[i]].id, leaf_cost(valid));
  }
  for (uint32_t i = 0; i < k; i += W) {
    const vint<W> rec = lane_records<W>(ids + i);
    const M lanes = first_lanes<W>(int(k - i));
    const F tnear = gather(base + 7, rec);
    F tfar = gather(base + 8, rec);
    F hu(0.0f), hv(0.0f);
    vint<W> hprim(0);
    if constexpr (!Any) hprim = gather(reinterpret_cast<const int32_t*>(base) + 11, rec);  // the best so far
    M hit(false);
    // Tests every triangle against the lanes `act` whose ray (o, d, dd) is in lanes;
    // pick(axes, ax, j) is component ax (in the lanes' axis order) of triangle j of a block
    // array axes[3][4]. Updates hit/tfar/hu/hv/hprim. Returns the lanes left.
    const auto test_blocks = [&](M act, const auto& ray_o, const auto& ray_d, F dd, F sx, F sy, const auto& pick) {
      for (uint32_t b = 0; b < nblocks; ++b) {
        const TriBlock4& blk = blocks[b];
        for (int j = 0; j < 4; ++j) {
          const uint32_t prim = blk.prim[j];
          if (prim == invalid_prim) continue;
          F t, bu, bv;
          M ok;
          if constexpr (T == TriangleTest::watertight) {
            const auto tri = [&](int v, int ax) { return pick(blk.p[v], ax, j); };
            const auto nrm = [&](int ax) { return pick(blk.n, ax, j); };
            WatertightEdges<F> e;
            const M cand = watertight_edges(tri, ray_o, sx, sy, e) & act;
            if (none(cand)) continue;
            F det;
            ok = watertight_hit(cand, e, tri, nrm, ray_o, ray_d, dd, tnear, tfar, t, det);
            if (none(ok)) continue;
            bu = e.v / det;
            bv = e.w / det;
          } else {
            const auto tri = [&](int v, int ax) { return F(blk.p[v][ax][j]); };
            const auto nrm = [&](int ax) { return F(blk.n[ax][j]); };
            F T_, U, V, absden;
            ok = moller_test(tri, nrm, ray_o, ray_d, tnear, tfar, T_, U, V, absden) & act;
            if (none(ok)) continue;
            t = T_ / absden;
            bu = U / absden;
            bv = V / absden;
          }
          if constexpr (!Any) {
            ok = keep_closer(ok, t, prim, tfar, hprim);
            if (none(ok)) continue;
          }
          hit |= ok;
          if constexpr (Any) {
            act = andnot(ok, act);
            if (none(act)) return act;
          } else {
            tfar = select(ok, t, tfar);
            hu = select(ok, bu, hu);
            hv = select(ok, bv, hv);
            hprim = select(ok, vint<W>(int32_t(prim)), hprim);
          }
        }
      }
      return act;
    };
    if constexpr (T == TriangleTest::watertight) {
      // The test runs in each ray's own axis order (kx, ky, kz). Lanes that share one order
      // (coherent rays) pick the triangle's components once for all; lanes of mixed orders
      // (incoherent rays: up to six) pick them per lane with two blends, the same values, so
      // the results are those of the single-ray kernel either way. (One pass per distinct
      // order instead: ORST's extension-ray time in a breakfast-room render was 0.44 s against
      // Moller's 0.31 s; with per-lane picks 0.38 s.)
      const vint<W> kcode = gather(reinterpret_cast<const int32_t*>(tris) + 9, rec);
      const F dd = lane_field<W>(tris, rec, 8), sx = lane_field<W>(tris, rec, 6), sy = lane_field<W>(tris, rec, 7);
      const int32_t code = lane(kcode, 0);
      if (none(andnot(kcode == vint<W>(code), lanes))) {
        const int kk[3] = {code & 3, (code >> 2) & 3, (code >> 4) & 3};
        const F o[3] = {lane_field<W>(tris, rec, kk[0]), lane_field<W>(tris, rec, kk[1]), lane_field<W>(tris, rec, kk[2])};
        const F d[3] = {lane_field<W>(tris, rec, 3 + kk[0]), lane_field<W>(tris, rec, 3 + kk[1]),
                        lane_field<W>(tris, rec, 3 + kk[2])};
        test_blocks(lanes, o, d, dd, sx, sy, [&](const float (*axes)[4], int ax, int j) { return F(axes[kk[ax]][j]); });
      } else {
        const vint<W> k[3] = {kcode & vint<W>(3), (kcode >> 2) & vint<W>(3), (kcode >> 4) & vint<W>(3)};
        const M is0[3] = {k[0] == vint<W>(0), k[1] == vint<W>(0), k[2] == vint<W>(0)};
        const M is1[3] = {k[0] == vint<W>(1), k[1] == vint<W>(1), k[2] == vint<W>(1)};
        const float* tf = reinterpret_cast<const float*>(tris);
        const F o[3] = {gather(tf, rec + k[0]), gather(tf, rec + k[1]), gather(tf, rec + k[2])};
        const F d[3] = {gather(tf + 3, rec + k[0]), gather(tf + 3, rec + k[1]), gather(tf + 3, rec + k[2])};
        test_blocks(lanes, o, d, dd, sx, sy, [&](const float (*axes)[4], int ax, int j) {
          return select(is0[ax], F(axes[0][j]), select(is1[ax], F(axes[1][j]), F(axes[2][j])));
        });
      }
    } else {
      const F o[3] = {lane_field<W>(tris, rec, 0), lane_field<W>(tris, rec, 1), lane_field<W>(tris, rec, 2)};
      const F d[3] = {lane_field<W>(tris, rec, 3), lane_field<W>(tris, rec, 4), lane_field<W>(tris, rec, 5)};
      test_blocks(lanes, o, d, F(0.0f), F(0.0f), F(0.0f), [](const float (*axes)[4], int ax, int j) { return F(axes[ax][j]); });
    }
    if (none(hit)) continue;
    if constexpr (Any) {
      scatter(hit, base + 8, rec, F(-inf));
      for (uint32_t bits = movemask(hit); bits; bits &= bits - 1) sc.occluded[ids[i + uint32_t(__builtin_ctz(bits))]] = 1;
      ++sc.occlusions;
    } else {
      scatter(hit, base + 8, rec, tfar);
      scatter(hit, base + 9, rec, hu);
      scatter(hit, base + 10, rec, hv);
      scatter(hit, reinterpret_cast<int32_t*>(base) + 11, rec, hprim);
    }
  }
}

/// The single-ray kernel's form of local ray (s, t), from the setup load_lanes stored: a ray
/// falls back to the single-ray kernel once per small group it belongs to, several times per
/// traversal on incoherent rays, and make_ray1 would redo four divisions and the watertight
/// axis choice each time.
template <TriangleTest T>
RS_INLINE Ray1 lane_ray1(const LaneRay& s, const LaneTri& t, uint32_t octant) {
  Ray1 r;
  for (int a = 0; a < 3; ++a) r.slab.rdir[a] = s.rdir[a], r.slab.c[a] = s.c[a];
  r.slab.e = s.e;
  r.octant = octant;
  near_plane_offsets(octant, r.near);
  r.tnear = s.tnear;
  r.org = Vec3{t.org[0], t.org[1], t.org[2]};
  r.dir = Vec3{t.dir[0], t.dir[1], t.dir[2]};
  if constexpr (T == TriangleTest::watertight) {
    for (int i = 0; i < 3; ++i) {
      const int k = (t.kcode >> (2 * i)) & 3;
      r.w.k[i] = k;
      r.w.org[i] = t.org[k];
      r.w.dir[i] = t.dir[k];
      r.koff[i] = size_t(k) * 16;
    }
    r.w.sx = t.sx, r.w.sy = t.sy, r.w.dd = t.dd;
  }
  return r;
}

/// Traverses the subtree at ref for local ray r with the single-ray kernel (small groups).
template <TriangleTest T, bool Any, bool Stats>
RS_INLINE void lane_finish_single(const Bvh8& bvh, LaneScratch& sc, uint32_t r, NodeRef ref, TraversalStats& st) {
  LaneRay& s = sc.rays[r];
  const Ray1 tr = lane_ray1<T>(s, sc.tris[r], sc.octant[r]);
  HitAcc acc;
  [[maybe_unused]] const TraversalStats before = st;
  if constexpr (Any) {
    if (traverse1<T, true, false, Stats, Prefetch::pushed_children>(bvh, tr, ref, s.tfar, acc, st)) {
      sc.occluded[r] = 1;
      ++sc.occlusions;
      s.tfar = -inf;
    }
  } else {
    acc.prim = s.prim;  // the best so far, for the tie rule (closer_hit)
    traverse1<T, false, false, Stats, Prefetch::pushed_children>(bvh, tr, ref, s.tfar, acc, st);
    if (acc.prim != s.prim) {
      s.u = acc.bu / acc.bd;
      s.v = acc.bv / acc.bd;
      s.prim = acc.prim;
    }
  }
  if constexpr (Stats) st.charge_ray(s.id, st.cost_since(before));
}

/// Starts loading the node or the first leaf block behind ref (4 cache lines). A stream knows
/// every child it will visit when it splits a node, long before the visit.
RS_INLINE void prefetch_ref(const Bvh8& bvh, NodeRef ref) {
  const char* p;
  if (is_inner(ref)) p = reinterpret_cast<const char*>(bvh.nodes.data() + node_index(ref));
  else if (ref != bvh8_empty) p = reinterpret_cast<const char*>(bvh.blocks.data() + leaf_first_block(ref));
  else return;
  for (int l = 0; l < 4; ++l) _mm_prefetch(p + 64 * l, _MM_HINT_T0);
}

}  // namespace rs::RS_ISA
