// Baseline scalar kernels (Isa::scalar): single-ray BVH8 traversal with the node and triangle
// tests at W = 1 (node_test.h, triangle_test.h: the SIMD kernels' arithmetic lane for lane),
// children visited in sorted entry-distance order. The reference for CPUs without AVX2.
#include <type_traits>
#include <utility>
#include "core/error.h"
#include "traverse/kernel_table.h"
#include "traverse/node_test.h"
#include "traverse/ray_cost.h"
#include "traverse/stream_single_loop.h"
#include "traverse/triangle_test.h"

namespace rs {

namespace {

struct ScalarRay {
  SlabRay slab;
  uint32_t octant;
  float tnear;
  Vec3 org, dir;
  WatertightSetup w;
};

template <bool Exact, bool Robust>
bool box_hit(const Bvh8Node& n, int c, const ScalarRay& r, float tfar, float& dist) {
  const float* lo[3] = {n.lo_x, n.lo_y, n.lo_z};
  const float* hi[3] = {n.hi_x, n.hi_y, n.hi_z};
  float pn[3], pf[3];
  for (int a = 0; a < 3; ++a) {
    const bool neg = (r.octant >> a) & 1u;
    pn[a] = (neg ? hi : lo)[a][c];
    pf[a] = (neg ? lo : hi)[a][c];
  }
  return slab_test<Exact, Robust>(pn, pf, r.slab.rdir, r.slab.c, r.slab.e, r.tnear, tfar, dist);
}

/// Triangle s of block b; on a hit within [tnear, tfar] sets t and the barycentrics.
template <TriangleTest T>
bool tri_hit(const TriBlock4& b, int s, const ScalarRay& r, float tfar, float& t, float& u, float& v) {
  if constexpr (T == TriangleTest::watertight) {
    const WatertightSetup& w = r.w;
    const auto tri = [&](int k, int i) { return b.p[k][w.k[i]][s]; };
    const auto nrm = [&](int i) { return b.n[w.k[i]][s]; };
    WatertightEdges<float> e;
    const bool cand = watertight_edges(tri, w.org, w.sx, w.sy, e);
    if (!cand) return false;
    float det;
    if (!watertight_hit(cand, e, tri, nrm, w.org, w.dir, w.dd, r.tnear, tfar, t, det)) return false;
    u = e.v / det;
    v = e.w / det;
  } else {
    const auto tri = [&](int k, int a) { return b.p[k][a][s]; };
    const auto nrm = [&](int a) { return b.n[a][s]; };
    const float o[3] = {r.org.x, r.org.y, r.org.z}, d[3] = {r.dir.x, r.dir.y, r.dir.z};
    float T_, U, V, absden;
    if (!moller_test(tri, nrm, o, d, r.tnear, tfar, T_, U, V, absden)) return false;
    t = T_ / absden;
    u = U / absden;
    v = V / absden;
  }
  return true;
}

template <TriangleTest T, bool Any, bool Exact, bool Stats>
bool traverse(const Bvh8& bvh, const ScalarRay& r, float tfar, Hit& hit, TraversalStats& st) {
  constexpr int cap = 7 * 64 + 8;
  std::pair<float, NodeRef> stack[cap];
  int sp = 0;
  stack[sp++] = {r.tnear, make_inner_ref(0)};
  bool found = false;
  while (sp > 0) {
    auto [dist, ref] = stack[--sp];
    if constexpr (Stats) ++st.stack_pops;
    if (dist > tfar) continue;
    if (is_inner(ref)) {
      const Bvh8Node& n = bvh.nodes[node_index(ref)];
      if constexpr (Stats) ++st.node_visits, ++st.node_groups, st.box_tests += child_slots(n);
      std::pair<float, NodeRef> hits[8];
      int k = 0;
      for (int c = 0; c < 8; ++c) {
        float d;
        if (n.child[c] != bvh8_empty && box_hit<Exact, robust_boxes(T)>(n, c, r, tfar, d)) hits[k++] = {d, n.child[c]};
      }
      // insertion sort far-to-near, so the nearest is popped first
      for (int i = 1; i < k; ++i)
        for (int j = i; j > 0 && hits[j - 1].first < hits[j].first; --j) std::swap(hits[j - 1], hits[j]);
      RS_CHECK(sp + k <= cap, "BVH8 deeper than the traversal stack");
      for (int i = 0; i < k; ++i) stack[sp++] = hits[i];
      if constexpr (Stats) st.stack_pushes += uint32_t(k);
      continue;
    }
    if (!is_leaf(ref)) continue;
    if constexpr (Stats) ++st.leaf_visits;
    for (uint32_t b = 0; b < leaf_block_count(ref); ++b) {
      const TriBlock4& blk = bvh.blocks[leaf_first_block(ref) + b];
      for (int s = 0; s < 4; ++s) {
        if (blk.prim[s] == invalid_prim) continue;
        if constexpr (Stats) ++st.tri_tests;
        float t, u, v;
        if (!tri_hit<T>(blk, s, r, tfar, t, u, v)) continue;
        if constexpr (Any) return true;
        if (!closer_hit(t, blk.prim[s], tfar, hit.prim)) continue;
        found = true;
        tfar = t;
        hit = {t, u, v, blk.prim[s]};
      }
    }
  }
  return found;
}

template <bool Any>
bool trace(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalStats* stats) {
  const bool exact = slab_exact(ray.dir, slab_reach(bvh, ray.org));
  ScalarRay r;
  r.slab = slab_ray(ray.org, ray.dir, exact);
  r.octant = dir_octant(ray.dir);
  r.tnear = ray.tnear;
  r.org = ray.org;
  r.dir = ray.dir;
  r.w = watertight_setup(ray.org, ray.dir);
  TraversalStats st;
  bool found;
  const bool wt = bvh.triangle_test == TriangleTest::watertight;
  const auto go = [&](auto stats_flag) {
    constexpr bool S = decltype(stats_flag)::value;
    if (exact)
      return wt ? traverse<TriangleTest::watertight, Any, true, S>(bvh, r, ray.tfar, hit, st)
                : traverse<TriangleTest::moller, Any, true, S>(bvh, r, ray.tfar, hit, st);
    return wt ? traverse<TriangleTest::watertight, Any, false, S>(bvh, r, ray.tfar, hit, st)
              : traverse<TriangleTest::moller, Any, false, S>(bvh, r, ray.tfar, hit, st);
  };
  // the counting instantiation only when asked for: the reference kernel's speed stays its own
  found = stats ? go(std::true_type{}) : go(std::false_type{});
  if (stats) {
    ++st.rays;
    *stats += st;
  }
  return found;
}

void intersect1_scalar(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalStats* stats) {
  hit = Hit{};
  trace<false>(bvh, ray, hit, stats);
}

bool occluded1_scalar(const Bvh8& bvh, const Ray& ray, TraversalStats* stats) {
  Hit unused;
  return trace<true>(bvh, ray, unused, stats);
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
