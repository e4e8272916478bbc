// Baseline scalar kernels (Isa::scalar): plain C++ single-ray BVH8 traversal with the same
// watertight triangle test and padded slab test as the SIMD kernels, children visited in
// sorted entry-distance order. The reference for CPUs without AVX2.
#include <cmath>
#include <utility>
#include "core/error.h"
#include "traverse/kernel_table.h"
#include "traverse/stream_single_loop.h"
#include "traverse/watertight.h"

namespace rs {

namespace {

struct ScalarRay {
  Vec3 org, dir, rdir;
  float tnear;
  WoopSetup w;
};

// NaN (0 * inf: origin on a slab plane, zero direction along it) counts as inside.
float slab_near(float plane, float o, float rd) {
  float t = (plane - o) * rd;
  return std::isnan(t) ? -inf : t;
}
float slab_far(float plane, float o, float rd) {
  float t = (plane - o) * rd;
  return std::isnan(t) ? inf : t;
}

bool box_hit(const Bvh8Node& n, int c, const ScalarRay& r, float tfar, float& dist) {
  const float* lo[3] = {n.lo_x, n.lo_y, n.lo_z};
  const float* hi[3] = {n.hi_x, n.hi_y, n.hi_z};
  float tn = r.tnear, tf = tfar;
  for (int a = 0; a < 3; ++a) {
    const bool neg = std::signbit(r.rdir[a]);
    tn = std::max(tn, slab_near(neg ? hi[a][c] : lo[a][c], r.org[a], r.rdir[a]));
    tf = std::min(tf, slab_far(neg ? lo[a][c] : hi[a][c], r.org[a], r.rdir[a]));
  }
  dist = tn;
  return tn * box_round_down <= tf * box_round_up;
}

// Watertight test of one triangle; on a hit within [tnear, tfar] sets t, u, v.
bool tri_hit(const TriBlock4& b, int s, const ScalarRay& r, float tfar, float& t, float& u, float& v) {
  const float* p = b.v0x;
  auto rel = [&](int vtx, int axis) { return p[(vtx * 3 + axis) * 4 + s] - r.org[axis]; };
  const float akz = rel(0, r.w.kz), bkz = rel(1, r.w.kz), ckz = rel(2, r.w.kz);
  const float ax = rel(0, r.w.kx) - r.w.sx * akz, ay = rel(0, r.w.ky) - r.w.sy * akz;
  const float bx = rel(1, r.w.kx) - r.w.sx * bkz, by = rel(1, r.w.ky) - r.w.sy * bkz;
  const float cx = rel(2, r.w.kx) - r.w.sx * ckz, cy = rel(2, r.w.ky) - r.w.sy * ckz;
  float eu = cx * by - cy * bx, ev = ax * cy - ay * cx, ew = bx * ay - by * ax;
  if (eu == 0.0f || ev == 0.0f || ew == 0.0f) woop_edges_double(ax, ay, bx, by, cx, cy, eu, ev, ew);
  if ((eu < 0 || ev < 0 || ew < 0) && (eu > 0 || ev > 0 || ew > 0)) return false;
  const float det = eu + ev + ew;
  if (det == 0.0f) return false;
  auto vtx = [&](int v, int axis) { return p[(v * 3 + axis) * 4 + s]; };
  const float va[3] = {vtx(0, 0), vtx(0, 1), vtx(0, 2)}, vb[3] = {vtx(1, 0), vtx(1, 1), vtx(1, 2)},
              vc[3] = {vtx(2, 0), vtx(2, 1), vtx(2, 2)}, o[3] = {r.org.x, r.org.y, r.org.z},
              d[3] = {r.dir.x, r.dir.y, r.dir.z};
  bool redo;
  float tt = plane_distance(va, vb, vc, o, d, redo);
  if (RS_UNLIKELY(redo)) tt = plane_distance_exact(va, vb, vc, o, d);
  if (!(tt >= r.tnear && tt <= tfar)) return false;
  t = tt;
  u = ev / det;
  v = ew / det;
  return true;
}

template <bool Any>
bool traverse(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalStats* stats) {
  ScalarRay r{ray.org, ray.dir, {1.0f / ray.dir.x, 1.0f / ray.dir.y, 1.0f / ray.dir.z}, ray.tnear, woop_setup(ray.dir)};
  TraversalStats st;
  float tfar = ray.tfar;
  constexpr int cap = 7 * 64 + 8;
  std::pair<float, NodeRef> stack[cap];
  int sp = 0;
  stack[sp++] = {ray.tnear, make_inner_ref(0)};
  bool found = false;
  while (sp > 0) {
    auto [dist, ref] = stack[--sp];
    if (dist > tfar) continue;
    if (is_inner(ref)) {
      const Bvh8Node& n = bvh.nodes[node_index(ref)];
      ++st.node_visits;
      std::pair<float, NodeRef> hits[8];
      int k = 0;
      for (int c = 0; c < 8; ++c) {
        float d;
        if (n.child[c] != bvh8_empty && box_hit(n, c, r, tfar, d)) hits[k++] = {d, n.child[c]};
      }
      // insertion sort far-to-near, so the nearest is popped first
      for (int i = 1; i < k; ++i)
        for (int j = i; j > 0 && hits[j - 1].first < hits[j].first; --j) std::swap(hits[j - 1], hits[j]);
      RS_CHECK(sp + k <= cap, "BVH8 deeper than the traversal stack");
      for (int i = 0; i < k; ++i) stack[sp++] = hits[i];
      continue;
    }
    if (!is_leaf(ref)) continue;
    ++st.leaf_visits;
    for (uint32_t b = 0; b < leaf_block_count(ref); ++b) {
      const TriBlock4& blk = bvh.blocks[leaf_first_block(ref) + b];
      for (int s = 0; s < 4; ++s) {
        if (blk.prim[s] == invalid_prim) continue;
        ++st.tri_tests;
        float t, u, v;
        if (!tri_hit(blk, s, r, tfar, t, u, v)) continue;
        found = true;
        if constexpr (Any) goto done;
        tfar = t;
        hit = {t, u, v, blk.prim[s]};
      }
    }
  }
done: __attribute__((unused));
  if (stats) {
    ++st.rays;
    *stats += st;
  }
  return found;
}

void intersect1_scalar(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalStats* stats) {
  hit = Hit{};
  traverse<false>(bvh, ray, hit, stats);
}

bool occluded1_scalar(const Bvh8& bvh, const Ray& ray, TraversalStats* stats) {
  Hit unused;
  return traverse<true>(bvh, ray, unused, stats);
}


void intersect_stream_scalar(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                             const HitSoA& hits, TraversalStats* stats) {
  intersect_each(intersect1_scalar, bvh, rays, ids, count, hits, stats);
}

void occluded_stream_scalar(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                            uint8_t* occluded, TraversalStats* stats) {
  occluded_each(occluded1_scalar, bvh, rays, ids, count, occluded, stats);
}

}  // namespace

void register_scalar_kernels(KernelTable& t) {
  t.intersect1 = intersect1_scalar;
  t.occluded1 = occluded1_scalar;
  t.intersect[int(Kernel::single)] = intersect_stream_scalar;
  t.occluded[int(Kernel::single)] = occluded_stream_scalar;
}

}  // namespace rs
