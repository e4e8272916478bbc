// Per-ISA TU: ordered ray stream traversal, ORST (Fuetterling, Lojewski, Pfreundt and Ebert,
// "Efficient Ray Tracing Kernels for Modern CPU Architectures", JCGT 2015), on the BVH8,
// closest and any hit.
//
// Rays are first grouped by direction octant; each group traverses with one node stack whose
// child order is the precomputed traversal-order look-up Bvh8Node::order[octant], the order
// each ray of the group prefers. Every ray keeps a stack of 8-bit frames, one per tree level,
// holding the children it hit at that level (ORST's per-ray bit stack with fixed frames, so a
// visit reads one byte instead of shifting). The ray-index array is partitioned in place at
// each node visit, rays with the node's bit first: a node's active rays are always a prefix
// [0, k) of its parent's prefix, so no index lists are copied. Groups that shrink below a few
// rays, and leaves, are finished per ray by the single-ray kernel.
// GCC 12's AVX-512 intrinsics pass _mm512_undefined_ps() through, which -Wmaybe-uninitialized
// flags once inlined (GCC PR 105593); the pragma must precede <immintrin.h>.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <bit>
#include <cstdlib>
#include <vector>
#include "traverse/kernel_table.h"
#include "traverse/stream_common.h"

namespace rs::RS_ISA {

namespace {

/// Groups with fewer active rays leave the stream for single-ray traversal.
uint32_t orst_min_rays = 4;
/// Whether the children hit at a visit are prefetched.
uint32_t orst_prefetch = 1;

struct OrstEntry {
  NodeRef ref;
  uint32_t slot;   ///< the child slot of ref in its parent
  uint32_t depth;  ///< the parent's level: frame that holds the hit bits for ref
  uint32_t count;  ///< the parent's active rays, ids[0, count)
};

struct OrstScratch : StreamScratch {
  aligned_vector<uint32_t> ids;    ///< local ray indices, grouped by octant
  aligned_vector<uint8_t> frames;  ///< frames[d * n + r]: children hit by ray r at its level-d node
  std::vector<OrstEntry> stack;
};

OrstScratch& orst_scratch() {
  static thread_local OrstScratch sc;
  return sc;
}

/// Tests the k active rays ids[0, k) against the children of n (a level-d node), records their
/// hit frames and pushes the children hit by any of them, farthest in `order` first.
template <int W, bool Stats>
RS_INLINE void orst_visit(const Bvh8& bvh, const Bvh8Node& n, uint32_t d, uint32_t octant, OrstScratch& sc, const uint32_t* ids,
                          uint32_t k, uint32_t stream_n, TraversalStats& st) {
  if (sc.frames.size() < size_t(d + 1) * stream_n) sc.frames.resize(size_t(d + 2) * stream_n);
  uint8_t* frame = sc.frames.data() + size_t(d) * stream_n;
  uint32_t any_hit = 0;
  for_each_box_hits<W>(n, sc.rays.data(), ids, k, [&](uint32_t i, uint32_t bits, const float*) {
    frame[ids[i]] = uint8_t(bits);
    any_hit |= bits;
  });
  if constexpr (Stats) {
    st.node_visits += k;
    ++st.node_groups;
  }
  const uint32_t order = n.order[octant];
  for (int j = 7; j >= 0; --j) {
    const uint32_t s = (order >> (4 * j)) & 15u;
    if ((any_hit >> s) & 1u) sc.stack.push_back({n.child[s], s, d, k});
  }
  if (orst_prefetch)
    for (uint32_t b = any_hit; b; b &= b - 1) prefetch_ref(bvh, n.child[std::countr_zero(b)]);
}

template <int W, bool Any, bool Stats>
void orst_group(const Bvh8& bvh, OrstScratch& sc, uint32_t* ids, uint32_t count, uint32_t octant, uint32_t stream_n,
                TraversalStats& st) {
  sc.stack.clear();
  orst_visit<W, Stats>(bvh, bvh.nodes[0], 0, octant, sc, ids, count, stream_n, st);
  const uint8_t* occluded = sc.occluded.data();
  while (!sc.stack.empty()) {
    const OrstEntry e = sc.stack.back();
    sc.stack.pop_back();

    // partition the parent's active rays in place: rays that hit this child first
    const uint8_t* frame = sc.frames.data() + size_t(e.depth) * stream_n;
    uint32_t k = 0;
    for (uint32_t i = 0; i < e.count; ++i) {
      const uint32_t r = ids[i];
      bool active = (frame[r] >> e.slot) & 1u;
      if constexpr (Any) active = active && !occluded[r];
      ids[i] = ids[k];
      ids[k] = r;
      k += active ? 1u : 0u;
    }
    if (k == 0) continue;

    // leaves and small groups: single-ray traversal of the subtree
    if (!is_inner(e.ref) || k < orst_min_rays) {
      const uint64_t visits = st.node_visits;
      for (uint32_t i = 0; i < k; ++i) finish_single<Any, Stats>(bvh, sc, ids[i], e.ref, st);
      if constexpr (Stats) st.node_groups += st.node_visits - visits;
      continue;
    }
    orst_visit<W, Stats>(bvh, bvh.nodes[node_index(e.ref)], e.depth + 1, octant, sc, ids, k, stream_n, st);
  }
}

template <int W, bool Any, bool Stats>
void orst_chunk(const Bvh8& bvh, OrstScratch& sc, uint32_t n, TraversalStats& st) {
  // group by octant (counting sort of the local indices)
  uint32_t begin[9] = {};
  for (uint32_t i = 0; i < n; ++i) ++begin[sc.rays[i].octant + 1];
  for (int o = 0; o < 8; ++o) begin[o + 1] += begin[o];
  if (sc.ids.size() < n) sc.ids.resize(n);
  uint32_t cursor[8];
  for (int o = 0; o < 8; ++o) cursor[o] = begin[o];
  for (uint32_t i = 0; i < n; ++i) sc.ids[cursor[sc.rays[i].octant]++] = i;
  for (uint32_t o = 0; o < 8; ++o) {
    const uint32_t c = begin[o + 1] - begin[o];
    if (c > 0) orst_group<W, Any, Stats>(bvh, sc, sc.ids.data() + begin[o], c, o, n, st);
  }
}

template <int W, bool Any, bool Stats>
void orst_run(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, const HitSoA* hits,
              uint8_t* occluded, TraversalStats* stats) {
  OrstScratch& sc = orst_scratch();
  TraversalStats st;
  trace_chunks<Any>(sc, rays, ids, count, hits, occluded, [&](uint32_t n) { orst_chunk<W, Any, Stats>(bvh, sc, n, st); });
  if constexpr (Stats) {
    st.rays = count;
    *stats += st;
  }
}

template <int W>
void orst_intersect(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, const HitSoA& hits,
                    TraversalStats* stats) {
  if (stats) orst_run<W, false, true>(bvh, rays, ids, count, &hits, nullptr, stats);
  else orst_run<W, false, false>(bvh, rays, ids, count, &hits, nullptr, nullptr);
}

template <int W>
void orst_occluded(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, uint8_t* occluded,
                   TraversalStats* stats) {
  if (stats) orst_run<W, true, true>(bvh, rays, ids, count, nullptr, occluded, stats);
  else orst_run<W, true, false>(bvh, rays, ids, count, nullptr, occluded, nullptr);
}

}  // namespace

void register_orst_kernels(KernelTable& t) {
  if (const char* s = std::getenv("RS_ORST_MIN_RAYS")) orst_min_rays = uint32_t(std::atoi(s));
  if (const char* s = std::getenv("RS_ORST_PREFETCH")) orst_prefetch = uint32_t(std::atoi(s));
#if defined(RS_ISA_avx512)
  constexpr int w = 16;
#else
  constexpr int w = 8;
#endif
  t.intersect[int(Kernel::orst)] = orst_intersect<w>;
  t.occluded[int(Kernel::orst)] = orst_occluded<w>;
}

}  // namespace rs::RS_ISA
