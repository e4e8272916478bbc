// Ordered ray stream traversal, ORST (Fuetterling, Lojewski, Pfreundt and Ebert,
// "Efficient Ray Tracing Kernels for Modern CPU Architectures", JCGT 2015), on the BVH8,
// closest and any hit.
//
// Rays are first grouped by direction octant; each group traverses with one node stack whose
// child order is, for closest hit, the precomputed traversal-order look-up
// Bvh8Node::order[octant], the order each ray of the group prefers, and for any hit the
// single-ray kernel's largest box first (slot order). Every ray keeps a stack of 8-bit frames,
// one per tree level, holding the children it hit at that level (ORST's per-ray bit stack with
// fixed frames, so a visit reads one byte instead of shifting). At each pop the parent's ray
// indices are filtered into the next free stretch of one index stack (OrstScratch::ids): the
// rays whose frame has the child's bit. Siblings reuse the stretch, as the stack holds them
// until the subtree before them is done, so the parent's list is never changed or copied back,
// and a frame is stored at its ray's position in that list: the filter reads frames in order
// instead of gathering them. Leaves reached by 8+ rays are tested 16 (AVX-512) or 8 rays per op
// (stream_lanes.h); groups that shrink below a few rays, and smaller leaves, are finished per
// ray by the single-ray kernel.
// Templates over the lane width, the triangle test and the compile-time tuning (OrstTuning);
// orst.cpp instantiates the production setting, traverse/research.cpp the others. Per-ISA TUs.
#pragma once
#include <bit>
#include <vector>
#include "traverse/stream_lanes.h"

namespace rs::RS_ISA {

struct OrstEntry {
  NodeRef ref;
  uint32_t slot;   ///< the child slot of ref in its parent
  uint32_t depth;  ///< the parent's level: frame that holds the hit bits for ref
  uint32_t base;   ///< the parent's active rays: OrstScratch::ids[base, base + count)
  uint32_t count;
};

struct OrstScratch : LaneScratch {
  /// Local ray indices: [0, n) grouped by octant, then the index stack of the group in flight.
  /// Every stretch has 16 readable entries after it (lane loads of a list's last W ids; those
  /// lanes are masked, and every value ever stored here is a valid local index).
  aligned_vector<uint32_t> ids;
  /// frames[d * n + i]: children hit by ray i of the list of the level-d node in flight
  aligned_vector<uint8_t> frames;
  /// The group's node stack: entries [0, top) are in use (orst_group's top); a visit writes
  /// all 8 candidates past top and advances top by the hit ones, so it is kept 8 longer.
  std::vector<OrstEntry> stack;
  /// Any hit: LaneScratch::occlusions when the list of the level-d node in flight was made. No
  /// ray of that list is occluded while the count is the same, so its pops need no check.
  std::vector<uint32_t> list_occlusions;
};

/// One per thread, shared by every tuning of this ISA.
inline OrstScratch& orst_scratch() {
  static thread_local OrstScratch sc;
  return sc;
}

/// Frames of the k rays ids[0, k) at n, one ray (or two, AVX-512) per instruction over the
/// children. Returns the children hit by any of them. The node's planes are loaded (AVX-512:
/// and permuted) once for all the rays: the frame stores are bytes, which may alias the node,
/// so the compiler would otherwise reload them after every ray.
template <bool Wide, bool Robust>
RS_INLINE uint32_t orst_test_rays(const Bvh8Node& n, uint32_t octant, const LaneRay* rays, const uint32_t* ids, uint32_t k,
                                  uint8_t* frame) {
  uint32_t any_hit = 0, i = 0;
#if defined(RS_ISA_avx512)
  if constexpr (Wide) {
    const NodePlanes16 planes = node_planes2(n, octant, octant);
    for (; i + 1 < k; i += 2) {
      vfloat16 tn;
      const uint32_t bits = ray_box_hits2<Robust>(planes, rays[ids[i]], rays[ids[i + 1]], tn);
      frame[i] = uint8_t(bits);
      frame[i + 1] = uint8_t(bits >> 8);
      any_hit |= bits;
    }
  }
#endif
  const NodePlanes8 planes = node_planes(n, octant);
  for (; i < k; ++i) {
    vfloat8 tn;
    const uint32_t bits = ray_box_hits<Robust>(planes, rays[ids[i]], tn);
    frame[i] = uint8_t(bits);
    any_hit |= bits;
  }
  return (any_hit | any_hit >> 8) & 0xFFu;
}

/// Tests the k active rays ids[0, k) against the children of n (a level-d node), records their
/// hit frames and pushes the children hit by any of them, farthest in `order` first.
template <int W, TriangleTest T, OrstTuning Tn, bool Any, bool Stats>
RS_INLINE void orst_visit(const Bvh8& bvh, const Bvh8Node& n, uint32_t d, uint32_t octant, OrstScratch& sc, uint32_t base,
                          uint32_t k, uint32_t stream_n, uint32_t& top, TraversalStats& st) {
  const uint32_t* ids = sc.ids.data() + base;
  // + 16 bytes: the filters load 16 (8) frames at a time
  if (sc.frames.size() < size_t(d + 1) * stream_n + 16) sc.frames.resize(size_t(d + 2) * stream_n + 16);
  uint8_t* frame = sc.frames.data() + size_t(d) * stream_n;
  if constexpr (Any) {
    if (sc.list_occlusions.size() <= d) sc.list_occlusions.resize(2 * (d + 1));
    sc.list_occlusions[d] = sc.occlusions;
  }
  const uint32_t any_hit = orst_test_rays<(W > 8), robust_boxes(T)>(n, octant, sc.rays.data(), ids, k, frame);
  if constexpr (Stats) {
    ++st.node_groups;
    // every child a ray hits is pushed (the entry's rays are those whose frame has its slot)
    const LaneRay* rays = sc.rays.data();
    for (uint32_t i = 0; i < k; ++i) {
      st.charge(rays[ids[i]].id, node_cost(child_slots(n)));
      st.charge(rays[ids[i]].id, push_cost(uint32_t(std::popcount(uint32_t(frame[i])))));
    }
  }
  // Pushed far to near in `order` (nibble 0 on top). Any hit: slot order, the last slot on
  // top, as the single-ray kernel (the builder sorts slots by increasing box area; a large box
  // is the likeliest occluder): 0x01234567 has nibble j = 7 - j. Every candidate is written
  // and the hit ones kept: a branch per child mispredicts.
  const uint32_t order = Any ? 0x01234567u : n.order[octant];
  if (sc.stack.size() < size_t(top) + 8) sc.stack.resize(2 * (size_t(top) + 8));
  OrstEntry* out = sc.stack.data() + top;
  uint32_t m = 0;
  for (int j = 7; j >= 0; --j) {
    const uint32_t s = (order >> (4 * j)) & 15u;
    out[m] = {n.child[s], s, d, base, k};
    m += (any_hit >> s) & 1u;
  }
  top += m;
  if constexpr (Tn.prefetch)
    for (uint32_t b = any_hit; b; b &= b - 1) prefetch_ref(bvh, n.child[std::countr_zero(b)]);
}

// Packs the lanes of v selected by m to out and returns their number; nothing is stored past
// them. AVX-512: register-form compress and a masked store (the memory form is microcoded on
// Zen 4); AVX2: the compress by a permutation table and a masked store.
#if defined(RS_ISA_avx512)
constexpr uint32_t id_lanes = 16;
RS_INLINE uint32_t store_packed(__mmask16 m, __m512i v, uint32_t* out) {
  const uint32_t n = uint32_t(__builtin_popcount(m));
  _mm512_mask_storeu_epi32(out, __mmask16((1u << n) - 1), _mm512_maskz_compress_epi32(m, v));
  return n;
}
#else
constexpr uint32_t id_lanes = 8;
/// Lanes [0, n) of 8.
RS_INLINE __m256i first_lanes8(uint32_t n) {
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(int(n)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}
RS_INLINE uint32_t store_packed(uint32_t m, __m256i v, uint32_t* out) {
  const uint32_t n = uint32_t(__builtin_popcount(m));
  _mm256_maskstore_epi32(reinterpret_cast<int*>(out), first_lanes8(n),
                         _mm256_permutevar8x32_epi32(v, compress_permutation8(m)));
  return n;
}
#endif

#if defined(RS_ISA_avx512)
/// The pop's filter of the parent's ids in[0, count) into out, 16 ids per op (orst_filter8: 8,
/// AVX2): the ids whose frame (frame[i] for in[i]) has `slot` (and, any hit with `occluded`
/// given, that are not occluded), in order. Returns their number. The occluded bytes are
/// gathered as 32-bit words (the buffer carries 4 bytes of padding); inactive lanes read
/// nothing, and nothing is stored past the result.
template <bool Any>
RS_INLINE uint32_t orst_filter16(const uint32_t* in, uint32_t count, const uint8_t* frame, const uint8_t* occluded,
                                 uint32_t slot, uint32_t* out) {
  uint32_t k = 0;
  const __m128i bit = _mm_set1_epi8(char(1u << slot));
  for (uint32_t i = 0; i < count; i += 16) {
    const __mmask16 valid = count - i >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (count - i)) - 1);
    const __m512i v = _mm512_maskz_loadu_epi32(valid, in + i);
    __mmask16 act = _mm_mask_test_epi8_mask(valid, _mm_loadu_si128(reinterpret_cast<const __m128i*>(frame + i)), bit);
    if (Any && occluded) {
      const __m512i o = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), act, v, occluded, 1);
      act = _mm512_mask_testn_epi32_mask(act, o, _mm512_set1_epi32(0xFF));
    }
    k += store_packed(act, v, out + k);
  }
  return k;
}
#endif

#if !defined(RS_ISA_avx512)
/// orst_filter16 on AVX2: 8 ids per op.
template <bool Any>
RS_INLINE uint32_t orst_filter8(const uint32_t* in, uint32_t count, const uint8_t* frame, const uint8_t* occluded,
                                uint32_t slot, uint32_t* out) {
  uint32_t k = 0;
  const __m256i bit = _mm256_set1_epi32(int(1u << slot)), zero = _mm256_setzero_si256();
  for (uint32_t i = 0; i < count; i += 8) {
    const __m256i valid = first_lanes8(count - i >= 8 ? 8u : count - i);
    const __m256i v = _mm256_maskload_epi32(reinterpret_cast<const int*>(in + i), valid);
    const __m256i f = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(frame + i)));
    __m256i act = _mm256_and_si256(valid, _mm256_cmpeq_epi32(_mm256_and_si256(f, bit), bit));
    if (Any && occluded) {
      const __m256i o = _mm256_mask_i32gather_epi32(zero, reinterpret_cast<const int*>(occluded), v, act, 1);
      act = _mm256_and_si256(act, _mm256_cmpeq_epi32(_mm256_and_si256(o, _mm256_set1_epi32(0xFF)), zero));
    }
    k += store_packed(uint32_t(_mm256_movemask_ps(_mm256_castsi256_ps(act))), v, out + k);
  }
  return k;
}
#endif

/// Traverses the octant group sc.ids[base, base + count); the index stack starts at `stack0`.
template <int W, TriangleTest T, OrstTuning Tn, bool Any, bool Stats>
void orst_group(const Bvh8& bvh, OrstScratch& sc, uint32_t base, uint32_t count, uint32_t octant, uint32_t stream_n,
                uint32_t stack0, TraversalStats& st) {
  uint32_t top = 0;
  if constexpr (Stats)  // the root entry, as the other kernels count it
    for (uint32_t i = 0; i < count; ++i) st.charge(sc.rays[sc.ids[base + i]].id, pop_cost());
  orst_visit<W, T, Tn, Any, Stats>(bvh, bvh.nodes[0], 0, octant, sc, base, count, stream_n, top, st);
  while (top > 0) {
    const OrstEntry e = sc.stack[--top];
    const uint8_t* occluded = Any && sc.occlusions != sc.list_occlusions[e.depth] ? sc.occluded.data() : nullptr;

    // the parent's rays that hit this child, into the stretch after the parent's list
    const uint32_t out = std::max(e.base + e.count, stack0);
    if (sc.ids.size() < size_t(out) + e.count + 16) sc.ids.resize(2 * (size_t(out) + e.count + 16), 0);
    const uint32_t* in = sc.ids.data() + e.base;
    uint32_t* ids = sc.ids.data() + out;
    const uint8_t* frame = sc.frames.data() + size_t(e.depth) * stream_n;
    if constexpr (Stats)  // the entry's rays, occluded ones too
      for (uint32_t i = 0; i < e.count; ++i)
        if ((frame[i] >> e.slot) & 1u) st.charge(sc.rays[in[i]].id, pop_cost());
    uint32_t k = 0;
#if defined(RS_ISA_avx512)
    if constexpr (W == 16 && Tn.vector_filter)
      k = orst_filter16<Any>(in, e.count, frame, occluded, e.slot, ids);
    else
#else
    if constexpr (Tn.vector_filter)
      k = orst_filter8<Any>(in, e.count, frame, occluded, e.slot, ids);
    else
#endif
    for (uint32_t i = 0; i < e.count; ++i) {
      const uint32_t r = in[i];
      bool active = (frame[i] >> e.slot) & 1u;
      if (Any && occluded) active = active && !occluded[r];
      ids[k] = r;
      k += active ? 1u : 0u;
    }
    if (k == 0) continue;

    if (!is_inner(e.ref)) {
      if (k >= Tn.leaf_min_rays) {
        lane_leaf<W, T, Any, Stats>(bvh, e.ref, sc, ids, k, st);
        continue;
      }
    } else if (k >= Tn.min_rays) {
      orst_visit<W, T, Tn, Any, Stats>(bvh, bvh.nodes[node_index(e.ref)], e.depth + 1, octant, sc, out, k, stream_n, top, st);
      continue;
    }
    // small groups: single-ray traversal of the subtree
    for (uint32_t i = 0; i < k; ++i) lane_finish_single<T, Any, Stats>(bvh, sc, ids[i], e.ref, st);
  }
}

/// The local indices j + l of the lanes l < min(id_lanes, n - j) with oct[j + l] == o, packed
/// to out (oct readable id_lanes past n); returns their number.
RS_INLINE uint32_t pack_octant(const uint8_t* oct, uint32_t n, uint32_t j, uint32_t o, uint32_t* out) {
#if defined(RS_ISA_avx512)
  const __mmask16 valid = n - j >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (n - j)) - 1);
  const __m128i f = _mm_loadu_si128(reinterpret_cast<const __m128i*>(oct + j));
  const __m512i idx = _mm512_add_epi32(_mm512_set1_epi32(int(j)),
                                       _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
  return store_packed(_mm_mask_cmpeq_epi8_mask(valid, f, _mm_set1_epi8(char(o))), idx, out);
#else
  const __m256i f = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(oct + j)));
  const __m256i m = _mm256_and_si256(first_lanes8(n - j), _mm256_cmpeq_epi32(f, _mm256_set1_epi32(int(o))));
  const __m256i idx = _mm256_add_epi32(_mm256_set1_epi32(int(j)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  return store_packed(uint32_t(_mm256_movemask_ps(_mm256_castsi256_ps(m))), idx, out);
#endif
}

/// Counting sort of the local indices [0, n) by octant (oct[i], readable id_lanes past n) into
/// ids, in index order inside each octant; begin[o] .. begin[o + 1] is octant o's range. The
/// counts go to four histograms in turn and each octant is collected by one vector pass of
/// compares and packed stores: a scalar scatter through a cursor per octant waits on a
/// store-to-load round trip per ray whenever consecutive rays share an octant (coherent rays:
/// all of them).
RS_INLINE void orst_group_by_octant(const uint8_t* oct, uint32_t n, uint32_t begin[9], uint32_t* ids) {
  uint32_t h[4][8] = {};
  uint32_t i = 0;
  for (; i + 4 <= n; i += 4) ++h[0][oct[i]], ++h[1][oct[i + 1]], ++h[2][oct[i + 2]], ++h[3][oct[i + 3]];
  for (; i < n; ++i) ++h[0][oct[i]];
  begin[0] = 0;
  for (int o = 0; o < 8; ++o) begin[o + 1] = begin[o] + h[0][o] + h[1][o] + h[2][o] + h[3][o];
  for (uint32_t o = 0; o < 8; ++o)
    for (uint32_t j = 0, k = 0, total = begin[o + 1] - begin[o]; k < total; j += id_lanes)
      k += pack_octant(oct, n, j, o, ids + begin[o] + k);
}

template <int W, TriangleTest T, OrstTuning Tn, bool Any, bool Stats>
void orst_chunk(const Bvh8& bvh, OrstScratch& sc, uint32_t n, TraversalStats& st) {
  // 16 readable entries past the end: lane loads of a group's last W ids (masked lanes)
  if (sc.ids.size() < n + 16) sc.ids.resize(n + 16, 0);
  uint32_t begin[9];
  orst_group_by_octant(sc.octant.data(), n, begin, sc.ids.data());
  std::fill(sc.ids.begin() + n, sc.ids.begin() + n + 16, 0u);
  for (uint32_t o = 0; o < 8; ++o) {
    const uint32_t c = begin[o + 1] - begin[o];
    if (c > 0) orst_group<W, T, Tn, Any, Stats>(bvh, sc, begin[o], c, o, n, n + 16, st);
  }
}

template <int W, TriangleTest T, OrstTuning Tn, bool Any, bool Stats>
void orst_run(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, const HitSoA* hits,
              uint8_t* occluded, TraversalStats* stats) {
  OrstScratch& sc = orst_scratch();
  TraversalStats st;
  if constexpr (Stats) st.per_ray = stats->per_ray;
  trace_lane_chunks<T, Any, Stats>(bvh, sc, rays, ids, count, hits, occluded, st,
                                   [&](uint32_t n) { orst_chunk<W, T, Tn, Any, Stats>(bvh, sc, n, st); });
  if constexpr (Stats) {
    st.rays = count;
    *stats += st;
  }
}

/// The ORST entry points of one tuning, dispatching on the BVH's triangle test and on stats.
template <int W, OrstTuning Tn>
void orst_intersect(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, const HitSoA& hits,
                    TraversalStats* stats) {
  const bool wt = bvh.triangle_test == TriangleTest::watertight;
  if (stats)
    (wt ? orst_run<W, TriangleTest::watertight, Tn, false, true> : orst_run<W, TriangleTest::moller, Tn, false, true>)(
        bvh, rays, ids, count, &hits, nullptr, stats);
  else
    (wt ? orst_run<W, TriangleTest::watertight, Tn, false, false> : orst_run<W, TriangleTest::moller, Tn, false, false>)(
        bvh, rays, ids, count, &hits, nullptr, nullptr);
}

template <int W, OrstTuning Tn>
void orst_occluded(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, uint8_t* occluded,
                   TraversalStats* stats) {
  const bool wt = bvh.triangle_test == TriangleTest::watertight;
  if (stats)
    (wt ? orst_run<W, TriangleTest::watertight, Tn, true, true> : orst_run<W, TriangleTest::moller, Tn, true, true>)(
        bvh, rays, ids, count, nullptr, occluded, stats);
  else
    (wt ? orst_run<W, TriangleTest::watertight, Tn, true, false> : orst_run<W, TriangleTest::moller, Tn, true, false>)(
        bvh, rays, ids, count, nullptr, occluded, nullptr);
}

/// Bytes of the calling thread's ORST scratch.
inline size_t orst_scratch_bytes() {
  const OrstScratch& sc = orst_scratch();
  return sc.bytes() + sc.ids.capacity() * sizeof(uint32_t) + sc.frames.capacity() +
         sc.stack.capacity() * sizeof(OrstEntry);
}

}  // namespace rs::RS_ISA
