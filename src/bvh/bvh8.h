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

/// The ray/triangle test a BVH's leaves are laid out for (BuildConfig::triangle_test, the
/// `--triangle` option). A research axis of its own: the same tree and traversal with either.
enum class TriangleTest : uint8_t {
  /// Woop, Benthin and Wald 2013: no ray passes between triangles that share an edge; t from
  /// the plane through v0 with a precomputed unit normal (exact fallback for grazing rays).
  watertight,
  /// Moller-Trumbore on precomputed edges and normal (Embree's default Triangle4): fewer
  /// operations, but a ray can slip through a shared edge.
  moller,
};

/// Four triangles SoA (Embree's Triangle4 idea); p[k][axis][slot]. Unused slots have prim ==
/// invalid_prim and all-zero data; kernels mask them out by prim.
///  - watertight: p[0], p[1], p[2] = v0, v1, v2; n = unit normal of (v1 - v0) x (v2 - v0), in
///    double and rounded, so t = dot(n, v0 - org) / dot(n, dir) is accurate even for slivers;
///    NaN for nearly collinear triangles, where no rounded normal is (the kernels then compute t
///    in double from the vertices).
///  - moller: p[0] = v0, p[1] = e1 = v0 - v1, p[2] = e2 = v2 - v0 (float, as Embree), n = Ng =
///    (v1 - v0) x (v2 - v0) (in double, rounded).
/// 208 bytes: the kernels read p and prim (160 bytes) for every test and n only for rays that
/// pass the edge tests, so n comes last.
struct alignas(16) TriBlock4 {
  float p[3][3][4];
  uint32_t prim[4];
  float n[3][4];
};
static_assert(sizeof(TriBlock4) == 208);

/// A BVH8 over a triangle mesh. nodes[0] is always the root (an inner node; a scene with no
/// valid triangle gives a root whose 8 slots are empty, so every ray misses).
struct Bvh8 {
  // resize() leaves them unwritten: the builder fills them from several threads
  uninit_aligned_vector<Bvh8Node> nodes;
  uninit_aligned_vector<TriBlock4> blocks;
  Bbox3 bounds;
  float reach = 0.0f;  ///< largest |coordinate| of bounds (the box test's overflow check)
  TriangleTest triangle_test = TriangleTest::watertight;  ///< the layout of blocks

  size_t node_bytes() const { return nodes.size() * sizeof(Bvh8Node); }
  size_t block_bytes() const { return blocks.size() * sizeof(TriBlock4); }
  size_t bytes() const { return node_bytes() + block_bytes(); }
};

}  // namespace rs
