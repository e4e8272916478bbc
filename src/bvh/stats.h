// Size and quality figures of a BVH8 (printed by `raystream info`).
#pragma once
#include <cstddef>
#include "bvh/bvh8.h"

namespace rs {

/// Counts and costs of one Bvh8.
struct Bvh8Stats {
  size_t nodes = 0;                 ///< inner nodes (the root included)
  size_t leaves = 0;                ///< leaf references
  size_t blocks = 0;                ///< TriBlock4 blocks
  size_t triangles_referenced = 0;  ///< used block slots (with spatial splits a triangle may count twice)
  double avg_leaf_fill = 0;         ///< used slots / (4 * blocks), in [0, 1]
  int max_depth = 0;                ///< inner nodes on the longest root-to-leaf path (root alone: 1)
  /// SAH cost with c_trav = c_int = 1: sum over inner nodes of area / root_area, plus sum
  /// over leaves of area / root_area * triangles in the leaf. The root node counts 1 and
  /// root_area is the area of Bvh8::bounds (areas in double). 0 for an empty BVH.
  double sah_cost = 0;
  /// The same with leaves costing their TriBlock4 count instead of their triangle count:
  /// the objective the builder minimises (kernels test a block of 4 at once).
  double sah_cost_blocks = 0;
  size_t node_bytes = 0, block_bytes = 0, bytes = 0;
};

/// Walks the tree from nodes[0]; O(nodes).
Bvh8Stats compute_stats(const Bvh8& bvh);

}  // namespace rs
