// Dynamic ray stream traversal, DRST (Barringer and Akenine-Möller, "Dynamic Ray
// Stream Traversal", SIGGRAPH 2014), on the BVH8, closest and any hit.
//
// A range of (ray, entry distance) items visits a node together. Every ray of the range is
// tested against the 8 children and its hit children sorted near to far by its own entry
// distances; then the items are copied into buckets keyed by (rank, child): all rays' nearest
// child first, then their second nearest, and so on. Visiting the buckets in that order keeps
// each ray's own near-to-far order, which is DRST's BVH2 3-bucket scheme generalised to 8
// children (its buckets L-first / R / R-first are ranks 0 and 1 with one merged bucket).
// Children are walked in a snake over ranks (0..7, then 7..0, ...) so same-child buckets meet
// and merge into one range. Items farther than their ray's current hit are dropped on pop;
// leaves reached by 8+ rays are tested W rays per op (stream_lanes.h); small ranges and
// smaller leaves are finished per ray by the single-ray kernel.
// Templates over the lane width, the triangle test and the compile-time tuning (DrstTuning);
// drst.cpp instantiates the production setting, traverse/research.cpp the others. Per-ISA TUs.
#pragma once
#include <bit>
#include <vector>
#include "traverse/stream_lanes.h"

namespace rs::RS_ISA {

struct DrstItem {
  uint32_t ray;  ///< local ray index
  float dist;    ///< the ray's entry distance into the range's node
};

struct DrstRange {
  NodeRef ref;
  uint32_t begin, count;  ///< items[begin, begin + count)
};

struct DrstScratch : LaneScratch {
  aligned_vector<DrstItem> items;  ///< a stack of ranges; the last-visited bucket lowest
  std::vector<DrstRange> stack;
  // Per live ray of the node being split:
  aligned_vector<uint32_t> live;   ///< local ray index (+16 readable padding for lane_leaf)
  aligned_vector<uint32_t> order;  ///< hit slots nearest first, 4 bits each
  aligned_vector<float> dist;      ///< 8 per ray: entry distances in that order
  aligned_vector<uint8_t> count;   ///< number of hit slots
};

/// One per thread, shared by every tuning of this ISA.
inline DrstScratch& drst_scratch() {
  static thread_local DrstScratch sc;
  return sc;
}

/// Position of bucket (rank, slot) in the visit sequence: ranks in turn, slots in a snake.
RS_INLINE uint32_t visit_index(uint32_t rank, uint32_t slot) { return rank * 8 + ((rank & 1) ? 7 - slot : slot); }
RS_INLINE uint32_t visit_slot(uint32_t v) { return ((v >> 3) & 1) ? 7 - (v & 7) : (v & 7); }

/// Splits the live rays sc.live[0..k) at node n into child buckets above items[top] and
/// pushes them, first visit on top. Any hit keeps no per-ray order: one bucket per child.
template <int W, TriangleTest T, DrstTuning Tn, bool Any, bool Stats>
RS_INLINE void drst_split(const Bvh8& bvh, const Bvh8Node& n, DrstScratch& sc, uint32_t k, uint32_t top, TraversalStats& st) {
  uint32_t hist[64] = {};
  uint32_t m = 0;  // rays with at least one hit child
  const LaneRay* rays = sc.rays.data();
  const uint8_t* octant = sc.octant.data();
  uint32_t* live = sc.live.data();
  uint32_t* order = sc.order.data();
  float* dist = sc.dist.data();
  uint8_t* count = sc.count.data();
  // Any hit visits the children largest box first, as the single-ray kernel (the builder sorts
  // slots by increasing box area): pos[slot] is the bucket, slot_at[bucket] the child.
  uint32_t pos[8], slot_at[64];
  if constexpr (Any) {
    for (uint32_t j = 0; j < 8; ++j) {
      slot_at[j] = 7 - j;
      pos[slot_at[j]] = j;
    }
  } else {
    for (uint32_t v = 0; v < 64; ++v) slot_at[v] = visit_slot(v);
  }

  if constexpr (Stats)
    for (uint32_t i = 0; i < k; ++i) st.charge(rays[live[i]].id, node_cost(child_slots(n)));
  // test and order: sort keys are the entry distance's bits (t >= 0) with the slot in the
  // low 3 bits, so ties and near-ties (3 mantissa bits) fall back to slot order.
  for_each_lane_ray_box_hits<W, robust_boxes(T)>(n, rays, octant, live, k, [&](uint32_t i, uint32_t bits, const float* tn) {
    if (bits == 0) return;
    const uint32_t c = uint32_t(std::popcount(bits));
    uint32_t ord = 0;
    float* d = dist + m * 8;
    if (Any || c == 1) {
      // one hit, or any hit (DRST's unordered occlusion variant): rank 0 for every child
      uint32_t r = 0;
      for (uint32_t b = bits; b; b &= b - 1, ++r) {
        const uint32_t s = uint32_t(std::countr_zero(b));
        ord |= s << (4 * r);
        d[r] = tn[s];
        ++hist[Any ? pos[s] : visit_index(0, s)];
      }
    } else {
      uint32_t key[8];
      uint32_t j = 0;
      for (uint32_t b = bits; b; b &= b - 1) {
        const uint32_t s = uint32_t(std::countr_zero(b));
        const uint32_t kv = (std::bit_cast<uint32_t>(tn[s]) & ~7u) | s;
        uint32_t p = j++;
        for (; p > 0 && key[p - 1] > kv; --p) key[p] = key[p - 1];
        key[p] = kv;
      }
      for (uint32_t r = 0; r < c; ++r) {
        const uint32_t s = key[r] & 7u;
        ord |= s << (4 * r);
        d[r] = tn[s];
        ++hist[visit_index(r, s)];
      }
    }
    live[m] = live[i];  // i >= m: compacting in place is safe
    order[m] = ord;
    count[m] = uint8_t(c);
    ++m;
  });
  if constexpr (Stats) ++st.node_groups;
  if (m == 0) return;

  // allocate buckets in reverse visit order above top
  uint32_t total = 0;
  for (uint32_t v = 0; v < 64; ++v) total += hist[v];
  if (sc.items.size() < size_t(top) + total) sc.items.resize((size_t(top) + total) * 2);
  uint32_t cursor[64];
  DrstRange groups[64];
  uint32_t ng = 0, end = top + total;
  for (uint32_t v = 0; v < 64; ++v) {
    if (hist[v] == 0) continue;
    end -= hist[v];
    cursor[v] = end;
    const NodeRef child = n.child[slot_at[v]];
    if (ng > 0 && groups[ng - 1].ref == child) {
      groups[ng - 1].begin = end;  // same child as the previous bucket: one range
      groups[ng - 1].count += hist[v];
    } else {
      groups[ng++] = DrstRange{child, end, hist[v]};
    }
  }

  // distribute items
  DrstItem* items = sc.items.data();
  for (uint32_t i = 0; i < m; ++i) {
    const uint32_t ord = order[i], ray = live[i];
    const float* d = dist + i * 8;
    for (uint32_t r = 0; r < count[i]; ++r) {
      const uint32_t s = (ord >> (4 * r)) & 15u;
      items[cursor[Any ? pos[s] : visit_index(r, s)]++] = {ray, d[r]};
    }
    if constexpr (Stats) st.charge(rays[ray].id, push_cost(count[i]));
  }
  for (uint32_t g = ng; g-- > 0;) sc.stack.push_back(groups[g]);
  for (uint32_t g = 0; g < ng && g < Tn.prefetch; ++g) prefetch_ref(bvh, groups[g].ref);
}

template <int W, TriangleTest T, DrstTuning Tn, bool Any, bool Stats>
void drst_chunk(const Bvh8& bvh, DrstScratch& sc, uint32_t n, TraversalStats& st) {
  if (sc.items.size() < size_t(n) * 8) sc.items.resize(size_t(n) * 8);
  if (sc.live.size() < n + 16) {
    sc.live.resize(n + 16);
    sc.order.resize(n);
    sc.dist.resize(size_t(n) * 8);
    sc.count.resize(n);
  }
  for (uint32_t i = 0; i < n; ++i) sc.items[i] = {i, sc.rays[i].tnear};
  sc.stack.clear();
  sc.stack.push_back({make_inner_ref(0), 0, n});
  LaneRay* rays = sc.rays.data();

  while (!sc.stack.empty()) {
    // pop: everything above the range is consumed; drop rays with a nearer hit already
    const DrstRange e = sc.stack.back();
    sc.stack.pop_back();
    const DrstItem* items = sc.items.data();
    if constexpr (Stats)  // every item of the range is popped, culled ones too
      for (uint32_t i = e.begin; i < e.begin + e.count; ++i) st.charge(rays[items[i].ray].id, pop_cost());
    uint32_t k = 0;
    for (uint32_t i = e.begin; i < e.begin + e.count; ++i) {
      const DrstItem it = items[i];
      sc.live[k] = it.ray;
      k += it.dist <= rays[it.ray].tfar ? 1u : 0u;
    }
    if (k == 0) continue;

    // leaves of enough rays: W rays per op
    if (!is_inner(e.ref) && k >= Tn.leaf_min_rays) {
      lane_leaf<W, T, Any, Stats>(bvh, e.ref, sc, sc.live.data(), k, st);
      continue;
    }
    // other leaves and small ranges: single-ray traversal of the subtree
    if (!is_inner(e.ref) || k < Tn.min_rays) {
      for (uint32_t i = 0; i < k; ++i) lane_finish_single<T, Any, Stats>(bvh, sc, sc.live[i], e.ref, st);
      continue;
    }
    drst_split<W, T, Tn, Any, Stats>(bvh, bvh.nodes[node_index(e.ref)], sc, k, e.begin + e.count, st);
  }
}

template <int W, TriangleTest T, DrstTuning Tn, bool Any, bool Stats>
void drst_run(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, const HitSoA* hits,
              uint8_t* occluded, TraversalStats* stats) {
  DrstScratch& sc = drst_scratch();
  TraversalStats st;
  if constexpr (Stats) st.per_ray = stats->per_ray;
  trace_lane_chunks<T, Any, Stats>(bvh, sc, rays, ids, count, hits, occluded, st,
                                   [&](uint32_t n) { drst_chunk<W, T, Tn, Any, Stats>(bvh, sc, n, st); });
  if constexpr (Stats) {
    st.rays = count;
    *stats += st;
  }
}

/// The DRST entry points of one tuning, dispatching on the BVH's triangle test and on stats.
template <int W, DrstTuning Tn>
void drst_intersect(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, const HitSoA& hits,
                    TraversalStats* stats) {
  const bool wt = bvh.triangle_test == TriangleTest::watertight;
  if (stats)
    (wt ? drst_run<W, TriangleTest::watertight, Tn, false, true> : drst_run<W, TriangleTest::moller, Tn, false, true>)(
        bvh, rays, ids, count, &hits, nullptr, stats);
  else
    (wt ? drst_run<W, TriangleTest::watertight, Tn, false, false> : drst_run<W, TriangleTest::moller, Tn, false, false>)(
        bvh, rays, ids, count, &hits, nullptr, nullptr);
}

template <int W, DrstTuning Tn>
void drst_occluded(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, uint8_t* occluded,
                   TraversalStats* stats) {
  const bool wt = bvh.triangle_test == TriangleTest::watertight;
  if (stats)
    (wt ? drst_run<W, TriangleTest::watertight, Tn, true, true> : drst_run<W, TriangleTest::moller, Tn, true, true>)(
        bvh, rays, ids, count, nullptr, occluded, stats);
  else
    (wt ? drst_run<W, TriangleTest::watertight, Tn, true, false> : drst_run<W, TriangleTest::moller, Tn, true, false>)(
        bvh, rays, ids, count, nullptr, occluded, nullptr);
}

/// Bytes of the calling thread's DRST scratch.
inline size_t drst_scratch_bytes() {
  const DrstScratch& sc = drst_scratch();
  return sc.bytes() + sc.items.capacity() * sizeof(DrstItem) + sc.stack.capacity() * sizeof(DrstRange) +
         sc.live.capacity() * sizeof(uint32_t) + sc.order.capacity() * sizeof(uint32_t) +
         sc.dist.capacity() * sizeof(float) + sc.count.capacity();
}

}  // namespace rs::RS_ISA
