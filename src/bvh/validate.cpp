#include "bvh/validate.h"
#include "bvh/tri_block.h"
#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

namespace rs {
namespace {

/// p in b, widened by tol times its extent and by slack.
bool inside(const Bbox3& b, Vec3 p, float tol = 0.0f, Vec3 slack = {0.0f, 0.0f, 0.0f}) {
  Vec3 e = b.extent() * tol + slack;
  return p.x >= b.lo.x - e.x && p.y >= b.lo.y - e.y && p.z >= b.lo.z - e.z && p.x <= b.hi.x + e.x &&
         p.y <= b.hi.y + e.y && p.z <= b.hi.z + e.z;
}

bool usable(const TriangleMesh& m, size_t t) {
  if (t < m.valid.size() && !m.valid[t]) return false;
  return is_finite(m.vertex(t, 0)) && is_finite(m.vertex(t, 1)) && is_finite(m.vertex(t, 2));
}

std::string check_order(const Bvh8Node& n, uint32_t ni) {
  for (int o = 0; o < 8; ++o) {
    unsigned seen = 0;
    bool empty_seen = false;
    for (int k = 0; k < 8; ++k) {
      unsigned slot = (n.order[o] >> (4 * k)) & 15u;
      if (slot > 7 || (seen & (1u << slot)))
        return "node " + std::to_string(ni) + ": order[" + std::to_string(o) + "] is not a permutation";
      seen |= 1u << slot;
      bool empty = n.child[slot] == bvh8_empty;
      if (!empty && empty_seen)
        return "node " + std::to_string(ni) + ": order[" + std::to_string(o) + "] puts an empty slot first";
      empty_seen |= empty;
    }
  }
  return "";
}

struct LeafRef {
  uint32_t prim;
  Bbox3 box;
};

}  // namespace

std::string validate(const Bvh8& bvh, const TriangleMesh& mesh) {
  if (bvh.nodes.empty()) return "no root node";
  const size_t ntri = mesh.indices.size() / 3;
  std::vector<uint8_t> node_seen(bvh.nodes.size()), block_seen(bvh.blocks.size());
  std::vector<LeafRef> refs;
  std::vector<uint32_t> stack{0};
  node_seen[0] = 1;
  while (!stack.empty()) {
    const uint32_t ni = stack.back();
    stack.pop_back();
    const Bvh8Node& n = bvh.nodes[ni];
    const std::string at = "node " + std::to_string(ni) + " slot ";
    if (std::string e = check_order(n, ni); !e.empty()) return e;
    int children = 0;
    for (int i = 0; i < 8; ++i) {
      const NodeRef r = n.child[i];
      const Bbox3 b = n.child_bounds(i);
      const std::string where = at + std::to_string(i);
      if (r == bvh8_empty) {
        if (!(b.lo.x == inf && b.lo.y == inf && b.lo.z == inf && b.hi.x == -inf && b.hi.y == -inf && b.hi.z == -inf))
          return where + ": empty slot without the (+inf, -inf) box";
        continue;
      }
      ++children;
      if (b.empty()) return where + ": child has an empty box";
      if (ni == 0 && !bvh.bounds.contains(b)) return where + ": root child box outside Bvh8::bounds";
      if (is_inner(r)) {
        const uint32_t ci = node_index(r);
        if (ci >= bvh.nodes.size()) return where + ": node index out of range";
        if (node_seen[ci]) return where + ": node " + std::to_string(ci) + " reached twice";
        node_seen[ci] = 1;
        const Bvh8Node& c = bvh.nodes[ci];
        for (int j = 0; j < 8; ++j)
          if (c.child[j] != bvh8_empty && !b.contains(c.child_bounds(j)))
            return where + ": box does not contain child " + std::to_string(j) + " of node " + std::to_string(ci);
        stack.push_back(ci);
        continue;
      }
      const uint32_t first = leaf_first_block(r), count = leaf_block_count(r);
      if (size_t(first) + count > bvh.blocks.size()) return where + ": leaf blocks out of range";
      size_t used = 0, leaf_begin = refs.size();
      for (uint32_t k = first; k < first + count; ++k) {
        if (block_seen[k]) return where + ": block " + std::to_string(k) + " referenced twice";
        block_seen[k] = 1;
        const TriBlock4& blk = bvh.blocks[k];
        for (int j = 0; j < 4; ++j) {
          const uint32_t p = blk.prim[j];
          if (p == invalid_prim) {
            // bvh8.h: unused slots hold all-zero data
            const auto zero = [](float f) { return std::bit_cast<uint32_t>(f) == 0; };
            bool all_zero = true;
            for (int a = 0; a < 3; ++a)
              all_zero = all_zero && zero(blk.n[a][j]) && zero(blk.p[0][a][j]) && zero(blk.p[1][a][j]) &&
                         zero(blk.p[2][a][j]);
            if (!all_zero)
              return where + ": unused slot " + std::to_string(j) + " of block " + std::to_string(k) + " not zero";
            continue;
          }
          const std::string tri = where + ": triangle " + std::to_string(p);
          if (p >= ntri) return tri + " out of range";
          if (!usable(mesh, p)) return tri + " is not valid but referenced";
          if (!holds_triangle(blk, j, mesh.vertex(p, 0), mesh.vertex(p, 1), mesh.vertex(p, 2), bvh.triangle_test))
            return tri + ": block data differ from the mesh";
          for (size_t q = leaf_begin; q < refs.size(); ++q)
            if (refs[q].prim == p) return tri + " twice in one leaf";
          refs.push_back({p, b});
          ++used;
        }
      }
      if (used == 0) return where + ": leaf without triangles";
    }
    if (children == 0 && (ni != 0 || bvh.blocks.size() > 0)) return "node " + std::to_string(ni) + " is empty";
  }
  for (size_t i = 0; i < node_seen.size(); ++i)
    if (!node_seen[i]) return "node " + std::to_string(i) + " unreachable";
  for (size_t i = 0; i < block_seen.size(); ++i)
    if (!block_seen[i]) return "block " + std::to_string(i) + " unreferenced";

  std::sort(refs.begin(), refs.end(), [](const LeafRef& a, const LeafRef& b) { return a.prim < b.prim; });
  size_t q = 0;
  for (size_t t = 0; t < ntri; ++t) {
    size_t g = q;
    while (q < refs.size() && refs[q].prim == t) ++q;
    if (!usable(mesh, t)) continue;
    const std::string tri = "triangle " + std::to_string(t);
    if (g == q) return tri + " not referenced by any leaf";
    const Vec3 v0 = mesh.vertex(t, 0), v1 = mesh.vertex(t, 1), v2 = mesh.vertex(t, 2);
    if (q - g == 1) {
      if (!inside(refs[g].box, v0) || !inside(refs[g].box, v1) || !inside(refs[g].box, v2))
        return tri + ": leaf box does not contain its vertices";
      continue;
    }
    // Spatial splits: barycentric sample points must each lie in one of the clipped boxes,
    // with a small tolerance for the rounding of the sample points themselves: relative to the
    // box, and a few ulps of the vertex coordinates (an axis-aligned triangle's boxes are flat
    // in that axis, and the interpolated point can be an ulp off the plane).
    const auto mag = [](Vec3 v) { return Vec3{std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}; };
    const Vec3 slack = max(mag(v0), max(mag(v1), mag(v2))) * 0x1p-20f;
    for (int a = 0; a <= 8; ++a)
      for (int c = 0; a + c <= 8; ++c) {
        const float u = a / 8.0f, w = c / 8.0f;
        const Vec3 p = v0 * (1 - u - w) + v1 * u + v2 * w;
        bool covered = false;
        for (size_t k = g; k < q && !covered; ++k) covered = inside(refs[k].box, p, 1e-5f, slack);
        if (!covered) return tri + ": part of it is outside all its leaf boxes";
      }
  }
  return "";
}

}  // namespace rs
