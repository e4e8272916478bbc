// Shared parts of the ray-stream kernels (DRST, ORST; their ray records and box and leaf
// tests are in stream_lanes.h): the chunk size, the near-plane offsets of a direction octant,
// the two-rays-per-op lane helpers of the AVX-512 box test, and the prefetch of a child.
// Per-ISA TUs only (RS_INLINE / templates in rs::RS_ISA).
#pragma once
#include "traverse/single_impl.h"

namespace rs::RS_ISA {

/// Streams longer than this are traced in consecutive chunks of this many rays.
constexpr size_t stream_max_chunk = 16384;

/// Byte offsets in a Bvh8Node of the near planes of each axis for direction octant `octant`
/// (sign bits of dir, as Bvh8Node::order); the far planes are at offset ^ 32.
RS_INLINE uint32_t near_x(uint32_t octant) { return (octant & 1) ? 32u : 0u; }
RS_INLINE uint32_t near_y(uint32_t octant) { return (octant & 2) ? 96u : 64u; }
RS_INLINE uint32_t near_z(uint32_t octant) { return (octant & 4) ? 160u : 128u; }

#if defined(RS_ISA_avx512)
/// a in lanes 0..7, b in lanes 8..15: two rays per 16-wide box test (DRST's "two rays per AVX op").
RS_INLINE __m512 pair_lanes(float a, float b) { return _mm512_mask_blend_ps(0xFF00, _mm512_set1_ps(a), _mm512_set1_ps(b)); }

/// Lane permutation picking, per half, the near (lanes 0..7 of lo|hi) or far planes of an axis.
RS_INLINE __m512i near_index(bool neg_a, bool neg_b) {
  const __m512i base = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7);
  const __mmask16 k = __mmask16((neg_a ? 0x00FFu : 0u) | (neg_b ? 0xFF00u : 0u));
  return _mm512_mask_add_epi32(base, k, base, _mm512_set1_epi32(8));
}
#endif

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

}  // namespace rs::RS_ISA
