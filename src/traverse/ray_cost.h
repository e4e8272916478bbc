// Helpers of the counting instantiations (Stats = true) of the kernels: per-ray RayCost
// attribution (traverse.h). Production instantiations never reach them.
#pragma once
#include <cstdint>
#include "bvh/bvh8.h"
#include "core/platform.h"
#include "traverse/traverse.h"

namespace rs {

/// Non-empty child slots of n: the boxes a visit of n tests (RayCost::boxes).
RS_INLINE uint32_t child_slots(const Bvh8Node& n) {
  uint32_t c = 0;
  for (int i = 0; i < 8; ++i) c += n.child[i] != bvh8_empty ? 1u : 0u;
  return c;
}

/// Valid triangles of leaf ref (RayCost::tris of one visit).
RS_INLINE uint32_t leaf_triangles(const Bvh8& bvh, NodeRef ref) {
  uint32_t c = 0;
  for (uint32_t b = 0; b < leaf_block_count(ref); ++b)
    for (int j = 0; j < 4; ++j) c += bvh.blocks[leaf_first_block(ref) + b].prim[j] != invalid_prim ? 1u : 0u;
  return c;
}

RS_INLINE RayCost node_cost(uint32_t boxes) { return {1, boxes, 0, 0, 0, 0}; }
RS_INLINE RayCost leaf_cost(uint32_t tris) { return {0, 0, 1, tris, 0, 0}; }
RS_INLINE RayCost push_cost(uint32_t n = 1) { return {0, 0, 0, 0, n, 0}; }
RS_INLINE RayCost pop_cost() { return {0, 0, 0, 0, 0, 1}; }

}  // namespace rs
