// Single-ray BVH8 traversal, closest and any hit, for either triangle test: all 8 child boxes
// per step ("1 ray x 8 children", node_test.h), leaves two TriBlock4 at a time ("1 ray x 8
// triangles", triangle_test.h). Closest hit: one hit child is entered directly, two are
// ordered by entry distance, more are pushed far-to-near in the node's order[octant]
// permutation (tinybvh's BVH8_CPU idea) with one compress, the nearest on top; stack entries
// farther than the closest hit so far are dropped when popped. Any hit: children pushed in slot
// order, so the largest box (the builder sorts slots by area) is visited first. The child
// entered next is read from the node, never from the stack just written: the loop is latency
// bound, so the next node's address should wait on as little as possible. Per-ISA TUs only.
//
// Prefetching the pushed children (Prefetch) is off for whole rays: it cost the single-ray
// kernel 1-12 % on every ray kind and scene measured (bench/traverse/RESULTS-traverse.md,
// Traversal IX). The stream and packet kernels keep it where they finish a subtree for a few
// rays (without it stream-mode renders measured 1-3 % slower on breakfast-room).
#pragma once
#include "bvh/bvh8.h"
#include "core/error.h"
#include "simd/vtypes.h"
#include "traverse/node_test.h"
#include "traverse/ray_cost.h"
#include "traverse/traverse.h"
#include "traverse/triangle_test.h"

namespace rs::RS_ISA {

/// Traversal stack entries (node, entry distance); 7 pushes per level, so 64 levels deep.
constexpr int single_stack_size = 7 * 64;

/// A ray prepared for single-ray traversal: slab constants (broadcast over a node's 8 children
/// in node_hits), byte offsets of the near planes inside Bvh8Node (far planes at ^ 32), and the
/// triangle test's per-ray setup. Scalars, so that the setup stays short and the compiler keeps
/// the broadcasts of the node loop in registers.
struct Ray1 {
  SlabRay slab;
  uint32_t near[3];
  uint32_t octant;
  float tnear;
  Vec3 org, dir;
  WatertightSetup w;  ///< watertight test only
  size_t koff[3];     ///< watertight: byte offset of axis k[i] in a TriBlock4 component row
};

/// Byte offsets of the near planes of axes 0..2 inside Bvh8Node for a ray of this octant.
RS_INLINE void near_plane_offsets(uint32_t octant, uint32_t (&near)[3]) {
  for (int a = 0; a < 3; ++a) near[a] = uint32_t(64 * a) + ((octant >> a) & 1u) * 32u;
}

template <TriangleTest T>
RS_INLINE Ray1 make_ray1(const Ray& ray, bool exact) {
  Ray1 r;
  r.slab = slab_ray(ray.org, ray.dir, exact);
  r.octant = dir_octant(ray.dir);
  near_plane_offsets(r.octant, r.near);
  r.tnear = ray.tnear;
  r.org = ray.org;
  r.dir = ray.dir;
  if constexpr (T == TriangleTest::watertight) {
    r.w = watertight_setup(ray.org, ray.dir);
    for (int i = 0; i < 3; ++i) r.koff[i] = size_t(r.w.k[i]) * 16;
  }
  return r;
}

RS_INLINE vfloat8 node_plane(const Bvh8Node& n, uint32_t byte_offset) {
  return vfloat8::load(reinterpret_cast<const float*>(reinterpret_cast<const char*>(&n) + byte_offset));
}

/// A node's entry (pn) and exit (pf) planes per axis, for rays with these near-plane offsets.
struct NodePlanes8 {
  vfloat8 pn[3], pf[3];
};
RS_INLINE NodePlanes8 node_planes(const Bvh8Node& n, const uint32_t (&near)[3]) {
  return {{node_plane(n, near[0]), node_plane(n, near[1]), node_plane(n, near[2])},
          {node_plane(n, near[0] ^ 32u), node_plane(n, near[1] ^ 32u), node_plane(n, near[2] ^ 32u)}};
}

/// Bits of the children of n whose padded slab interval meets [tnear, tfar]; tn gets their
/// entry distances.
template <bool Exact, bool Robust>
RS_INLINE uint32_t node_hits(const Bvh8Node& n, const Ray1& r, float tfar, vfloat8& tn) {
  const NodePlanes8 p = node_planes(n, r.near);
  const SlabRay& s = r.slab;
  const vfloat8 rdir[3] = {vfloat8(s.rdir[0]), vfloat8(s.rdir[1]), vfloat8(s.rdir[2])};
  const vfloat8 c[3] = {vfloat8(s.c[0]), vfloat8(s.c[1]), vfloat8(s.c[2])};
  return movemask(slab_test<Exact, Robust>(p.pn, p.pf, rdir, c, vfloat8(s.e), vfloat8(r.tnear), vfloat8(tfar), tn));
}

/// Lane i of the result = child slot of nibble 7 - i of `order`: far-to-near.
RS_INLINE vint8 far_to_near(uint32_t order) {
  return _mm256_and_si256(_mm256_srlv_epi32(_mm256_set1_epi32(int(order)), _mm256_setr_epi32(28, 24, 20, 16, 12, 8, 4, 0)),
                          _mm256_set1_epi32(7));
}

/// The hit bits in permuted order: bit i = bit perm[i] of bits.
RS_INLINE uint32_t permuted_hits(vint8 perm, uint32_t bits) {
  const vint8 lane_bit = _mm256_sllv_epi32(_mm256_set1_epi32(1), perm);
  return movemask(vmask8(_mm256_cmpeq_epi32(_mm256_and_si256(lane_bit, _mm256_set1_epi32(int(bits))), lane_bit)));
}

/// Packs the lanes of v set in m, keeping their order.
RS_INLINE vint8 compress_lanes(vint8 v, uint32_t m) {
#if defined(RS_ISA_avx512)
  // register-form compress: the memory form is microcoded and slow on Zen 4
  return _mm256_maskz_compress_epi32(__mmask8(m), v);
#else
  return _mm256_permutevar8x32_epi32(v, compress_permutation8(m));
#endif
}

/// 4 floats of each block in the two halves; for a lone block (Pair = false) one broadcast.
template <bool Pair>
RS_INLINE vfloat8 load_pair(const float* lo, const float* hi) {
  if constexpr (Pair) return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(lo)), _mm_load_ps(hi), 1);
  else return _mm256_broadcast_ps(reinterpret_cast<const __m128*>(lo));
}

/// Hits of one ray against the 4 + 4 triangles of blocks b0, b1 (b1 aliases b0 when Pair is
/// false: then only lanes 0..3 count): bits, t, and the barycentric numerators bu, bv over bd.
struct Tri8Hits {
  uint32_t bits;
  vfloat8 t, bu, bv, bd;
  vint8 prim;
};

template <TriangleTest T, bool Pair>
RS_INLINE Tri8Hits test_tri8(const TriBlock4& b0, const TriBlock4& b1, const Ray1& r, float tnear, float tfar) {
  Tri8Hits h;
  const auto ld = [](const float* q0, const float* q1) { return load_pair<Pair>(q0, q1); };
  // a lone block fills lanes 4..7 with copies of lanes 0..3, dropped from the result bits
  constexpr uint32_t lanes = Pair ? 0xFFu : 0x0Fu;
  const vint8 prim = _mm256_castps_si256(ld(reinterpret_cast<const float*>(b0.prim), reinterpret_cast<const float*>(b1.prim)));
  const vmask8 valid = prim != vint8(int32_t(invalid_prim));
  h.prim = prim;
  if constexpr (T == TriangleTest::watertight) {
    const WatertightSetup& w = r.w;
    // base + index loads: the pointers are opaque so that the compiler cannot hoist the 24
    // address sums out of the leaf loop (and spill them)
    const char* p0 = reinterpret_cast<const char*>(&b0);
    const char* p1 = reinterpret_cast<const char*>(&b1);
    RS_OPAQUE(p0);
    RS_OPAQUE(p1);
    const auto at = [&](const char* p, size_t row, int i) { return reinterpret_cast<const float*>(p + row + r.koff[i]); };
    const auto tri = [&](int k, int i) { return ld(at(p0, 48 * size_t(k), i), at(p1, 48 * size_t(k), i)); };
    const auto nrm = [&](int i) { return ld(at(p0, offsetof(TriBlock4, n), i), at(p1, offsetof(TriBlock4, n), i)); };
    const vfloat8 o[3] = {vfloat8(w.org[0]), vfloat8(w.org[1]), vfloat8(w.org[2])};
    WatertightEdges<vfloat8> e;
    const vmask8 cand = watertight_edges(tri, o, vfloat8(w.sx), vfloat8(w.sy), e) & valid;
    if (none(cand)) {
      h.bits = 0;
      return h;
    }
    const vfloat8 d[3] = {vfloat8(w.dir[0]), vfloat8(w.dir[1]), vfloat8(w.dir[2])};
    h.bits = movemask(watertight_hit(cand, e, tri, nrm, o, d, vfloat8(w.dd), vfloat8(tnear), vfloat8(tfar), h.t, h.bd)) & lanes;
    h.bu = e.v;
    h.bv = e.w;
  } else {
    const auto tri = [&](int k, int a) { return ld(b0.p[k][a], b1.p[k][a]); };
    const auto nrm = [&](int a) { return ld(b0.n[a], b1.n[a]); };
    const vfloat8 o[3] = {vfloat8(r.org.x), vfloat8(r.org.y), vfloat8(r.org.z)};
    const vfloat8 d[3] = {vfloat8(r.dir.x), vfloat8(r.dir.y), vfloat8(r.dir.z)};
    vfloat8 T_(0.0f), U, V;
    h.bits = movemask(moller_test(tri, nrm, o, d, vfloat8(tnear), vfloat8(tfar), T_, U, V, h.bd) & valid) & lanes;
    if (h.bits) h.t = T_ / h.bd;
    h.bu = U;
    h.bv = V;
  }
  return h;
}

/// Prefetches the node or the first two leaf blocks' test data behind child reference r: the
/// children pushed now are mostly visited later, so their loads overlap with the work on the
/// nearest child's subtree.
RS_INLINE void prefetch_child(const Bvh8Node* nodes, const TriBlock4* blocks, NodeRef r) {
  if (is_inner(r)) {
    const char* p = reinterpret_cast<const char*>(nodes + node_index(r));
    for (int l = 0; l < 4; ++l) _mm_prefetch(p + 64 * l, _MM_HINT_T0);
  } else if (r != bvh8_empty) {
    // the first 160 bytes (vertices or edges, prim ids) of each block: up to 4 cache lines
    const TriBlock4* b = blocks + leaf_first_block(r);
    const uint32_t nb = leaf_block_count(r) > 1 ? 2 : 1;
    for (uint32_t k = 0; k < nb; ++k) {
      const char* p = reinterpret_cast<const char*>(b + k);
      for (int l = 0; l < 160; l += 64) _mm_prefetch(p + l, _MM_HINT_T0);
      _mm_prefetch(p + 159, _MM_HINT_T0);
    }
  }
}

/// The closest hit found so far (barycentric numerators over a common denominator, divided
/// once at the end).
struct HitAcc {
  float bu = 0.0f, bv = 0.0f, bd = 1.0f;
  uint32_t prim = invalid_prim;
};

/// Whether traverse1 prefetches each hit child's node (or first leaf blocks) when it pushes it.
enum class Prefetch { none, pushed_children };

/// Traverses the subtree at `root` for one ray. Closest hit (Any = false): shrinks tfar and
/// fills acc; returns false. Any hit: returns true at the first hit in [tnear, tfar].
template <TriangleTest T, bool Any, bool Exact, bool Stats, Prefetch Pf = Prefetch::none>
RS_INLINE bool traverse1(const Bvh8& bvh, const Ray1& r, NodeRef root, float& tfar, HitAcc& acc, TraversalStats& st) {
  alignas(32) NodeRef stack_ref[single_stack_size + 8];
  alignas(32) float stack_dist[single_stack_size + 8];
  const Bvh8Node* nodes = bvh.nodes.data();
  const TriBlock4* blocks = bvh.blocks.data();
  const float tnear = r.tnear;
  stack_ref[0] = root;
  stack_dist[0] = tnear;
  int sp = 1;
  while (sp > 0) {
    // pop; entries farther than the closest hit so far are culled
    --sp;
    if constexpr (Stats) ++st.stack_pops;
    NodeRef ref = stack_ref[sp];
    if constexpr (!Any)
      if (stack_dist[sp] > tfar) continue;  // any hit: tfar never shrinks, nothing to cull

    // descend inner nodes, nearest child first
    while (is_inner(ref)) {
      const Bvh8Node& n = nodes[node_index(ref)];
      if constexpr (Stats) ++st.node_visits, ++st.node_groups, st.box_tests += child_slots(n);
      vfloat8 tn;
      const uint32_t bits = node_hits<Exact, robust_boxes(T)>(n, r, tfar, tn);
      if (bits == 0) goto next;
      if ((bits & (bits - 1)) == 0) {
        ref = n.child[__builtin_ctz(bits)];
        continue;
      }
      if constexpr (Pf == Prefetch::pushed_children)
        for (uint32_t m = bits; m; m &= m - 1) prefetch_child(nodes, blocks, n.child[__builtin_ctz(m)]);
      RS_CHECK(sp + 8 <= single_stack_size, "BVH8 deeper than the traversal stack");
      if constexpr (Any) {
        // the last slot (largest box, the likeliest occluder) on top. Near-to-far order was
        // 1.6-3x slower on rays from surfaces inside rooms: the near boxes hold the clutter
        // around the origin, the far ones the walls.
        const vint8 packed = compress_lanes(vint8::load(reinterpret_cast<const int32_t*>(n.child)), bits);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(stack_ref + sp), packed);
        sp += __builtin_popcount(bits) - 1;
        if constexpr (Stats) st.stack_pushes += uint32_t(__builtin_popcount(bits) - 1);
        // the top, the last hit slot, from the node: reloading it from the store just made
        // waited on the compress (+4-9 % any hit, Traversal X)
        ref = n.child[31 - __builtin_clz(bits)];
        continue;
      } else {
        if (__builtin_popcount(bits) == 2) {
          // two children: compare their distances, push the far one (cheaper than the compress)
          const int c0 = __builtin_ctz(bits), c1 = __builtin_ctz(bits & (bits - 1));
          alignas(32) float d[8];
          tn.store(d);
          const bool swap = d[c1] < d[c0];
          const int near = swap ? c1 : c0, far = swap ? c0 : c1;
          stack_ref[sp] = n.child[far];
          stack_dist[sp] = d[far];
          ++sp;
          if constexpr (Stats) ++st.stack_pushes;
          ref = n.child[near];
          continue;
        }
        const uint32_t order = n.order[r.octant];
        const vint8 perm = far_to_near(order);
        const uint32_t hp = permuted_hits(perm, bits);
        const vint8 slots = compress_lanes(perm, hp);
        const vint8 kids = _mm256_permutevar8x32_epi32(vint8::load(reinterpret_cast<const int32_t*>(n.child)), slots);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(stack_ref + sp), kids);
        _mm256_storeu_ps(stack_dist + sp, _mm256_permutevar8x32_ps(tn, slots));
        sp += __builtin_popcount(bits) - 1;
        if constexpr (Stats) st.stack_pushes += uint32_t(__builtin_popcount(bits) - 1);
        // The nearest (the packed list's top) from the node, not reloaded from the stack; and by
        // a branch on whether the order's first child is hit (mostly so with 3+ hits): predicted,
        // it lets the next node's loads start before the box test and the compress resolve
        // (+2-5 % closest hit, bench/traverse/RESULTS-traverse.md Traversal X). Lane l of perm
        // is nibble 7 - l.
        const uint32_t s0 = order & 7u;
        if (__builtin_expect((bits >> s0) & 1u, 1)) ref = n.child[s0];
        else ref = n.child[(order >> (4 * (__builtin_clz(hp) - 24))) & 7u];
      }
    }
    if (ref == bvh8_empty) continue;

    // the leaf, two blocks at a time
    {
      if constexpr (Stats) ++st.leaf_visits;
      const uint32_t first = leaf_first_block(ref), count = leaf_block_count(ref);
      for (uint32_t b = 0; b < count; b += 2) {
        const bool pair = b + 1 < count;
        const TriBlock4& b0 = blocks[first + b];
        const TriBlock4& b1 = pair ? blocks[first + b + 1] : b0;
        if constexpr (Stats)
          for (int j = 0; j < 4; ++j) st.tri_tests += (b0.prim[j] != invalid_prim) + (pair && b1.prim[j] != invalid_prim);
        const Tri8Hits h = pair ? test_tri8<T, true>(b0, b1, r, tnear, tfar) : test_tri8<T, false>(b0, b1, r, tnear, tfar);
        if (h.bits == 0) continue;
        if constexpr (Any) return true;
        const vfloat8 tm = select(vmask8::from_bits(h.bits), h.t, vfloat8(inf));
        const float tmin = reduce_min(tm);
        const uint32_t nearest = movemask(tm == vfloat8(tmin));
        int lane = __builtin_ctz(nearest);
        // (t > tfar can pass the Moller test by rounding of T / det; closer_hit rejects it)
        if (RS_UNLIKELY((nearest & (nearest - 1)) || tmin >= tfar)) {
          // ties (closer_hit): the smallest index among the nearest, which must also beat the best so far
          alignas(32) int32_t pr[8];
          h.prim.store(pr);
          for (uint32_t m = nearest & (nearest - 1); m; m &= m - 1)
            if (uint32_t(pr[__builtin_ctz(m)]) < uint32_t(pr[lane])) lane = __builtin_ctz(m);
          if (!closer_hit(tmin, uint32_t(pr[lane]), tfar, acc.prim)) continue;
        }
        alignas(32) float f[3][8];
        h.bu.store(f[0]);
        h.bv.store(f[1]);
        h.bd.store(f[2]);
        tfar = tmin;
        acc.bu = f[0][lane];
        acc.bv = f[1][lane];
        acc.bd = f[2][lane];
        acc.prim = (lane < 4 ? b0 : b1).prim[lane & 3];
      }
    }
  next:;
  }
  return false;
}

/// intersect1 / occluded1 of one ray: the slab form picked for its direction, then traverse1.
template <TriangleTest T, bool Stats>
RS_INLINE void intersect1_with(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalStats& st) {
  hit = Hit{};
  const bool exact = slab_exact(ray.dir, slab_reach(bvh, ray.org));
  const Ray1 r = make_ray1<T>(ray, exact);
  float tfar = ray.tfar;
  HitAcc acc;
  if (RS_UNLIKELY(exact)) traverse1<T, false, true, Stats>(bvh, r, make_inner_ref(0), tfar, acc, st);
  else traverse1<T, false, false, Stats>(bvh, r, make_inner_ref(0), tfar, acc, st);
  if (acc.prim != invalid_prim) hit = Hit{tfar, acc.bu / acc.bd, acc.bv / acc.bd, acc.prim};
  if constexpr (Stats) ++st.rays;
}

template <TriangleTest T, bool Stats>
RS_INLINE bool occluded1_with(const Bvh8& bvh, const Ray& ray, TraversalStats& st) {
  const bool exact = slab_exact(ray.dir, slab_reach(bvh, ray.org));
  const Ray1 r = make_ray1<T>(ray, exact);
  float tfar = ray.tfar;
  HitAcc acc;
  if constexpr (Stats) ++st.rays;
  if (RS_UNLIKELY(exact)) return traverse1<T, true, true, Stats>(bvh, r, make_inner_ref(0), tfar, acc, st);
  return traverse1<T, true, false, Stats>(bvh, r, make_inner_ref(0), tfar, acc, st);
}

}  // namespace rs::RS_ISA
