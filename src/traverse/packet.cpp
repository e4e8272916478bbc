// Per-ISA TU: packet traversal of W-wide SoA ray packets (W = 8; W = 16 with AVX-512) with an
// active mask, closest and any hit, for both triangle tests. Each child box is tested for all
// lanes ("W rays x 1 box", node_test.h), each triangle likewise ("W rays x 1 triangle",
// triangle_test.h); children are visited in the order of the first active lane's octant; once
// few lanes remain on a subtree it is finished ray by ray with the single-ray kernel (Embree's
// hybrid switch).
#include <array>
#include <limits>
#include <type_traits>
#include "traverse/kernel_table.h"
#include "traverse/single_ray.h"

// GCC 12.2 warns about the _mm512_undefined_ps() inside its own max/gather intrinsics
// (GCC bug 105593, fixed in 12.3).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace rs::RS_ISA {

namespace {

/// At most this many active lanes: finish the subtree with single-ray traversal (measured on
/// diffuse and camera rays, see bench/traverse/RESULTS-traverse.md).
template <int W> constexpr int single_switch = W == 16 ? 3 : 2;

/// W rays in lanes: the single-ray kernel's per-ray setup (SlabRay, octant, watertight
/// setup), one ray per lane. The slab form is per packet: exact if any lane needs it.
template <int W>
struct PacketRays {
  using F = vfloat<W>;
  using M = vmask<W>;
  F org[3], dir[3], tnear;
  F rdir[3], c[3], e;
  M neg[3];  ///< dir[a] < 0: enter through the hi plane
  bool exact;
  // watertight: masks picking axis 0 or 1 for kx, ky, kz (else axis 2), shear, and the ray in
  // axis order
  M k0[3], k1[3];
  F sx, sy, ok[3], dk[3], dd;
  Ray ray[W];  ///< per lane, for the single-ray fallback
};

template <int W>
RS_INLINE vfloat<W> sel3(vmask<W> is0, vmask<W> is1, vfloat<W> x, vfloat<W> y, vfloat<W> z) {
  return select(is0, x, select(is1, y, z));
}

/// Loads rays idx[0..W) of a stream (tail lanes repeat an id and are masked off by the caller).
template <int W, TriangleTest T>
RS_INLINE void gather_packet(const Bvh8& bvh, const RaySoA& rs, const int32_t* idx, PacketRays<W>& p, vfloat<W>& tfar) {
  using F = vfloat<W>;
  alignas(64) float f[17][W];  // rdir 3, c 3, e, sx, sy, ok 3, dk 3, dd, tnear
  alignas(64) int32_t kk[3][W];
  bool exact = false;
  for (int i = 0; i < W; ++i) {
    const uint32_t id = uint32_t(idx[i]);
    Ray& r = p.ray[i];
    r = Ray{{rs.org_x[id], rs.org_y[id], rs.org_z[id]}, rs.tnear[id], {rs.dir_x[id], rs.dir_y[id], rs.dir_z[id]}, rs.tfar[id]};
    exact = exact || slab_exact(r.dir, slab_reach(bvh, r.org));
  }
  for (int i = 0; i < W; ++i) {
    const Ray& r = p.ray[i];
    const SlabRay s = slab_ray(r.org, r.dir, exact);
    for (int a = 0; a < 3; ++a) f[a][i] = s.rdir[a], f[3 + a][i] = s.c[a];
    f[6][i] = s.e;
    f[16][i] = r.tnear;
    if constexpr (T == TriangleTest::watertight) {
      const WatertightSetup w = watertight_setup(r.org, r.dir);
      f[7][i] = w.sx, f[8][i] = w.sy, f[15][i] = w.dd;
      for (int k = 0; k < 3; ++k) f[9 + k][i] = w.org[k], f[12 + k][i] = w.dir[k], kk[k][i] = w.k[k];
    }
  }
  p.exact = exact;
  for (int a = 0; a < 3; ++a) {
    p.rdir[a] = F::load(f[a]);
    p.c[a] = F::load(f[3 + a]);
    p.org[a] = gather(a == 0 ? rs.org_x : a == 1 ? rs.org_y : rs.org_z, vint<W>::load(idx));
    p.dir[a] = gather(a == 0 ? rs.dir_x : a == 1 ? rs.dir_y : rs.dir_z, vint<W>::load(idx));
    p.neg[a] = (as_int(p.dir[a]) & vint<W>(int32_t(0x80000000u))) == vint<W>(int32_t(0x80000000u));
  }
  p.e = F::load(f[6]);
  p.tnear = F::load(f[16]);
  tfar = gather(rs.tfar, vint<W>::load(idx));
  if constexpr (T == TriangleTest::watertight) {
    p.sx = F::load(f[7]), p.sy = F::load(f[8]), p.dd = F::load(f[15]);
    for (int k = 0; k < 3; ++k) {
      p.ok[k] = F::load(f[9 + k]), p.dk[k] = F::load(f[12 + k]);
      const vint<W> kv = vint<W>::load(kk[k]);
      p.k0[k] = kv == vint<W>(0), p.k1[k] = kv == vint<W>(1);
    }
  }
}

/// Lanes of `active` whose widened slab interval of child c meets [tnear, tfar]; tn gets the
/// entry distances.
template <int W, bool Exact, bool Robust>
RS_INLINE vmask<W> packet_box(const Bvh8Node& n, int c, const PacketRays<W>& p, vfloat<W> tfar, vmask<W> active,
                              vfloat<W>& tn) {
  using F = vfloat<W>;
  const F lo[3] = {F(n.lo_x[c]), F(n.lo_y[c]), F(n.lo_z[c])}, hi[3] = {F(n.hi_x[c]), F(n.hi_y[c]), F(n.hi_z[c])};
  F pn[3], pf[3];
  for (int a = 0; a < 3; ++a) pn[a] = select(p.neg[a], hi[a], lo[a]), pf[a] = select(p.neg[a], lo[a], hi[a]);
  return active & slab_test<Exact, Robust>(pn, pf, p.rdir, p.c, p.e, p.tnear, tfar, tn);
}

/// Triangle s of block b against all lanes of `active`: hit lanes with t and the barycentrics.
template <int W, TriangleTest T>
RS_INLINE vmask<W> packet_tri(const TriBlock4& b, int s, const PacketRays<W>& p, vfloat<W> tfar, vmask<W> active,
                              vfloat<W>& t, vfloat<W>& bu, vfloat<W>& bv) {
  using F = vfloat<W>;
  using M = vmask<W>;
  if constexpr (T == TriangleTest::watertight) {
    const auto tri = [&](int k, int i) { return sel3<W>(p.k0[i], p.k1[i], F(b.p[k][0][s]), F(b.p[k][1][s]), F(b.p[k][2][s])); };
    const auto nrm = [&](int i) { return sel3<W>(p.k0[i], p.k1[i], F(b.n[0][s]), F(b.n[1][s]), F(b.n[2][s])); };
    WatertightEdges<F> e;
    const M cand = watertight_edges(tri, p.ok, p.sx, p.sy, e) & active;
    if (none(cand)) return cand;
    F det;
    const M hit = watertight_hit(cand, e, tri, nrm, p.ok, p.dk, p.dd, p.tnear, tfar, t, det);
    if (none(hit)) return hit;
    bu = e.v / det;
    bv = e.w / det;
    return hit;
  } else {
    const auto tri = [&](int k, int a) { return F(b.p[k][a][s]); };
    const auto nrm = [&](int a) { return F(b.n[a][s]); };
    F T_, U, V, absden;
    const M hit = moller_test(tri, nrm, p.org, p.dir, p.tnear, tfar, T_, U, V, absden) & active;
    if (none(hit)) return hit;
    t = T_ / absden;
    bu = U / absden;
    bv = V / absden;
    return hit;
  }
}

template <int W, TriangleTest T, bool Any, bool Exact, bool Stats>
struct PacketTracer {
  using F = vfloat<W>;
  using M = vmask<W>;
  static constexpr int cap = 7 * 64 + 8;

  const Bvh8& bvh;
  const PacketRays<W>& p;
  TraversalStats& st;
  // per-lane state: closest-hit results (or occluded flags) and the shrinking tfar
  alignas(64) float tfar[W], hu[W], hv[W];
  alignas(64) uint32_t prim[W];
  M done = false;  ///< any hit: lanes found occluded
  /// Counting instantiation: each lane's RayCost (its ray's, once the packet is done).
  struct NoCost {};
  [[no_unique_address]] std::conditional_t<Stats, std::array<RayCost, W>, NoCost> lane_cost{};

  /// Stats: c for every lane of bits, into the totals and the lane's cost.
  RS_INLINE void charge(uint32_t bits, const RayCost& c) {
    if constexpr (Stats)
      for (; bits; bits &= bits - 1) {
        st.add(c);  // per_ray gets lane_cost at the end of the packet
        lane_cost[__builtin_ctz(bits)] += c;
      }
  }

  PacketTracer(const Bvh8& b, const PacketRays<W>& rays, TraversalStats& s) : bvh(b), p(rays), st(s) {}

  /// Finishes the subtree at ref for each lane of m with the single-ray kernel.
  RS_NOINLINE void single_lanes(NodeRef ref, uint32_t m) {
    for (; m; m &= m - 1) {
      const int i = __builtin_ctz(m);
      const Ray1 r = make_ray1<T>(p.ray[i], Exact);
      HitAcc acc;
      if constexpr (!Any) acc.prim = prim[i];  // the best so far, for the tie rule (closer_hit)
      [[maybe_unused]] const TraversalStats before = st;
      const bool occ = traverse1<T, Any, Exact, Stats, Prefetch::pushed_children>(bvh, r, ref, tfar[i], acc, st);
      if constexpr (Stats) lane_cost[i] += st.cost_since(before);
      if constexpr (Any) {
        if (occ) done = done | M::from_bits(1u << i);
      } else if (acc.prim != prim[i]) {
        hu[i] = acc.bu / acc.bd;
        hv[i] = acc.bv / acc.bd;
        prim[i] = acc.prim;
      }
    }
  }

  void run(M active) {
    alignas(64) NodeRef stack_ref[cap];
    alignas(64) float stack_dist[cap][W];
    int sp = 0;
    stack_ref[0] = make_inner_ref(0);
    select(active, p.tnear, F(std::numeric_limits<float>::quiet_NaN())).storeu(stack_dist[0]);
    sp = 1;
    const uint32_t octant = [&] {
      const int i = __builtin_ctz(movemask(active));
      return uint32_t(lane(p.neg[0], i)) | uint32_t(lane(p.neg[1], i)) << 1 | uint32_t(lane(p.neg[2], i)) << 2;
    }();
    while (sp > 0) {
      --sp;
      const NodeRef ref = stack_ref[sp];
      F vtfar = F::loadu(tfar);
      if constexpr (Any) active = andnot(done, active);
      // the entry's rays: those that hit its box (NaN for the others), culled ones included
      if constexpr (Stats) charge(movemask(active & (F::loadu(stack_dist[sp]) == F::loadu(stack_dist[sp]))), pop_cost());
      const M m = active & (F::loadu(stack_dist[sp]) <= vtfar);
      if (none(m)) continue;
      if (popcount(m) <= single_switch<W>) {
        single_lanes(ref, movemask(m));
        if constexpr (Any)
          if (all(done | !active)) return;
        continue;
      }
      if (is_inner(ref)) {
        // test the 8 children; push hits far to near so the nearest is popped next
        const Bvh8Node& n = bvh.nodes[node_index(ref)];
        if constexpr (Stats) charge(movemask(m), node_cost(child_slots(n))), ++st.node_groups;
        const uint32_t order = n.order[octant];
        for (int j = 7; j >= 0; --j) {
          const int c = (order >> (4 * j)) & 7;
          if (n.child[c] == bvh8_empty) continue;
          F tn;
          const M hit = packet_box<W, Exact, robust_boxes(T)>(n, c, p, vtfar, m, tn);
          if (none(hit)) continue;
          RS_CHECK(sp < cap, "BVH8 deeper than the packet traversal stack");
          stack_ref[sp] = n.child[c];
          // NaN for the lanes that missed the box: NaN <= tfar is false even for tfar = inf
          select(hit, tn, F(std::numeric_limits<float>::quiet_NaN())).storeu(stack_dist[sp]);
          ++sp;
          if constexpr (Stats) charge(movemask(hit), push_cost());
        }
        continue;
      }
      if (!is_leaf(ref)) continue;
      // intersect the leaf triangle by triangle, all lanes at once
      if constexpr (Stats) charge(movemask(m), leaf_cost(0));
      F hit_u = F::loadu(hu), hit_v = F::loadu(hv);
      vint<W> hit_prim = vint<W>::loadu(reinterpret_cast<const int32_t*>(prim));
      M lanes = m;
      for (uint32_t bi = 0; bi < leaf_block_count(ref); ++bi) {
        const TriBlock4& b = bvh.blocks[leaf_first_block(ref) + bi];
        for (int s = 0; s < 4; ++s) {
          if (b.prim[s] == invalid_prim) continue;
          if constexpr (Stats) charge(movemask(lanes), RayCost{0, 0, 0, 1, 0, 0});
          F t, bu, bv;
          M h = packet_tri<W, T>(b, s, p, vtfar, lanes, t, bu, bv);
          if constexpr (!Any) h = keep_closer(h, t, b.prim[s], vtfar, hit_prim);
          if (none(h)) continue;
          if constexpr (Any) {
            done = done | h;
            lanes = andnot(h, lanes);
            if (none(lanes)) goto leaf_done;
          } else {
            vtfar = select(h, t, vtfar);
            hit_u = select(h, bu, hit_u);
            hit_v = select(h, bv, hit_v);
            hit_prim = select(h, vint<W>(int32_t(b.prim[s])), hit_prim);
          }
        }
      }
    leaf_done: __attribute__((unused));
      if constexpr (!Any) {
        vtfar.storeu(tfar);
        hit_u.storeu(hu);
        hit_v.storeu(hv);
        hit_prim.storeu(reinterpret_cast<int32_t*>(prim));
      } else if (all(done | !active)) {
        return;
      }
    }
  }
};

/// Traces packets of W rays ids[base..base+W) with tracer type Tr, calling out(tracer, i, id)
/// per lane.
template <int W, TriangleTest T, bool Any, bool Stats, class Out>
RS_INLINE void trace_packets(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                             TraversalStats& st, Out&& out) {
  for (size_t base = 0; base < count; base += W) {
    const int n = int(std::min<size_t>(W, count - base));
    alignas(64) int32_t idx[W];
    for (int i = 0; i < W; ++i) idx[i] = int32_t(ids ? ids[base + std::min(i, n - 1)] : base + std::min(i, n - 1));
    PacketRays<W> p;
    vfloat<W> tfar;
    gather_packet<W, T>(bvh, rays, idx, p, tfar);
    const auto go = [&](auto tracer) {
      tfar.storeu(tracer.tfar);
      for (int i = 0; i < W; ++i) tracer.hu[i] = 0.0f, tracer.hv[i] = 0.0f, tracer.prim[i] = invalid_prim;
      tracer.run(first_lanes<W>(n));
      for (int i = 0; i < n; ++i) out(tracer, i, uint32_t(idx[i]));
      if constexpr (Stats)
        for (int i = 0; i < n; ++i) st.charge_ray(uint32_t(idx[i]), tracer.lane_cost[i]);
    };
    if (RS_UNLIKELY(p.exact)) go(PacketTracer<W, T, Any, true, Stats>{bvh, p, st});
    else go(PacketTracer<W, T, Any, false, Stats>{bvh, p, st});
    if constexpr (Stats) st.rays += uint64_t(n);
  }
}

template <int W, TriangleTest T, bool Stats>
void intersect_packets(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, const HitSoA& hits,
                       TraversalStats* stats) {
  TraversalStats st;
  if constexpr (Stats) st.per_ray = stats->per_ray;
  trace_packets<W, T, false, Stats>(bvh, rays, ids, count, st, [&](const auto& tr, int i, uint32_t id) {
    const bool hit = tr.prim[i] != invalid_prim;
    hits.t[id] = hit ? tr.tfar[i] : inf;
    hits.u[id] = tr.hu[i];
    hits.v[id] = tr.hv[i];
    hits.prim[id] = tr.prim[i];
  });
  if constexpr (Stats) *stats += st;
}

template <int W, TriangleTest T, bool Stats>
void occluded_packets(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, uint8_t* occluded,
                      TraversalStats* stats) {
  TraversalStats st;
  if constexpr (Stats) st.per_ray = stats->per_ray;
  trace_packets<W, T, true, Stats>(bvh, rays, ids, count, st, [&](const auto& tr, int i, uint32_t id) {
    occluded[id] = (movemask(tr.done) >> i) & 1;
  });
  if constexpr (Stats) *stats += st;
}

template <int W>
void intersect_stream_packet(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                             const HitSoA& hits, TraversalStats* stats) {
  const bool wt = bvh.triangle_test == TriangleTest::watertight;
  if (stats) (wt ? intersect_packets<W, TriangleTest::watertight, true> : intersect_packets<W, TriangleTest::moller, true>)(bvh, rays, ids, count, hits, stats);
  else (wt ? intersect_packets<W, TriangleTest::watertight, false> : intersect_packets<W, TriangleTest::moller, false>)(bvh, rays, ids, count, hits, stats);
}

template <int W>
void occluded_stream_packet(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                            uint8_t* occluded, TraversalStats* stats) {
  const bool wt = bvh.triangle_test == TriangleTest::watertight;
  if (stats) (wt ? occluded_packets<W, TriangleTest::watertight, true> : occluded_packets<W, TriangleTest::moller, true>)(bvh, rays, ids, count, occluded, stats);
  else (wt ? occluded_packets<W, TriangleTest::watertight, false> : occluded_packets<W, TriangleTest::moller, false>)(bvh, rays, ids, count, occluded, stats);
}

}  // namespace

void register_packet_kernels(KernelTable& t) {
  t.intersect[int(Kernel::packet8)] = intersect_stream_packet<8>;
  t.occluded[int(Kernel::packet8)] = occluded_stream_packet<8>;
#if defined(__AVX512F__)
  t.intersect[int(Kernel::packet16)] = intersect_stream_packet<16>;
  t.occluded[int(Kernel::packet16)] = occluded_stream_packet<16>;
#endif
}

}  // namespace rs::RS_ISA
