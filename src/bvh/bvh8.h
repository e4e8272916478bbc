// The BVH8 layout shared by the builder and every traversal kernel (single ray, packet,
// DRST, ORST). Plain arrays, no register types, so baseline and per-ISA code share it.
#pragma once
#include <cstdint>
#include "core/aligned.h"
#include "core/bbox.h"
#include "core/ray.h"

namespace rs {

/// Reference to a child of a Bvh8Node.
///  - inner node: bit 31 clear, bits 0..30 = index into Bvh8::nodes
///  - leaf:       bit 31 set, bits 3..30 = index of the first TriBlock4 in Bvh8::blocks,
///                bits 0..2 = number of blocks - 1 (a leaf holds 1..8 blocks, 4..32 slots)
///  - empty slot: bvh8_empty; its box is (+inf, -inf) so no ray can hit it
using NodeRef = uint32_t;
constexpr NodeRef bvh8_empty = 0xFFFFFFFFu;
constexpr NodeRef bvh8_leaf_bit = 0x80000000u;

constexpr bool is_leaf(NodeRef r) { return (r & bvh8_leaf_bit) != 0 && r != bvh8_empty; }
constexpr bool is_inner(NodeRef r) { return (r & bvh8_leaf_bit) == 0; }
constexpr uint32_t node_index(NodeRef r) { return r; }
constexpr uint32_t leaf_first_block(NodeRef r) { return (r & ~bvh8_leaf_bit) >> 3; }
constexpr uint32_t leaf_block_count(NodeRef r) { return (r & 7u) + 1; }
constexpr NodeRef make_inner_ref(uint32_t node) { return node; }
constexpr NodeRef make_leaf_ref(uint32_t first_block, uint32_t block_count) {
  return bvh8_leaf_bit | (first_block << 3) | (block_count - 1);
}

/// 8-wide node, 256 bytes, 64-byte aligned: child boxes SoA, child references, and the
/// precomputed near-to-far child order per ray-direction octant (used by ordered kernels).
struct alignas(64) Bvh8Node {
  float lo_x[8], hi_x[8];
  float lo_y[8], hi_y[8];
  float lo_z[8], hi_z[8];
  NodeRef child[8];
  /// order[octant] packs 8 child slots as 4-bit nibbles, nibble 0 = nearest first for rays
  /// whose direction sign bits are octant (bit 0: dir.x < 0, bit 1: dir.y < 0, bit 2: dir.z < 0).
  uint32_t order[8];

  Bbox3 child_bounds(int i) const {
    Bbox3 b;
    b.lo = {lo_x[i], lo_y[i], lo_z[i]};
    b.hi = {hi_x[i], hi_y[i], hi_z[i]};
    return b;
  }
};
static_assert(sizeof(Bvh8Node) == 256);

/// Four triangles SoA (Embree's Triangle4 idea). Unused slots have prim == invalid_prim and
/// all-zero vertices; kernels mask them out by prim. 160 bytes (32-byte aligned, no padding
/// to a cache-line multiple): the leaf loads are the kernels' main cache misses, and the
/// smaller blocks cut the leaf memory by a sixth (kernels load 16-byte quads only).
struct alignas(32) TriBlock4 {
  float v0x[4], v0y[4], v0z[4];
  float v1x[4], v1y[4], v1z[4];
  float v2x[4], v2y[4], v2z[4];
  uint32_t prim[4];  ///< original triangle index (scene load order)
};
static_assert(sizeof(TriBlock4) == 160);

/// A BVH8 over a triangle mesh. nodes[0] is always the root (an inner node; a scene with no
/// valid triangle gives a root whose 8 slots are empty, so every ray misses).
struct Bvh8 {
  aligned_vector<Bvh8Node> nodes;
  aligned_vector<TriBlock4> blocks;
  Bbox3 bounds;

  size_t node_bytes() const { return nodes.size() * sizeof(Bvh8Node); }
  size_t block_bytes() const { return blocks.size() * sizeof(TriBlock4); }
  size_t bytes() const { return node_bytes() + block_bytes(); }
};

}  // namespace rs
