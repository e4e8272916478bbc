#include "bvh/stats.h"
#include <algorithm>
#include <utility>
#include <vector>

namespace rs {
namespace {

double box_area(const Bbox3& b) {
  if (b.empty()) return 0.0;
  double dx = double(b.hi.x) - b.lo.x, dy = double(b.hi.y) - b.lo.y, dz = double(b.hi.z) - b.lo.z;
  return 2.0 * (dx * dy + dy * dz + dz * dx);
}

}  // namespace

Bvh8Stats compute_stats(const Bvh8& bvh) {
  Bvh8Stats s;
  s.node_bytes = bvh.node_bytes();
  s.block_bytes = bvh.block_bytes();
  s.bytes = bvh.bytes();
  if (bvh.nodes.empty()) return s;
  const double root_area = box_area(bvh.bounds);
  // Degenerate (flat or point) scenes have root area 0: then every node counts 1.
  auto rel = [&](const Bbox3& b) { return root_area > 0 ? box_area(b) / root_area : 1.0; };
  double cost = 0, cost_blocks = 0;
  std::vector<std::pair<uint32_t, int>> stack{{0u, 1}};
  while (!stack.empty()) {
    auto [ni, depth] = stack.back();
    stack.pop_back();
    ++s.nodes;
    s.max_depth = std::max(s.max_depth, depth);
    const Bvh8Node& n = bvh.nodes[ni];
    if (ni == 0) cost += 1.0, cost_blocks += 1.0;
    for (int i = 0; i < 8; ++i) {
      NodeRef r = n.child[i];
      if (r == bvh8_empty) continue;
      double a = rel(n.child_bounds(i));
      if (is_inner(r)) {
        cost += a;
        cost_blocks += a;
        stack.push_back({node_index(r), depth + 1});
        continue;
      }
      ++s.leaves;
      size_t tris = 0;
      for (uint32_t b = 0; b < leaf_block_count(r); ++b) {
        const TriBlock4& blk = bvh.blocks[leaf_first_block(r) + b];
        ++s.blocks;
        for (uint32_t p : blk.prim) tris += p != invalid_prim;
      }
      s.triangles_referenced += tris;
      cost += a * double(tris);
      cost_blocks += a * double(leaf_block_count(r));
    }
  }
  s.avg_leaf_fill = s.blocks ? double(s.triangles_referenced) / double(4 * s.blocks) : 0.0;
  s.sah_cost = s.triangles_referenced ? cost : 0.0;
  s.sah_cost_blocks = s.triangles_referenced ? cost_blocks : 0.0;
  return s;
}

}  // namespace rs
