// Per-ISA TU: packet traversal of W-wide SoA ray packets (W = 8; W = 16 with AVX-512) with an
// active mask, closest and any hit. Each child box is tested for all lanes; children are
// visited in the order of the first active lane's octant; once few lanes remain on a subtree
// it is finished ray by ray with the single-ray kernel (Embree's hybrid switch).
#include "traverse/kernel_table.h"
#include "traverse/single_impl.h"

// GCC 12.2 warns about the _mm512_undefined_ps() inside its own max/gather intrinsics
// (GCC bug 105593, fixed in 12.3).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace rs::RS_ISA {

namespace {

/// At most this many active lanes: finish the subtree with single-ray traversal (measured on
/// diffuse and camera rays, see bench/traverse/RESULTS-traverse.md).
template <int W> constexpr int single_switch = W == 16 ? 3 : 2;

template <int W>
struct PacketRays {
  vfloat<W> ox, oy, oz, dx, dy, dz, rdx, rdy, rdz, tnear;
  vfloat<W> cnx, cny, cnz, cfx, cfy, cfz;  ///< fma slab offsets, as slab_offsets
  vmask<W> negx, negy, negz;
  /// Lanes with dir == 0 per axis, as TravRay1::zero_axes: there cn = cf = org and the box test
  /// takes the exact (plane - org) * inf form (packet_box_zero_axes).
  vmask<W> zerox, zeroy, zeroz;
  bool any_zero;
  // watertight setup per lane: masks selecting the axis of kx/ky/kz (== 0, == 1, else 2)
  vmask<W> kx0, kx1, ky0, ky1, kz0, kz1;
  vfloat<W> sx, sy, sz;
};

template <int W> RS_INLINE vfloat<W> sel3(vmask<W> is0, vmask<W> is1, vfloat<W> x, vfloat<W> y, vfloat<W> z) {
  return select(is0, x, select(is1, y, z));
}

template <int W> RS_INLINE PacketRays<W> make_packet(vfloat<W> ox, vfloat<W> oy, vfloat<W> oz, vfloat<W> dx,
                                                     vfloat<W> dy, vfloat<W> dz, vfloat<W> tnear) {
  using F = vfloat<W>;
  using I = vint<W>;
  PacketRays<W> p;
  p.ox = ox; p.oy = oy; p.oz = oz; p.dx = dx; p.dy = dy; p.dz = dz; p.tnear = tnear;
  p.rdx = F(1.0f) / dx; p.rdy = F(1.0f) / dy; p.rdz = F(1.0f) / dz;
  auto offsets = [](F o, F rd, F& cn, F& cf) {
    const F q = o * rd, e = vabs(q) * F(0x1p-22f);
    cn = -q - e;
    cf = -q + e;
  };
  offsets(ox, p.rdx, p.cnx, p.cfx);
  offsets(oy, p.rdy, p.cny, p.cfy);
  offsets(oz, p.rdz, p.cnz, p.cfz);
  const F zero(0.0f);
  p.zerox = dx == zero; p.zeroy = dy == zero; p.zeroz = dz == zero;
  p.any_zero = any(p.zerox | p.zeroy | p.zeroz);
  if (RS_UNLIKELY(p.any_zero)) {
    p.cnx = select(p.zerox, ox, p.cnx); p.cfx = select(p.zerox, ox, p.cfx);
    p.cny = select(p.zeroy, oy, p.cny); p.cfy = select(p.zeroy, oy, p.cfy);
    p.cnz = select(p.zeroz, oz, p.cnz); p.cfz = select(p.zeroz, oz, p.cfz);
  }
  const I sign(int32_t(0x80000000u));
  p.negx = (as_int(p.rdx) & sign) == sign;
  p.negy = (as_int(p.rdy) & sign) == sign;
  p.negz = (as_int(p.rdz) & sign) == sign;
  // same axis choice as woop_setup
  const F ax = vabs(dx), ay = vabs(dy), az = vabs(dz);
  const I kz = select((ax >= ay) & (ax >= az), I(0), select(ay >= az, I(1), I(2)));
  I kx = select(kz == I(2), I(0), kz + I(1));
  I ky = select(kx == I(2), I(0), kx + I(1));
  const F dkz = sel3<W>(kz == I(0), kz == I(1), dx, dy, dz);
  const vmask<W> swap = dkz < F(0.0f);
  const I kx2 = select(swap, ky, kx), ky2 = select(swap, kx, ky);
  p.kx0 = kx2 == I(0); p.kx1 = kx2 == I(1);
  p.ky0 = ky2 == I(0); p.ky1 = ky2 == I(1);
  p.kz0 = kz == I(0); p.kz1 = kz == I(1);
  p.sz = F(1.0f) / dkz;  // as woop_setup, so packet and single-ray tests agree bit for bit
  p.sx = sel3<W>(p.kx0, p.kx1, dx, dy, dz) * p.sz;
  p.sy = sel3<W>(p.ky0, p.ky1, dx, dy, dz) * p.sz;
  return p;
}

/// packet_box for packets with a zero direction component in some lane: those lanes' axes use
/// (plane - org) * inf, as box_hits8_zero_axes, so that the axis still culls.
template <int W>
RS_NOINLINE vmask<W> packet_box_zero_axes(const Bvh8Node& n, int c, const PacketRays<W>& p, vfloat<W> tfar,
                                          vmask<W> active, vfloat<W>& tn) {
  using F = vfloat<W>;
  const F lx(n.lo_x[c]), hx(n.hi_x[c]), ly(n.lo_y[c]), hy(n.hi_y[c]), lz(n.lo_z[c]), hz(n.hi_z[c]);
  const auto slab = [](F plane, F rd, F cofs, vmask<W> z) { return select(z, (plane - cofs) * rd, fmadd(plane, rd, cofs)); };
  const F tnx = slab(select(p.negx, hx, lx), p.rdx, p.cnx, p.zerox), tfx = slab(select(p.negx, lx, hx), p.rdx, p.cfx, p.zerox);
  const F tny = slab(select(p.negy, hy, ly), p.rdy, p.cny, p.zeroy), tfy = slab(select(p.negy, ly, hy), p.rdy, p.cfy, p.zeroy);
  const F tnz = slab(select(p.negz, hz, lz), p.rdz, p.cnz, p.zeroz), tfz = slab(select(p.negz, lz, hz), p.rdz, p.cfz, p.zeroz);
  tn = vmax(tnx, vmax(tny, vmax(tnz, p.tnear)));
  const F tf = vmin(tfx, vmin(tfy, vmin(tfz, tfar)));
  return active & (tn * F(box_round_down) <= tf * F(box_round_up));
}

/// Lanes of `active` whose padded slab interval of child c overlaps [tnear, tfar]; tn gets the
/// entry distances. Same one-fma slab test and NaN rule as box_hits8.
template <int W>
RS_INLINE vmask<W> packet_box(const Bvh8Node& n, int c, const PacketRays<W>& p, vfloat<W> tfar, vmask<W> active,
                              vfloat<W>& tn) {
  using F = vfloat<W>;
  if (RS_UNLIKELY(p.any_zero)) return packet_box_zero_axes(n, c, p, tfar, active, tn);
  const F lx(n.lo_x[c]), hx(n.hi_x[c]), ly(n.lo_y[c]), hy(n.hi_y[c]), lz(n.lo_z[c]), hz(n.hi_z[c]);
  const F tnx = fmadd(select(p.negx, hx, lx), p.rdx, p.cnx), tfx = fmadd(select(p.negx, lx, hx), p.rdx, p.cfx);
  const F tny = fmadd(select(p.negy, hy, ly), p.rdy, p.cny), tfy = fmadd(select(p.negy, ly, hy), p.rdy, p.cfy);
  const F tnz = fmadd(select(p.negz, hz, lz), p.rdz, p.cnz), tfz = fmadd(select(p.negz, lz, hz), p.rdz, p.cfz);
  tn = vmax(tnx, vmax(tny, vmax(tnz, p.tnear)));
  const F tf = vmin(tfx, vmin(tfy, vmin(tfz, tfar)));
  return active & (tn * F(box_round_down) <= tf * F(box_round_up));
}

/// Watertight test of all lanes against triangle s of block b (same formulas as intersect_tri8).
template <int W>
RS_INLINE vmask<W> packet_tri(const TriBlock4& b, int s, const PacketRays<W>& p, vfloat<W> tfar, vmask<W> active,
                              vfloat<W>& t, vfloat<W>& bu, vfloat<W>& bv) {
  using F = vfloat<W>;
  const F a0 = F(b.v0x[s]) - p.ox, a1 = F(b.v0y[s]) - p.oy, a2 = F(b.v0z[s]) - p.oz;
  const F b0 = F(b.v1x[s]) - p.ox, b1 = F(b.v1y[s]) - p.oy, b2 = F(b.v1z[s]) - p.oz;
  const F c0 = F(b.v2x[s]) - p.ox, c1 = F(b.v2y[s]) - p.oy, c2 = F(b.v2z[s]) - p.oz;
  const F a_kz = sel3<W>(p.kz0, p.kz1, a0, a1, a2), b_kz = sel3<W>(p.kz0, p.kz1, b0, b1, b2),
          c_kz = sel3<W>(p.kz0, p.kz1, c0, c1, c2);
  const F ax = fnmadd(p.sx, a_kz, sel3<W>(p.kx0, p.kx1, a0, a1, a2)), ay = fnmadd(p.sy, a_kz, sel3<W>(p.ky0, p.ky1, a0, a1, a2));
  const F bx = fnmadd(p.sx, b_kz, sel3<W>(p.kx0, p.kx1, b0, b1, b2)), by = fnmadd(p.sy, b_kz, sel3<W>(p.ky0, p.ky1, b0, b1, b2));
  const F cx = fnmadd(p.sx, c_kz, sel3<W>(p.kx0, p.kx1, c0, c1, c2)), cy = fnmadd(p.sy, c_kz, sel3<W>(p.ky0, p.ky1, c0, c1, c2));
  F u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
  const F zero(0.0f);
  if (uint32_t z = movemask(active & ((u == zero) | (v == zero) | (w == zero))); RS_UNLIKELY(z)) {
    alignas(64) float f[9][W];
    ax.storeu(f[0]); ay.storeu(f[1]); bx.storeu(f[2]); by.storeu(f[3]); cx.storeu(f[4]); cy.storeu(f[5]);
    u.storeu(f[6]); v.storeu(f[7]); w.storeu(f[8]);
    for (; z; z &= z - 1) {
      int i = __builtin_ctz(z);
      woop_edges_double(f[0][i], f[1][i], f[2][i], f[3][i], f[4][i], f[5][i], f[6][i], f[7][i], f[8][i]);
    }
    u = F::loadu(f[6]); v = F::loadu(f[7]); w = F::loadu(f[8]);
  }
  const F det = u + v + w;
  const vmask<W> cand = active & ((vmin(vmin(u, v), w) >= zero) | (vmax(vmax(u, v), w) <= zero)) & (det != zero);
  if (none(cand)) return cand;
  // t from the plane (plane_distance), world-space vertices
  {
    const F va[3] = {F(b.v0x[s]), F(b.v0y[s]), F(b.v0z[s])}, vb[3] = {F(b.v1x[s]), F(b.v1y[s]), F(b.v1z[s])},
            vc[3] = {F(b.v2x[s]), F(b.v2y[s]), F(b.v2z[s])}, o[3] = {p.ox, p.oy, p.oz}, d[3] = {p.dx, p.dy, p.dz};
    vmask<W> redo;
    t = plane_distance(va, vb, vc, o, d, redo);
    if (const uint32_t m = movemask(redo & cand); RS_UNLIKELY(m)) plane_distance_redo(t, m, va, vb, vc, o, d);
  }
  bu = v / det;
  bv = w / det;
  return cand & (t >= p.tnear) & (t <= tfar);
}

template <int W, bool Any, bool Stats>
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

  PacketTracer(const Bvh8& b, const PacketRays<W>& rays, TraversalStats& s) : bvh(b), p(rays), st(s) {}

  /// Finishes the subtree at ref for each lane of m with the single-ray kernel.
  RS_NOINLINE void single_lanes(NodeRef ref, uint32_t m) {
    for (; m; m &= m - 1) {
      const int i = __builtin_ctz(m);
      Ray ray;
      ray.org = {lane(p.ox, i), lane(p.oy, i), lane(p.oz, i)};
      ray.dir = {lane(p.dx, i), lane(p.dy, i), lane(p.dz, i)};
      ray.tnear = lane(p.tnear, i);
      const TravRay1 r = make_trav_ray1(ray);
      Hit h;
      h.prim = invalid_prim;
      const bool occ = traverse1<Any, Stats>(bvh, r, ref, tfar[i], h, st);
      if constexpr (Any) {
        if (occ) done = done | M::from_bits(1u << i);
      } else if (h.prim != invalid_prim) {
        hu[i] = h.u; hv[i] = h.v; prim[i] = h.prim;
      }
    }
  }

  void run(M active) {
    alignas(64) NodeRef stack_ref[cap];
    alignas(64) float stack_dist[cap][W];
    int sp = 0;
    stack_ref[0] = make_inner_ref(0);
    select(active, p.tnear, F(inf)).storeu(stack_dist[0]);
    sp = 1;
    const uint32_t octant = [&] {
      const int i = __builtin_ctz(movemask(active));
      return uint32_t(lane(p.negx, i)) | uint32_t(lane(p.negy, i)) << 1 | uint32_t(lane(p.negz, i)) << 2;
    }();
    while (sp > 0) {
      --sp;
      const NodeRef ref = stack_ref[sp];
      F vtfar = F::loadu(tfar);
      if constexpr (Any) active = andnot(done, active);
      const M m = active & (F::loadu(stack_dist[sp]) <= vtfar);
      if (none(m)) continue;
      if (popcount(m) <= single_switch<W>) {
        single_lanes(ref, movemask(m));
        if constexpr (Any) if (all(done | !active)) return;
        continue;
      }
      if (is_inner(ref)) {
        // test the 8 children; push hits far to near so the nearest is popped next
        const Bvh8Node& n = bvh.nodes[node_index(ref)];
        if constexpr (Stats) st.node_visits += popcount(m);
        const uint32_t order = n.order[octant];
        for (int j = 7; j >= 0; --j) {
          const int c = (order >> (4 * j)) & 7;
          if (n.child[c] == bvh8_empty) continue;
          F tn;
          const M hit = packet_box<W>(n, c, p, vtfar, m, tn);
          if (none(hit)) continue;
          RS_CHECK(sp < cap, "BVH8 deeper than the packet traversal stack");
          stack_ref[sp] = n.child[c];
          select(hit, tn, F(inf)).storeu(stack_dist[sp]);
          ++sp;
        }
        continue;
      }
      if (!is_leaf(ref)) continue;
      // intersect the leaf triangle by triangle, all lanes at once
      if constexpr (Stats) st.leaf_visits += popcount(m);
      F hit_u = F::loadu(hu), hit_v = F::loadu(hv);
      vint<W> hit_prim = vint<W>::loadu(reinterpret_cast<const int32_t*>(prim));
      M lanes = m;
      for (uint32_t bi = 0; bi < leaf_block_count(ref); ++bi) {
        const TriBlock4& b = bvh.blocks[leaf_first_block(ref) + bi];
        for (int s = 0; s < 4; ++s) {
          if (b.prim[s] == invalid_prim) continue;
          if constexpr (Stats) st.tri_tests += popcount(lanes);
          F t, bu, bv;
          const M h = packet_tri<W>(b, s, p, vtfar, lanes, t, bu, bv);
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

/// Loads up to W rays of a stream (tail lanes repeat the first id and are masked off).
template <int W>
RS_INLINE PacketRays<W> gather_packet(const RaySoA& rays, const int32_t* idx, vfloat<W>& tfar) {
  using F = vfloat<W>;
  const vint<W> i = vint<W>::loadu(idx);
  tfar = gather(rays.tfar, i);
  return make_packet<W>(gather(rays.org_x, i), gather(rays.org_y, i), gather(rays.org_z, i), gather(rays.dir_x, i),
                        gather(rays.dir_y, i), gather(rays.dir_z, i), F(gather(rays.tnear, i)));
}

template <int W, bool Stats>
void intersect_packets(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, const HitSoA& hits,
                       TraversalStats* stats) {
  TraversalStats st;
  for (size_t base = 0; base < count; base += W) {
    const int n = int(std::min<size_t>(W, count - base));
    alignas(64) int32_t idx[W];
    for (int i = 0; i < W; ++i) idx[i] = int32_t(ids ? ids[base + std::min(i, n - 1)] : base + std::min(i, n - 1));
    vfloat<W> tfar;
    const PacketRays<W> p = gather_packet<W>(rays, idx, tfar);
    PacketTracer<W, false, Stats> tr{bvh, p, st};
    tfar.storeu(tr.tfar);
    for (int i = 0; i < W; ++i) { tr.hu[i] = 0.0f; tr.hv[i] = 0.0f; tr.prim[i] = invalid_prim; }
    tr.run(first_lanes<W>(n));
    for (int i = 0; i < n; ++i) {
      const uint32_t id = uint32_t(idx[i]);
      const bool hit = tr.prim[i] != invalid_prim;
      hits.t[id] = hit ? tr.tfar[i] : inf;
      hits.u[id] = tr.hu[i];
      hits.v[id] = tr.hv[i];
      hits.prim[id] = tr.prim[i];
    }
    if constexpr (Stats) st.rays += uint64_t(n);
  }
  if constexpr (Stats) *stats += st;
}

template <int W, bool Stats>
void occluded_packets(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count, uint8_t* occluded,
                      TraversalStats* stats) {
  TraversalStats st;
  for (size_t base = 0; base < count; base += W) {
    const int n = int(std::min<size_t>(W, count - base));
    alignas(64) int32_t idx[W];
    for (int i = 0; i < W; ++i) idx[i] = int32_t(ids ? ids[base + std::min(i, n - 1)] : base + std::min(i, n - 1));
    vfloat<W> tfar;
    const PacketRays<W> p = gather_packet<W>(rays, idx, tfar);
    PacketTracer<W, true, Stats> tr{bvh, p, st};
    tfar.storeu(tr.tfar);
    tr.run(first_lanes<W>(n));
    const uint32_t bits = movemask(tr.done);
    for (int i = 0; i < n; ++i) occluded[uint32_t(idx[i])] = (bits >> i) & 1;
    if constexpr (Stats) st.rays += uint64_t(n);
  }
  if constexpr (Stats) *stats += st;
}

template <int W>
void intersect_stream_packet(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                             const HitSoA& hits, TraversalStats* stats) {
  if (stats) intersect_packets<W, true>(bvh, rays, ids, count, hits, stats);
  else intersect_packets<W, false>(bvh, rays, ids, count, hits, stats);
}

template <int W>
void occluded_stream_packet(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                            uint8_t* occluded, TraversalStats* stats) {
  if (stats) occluded_packets<W, true>(bvh, rays, ids, count, occluded, stats);
  else occluded_packets<W, false>(bvh, rays, ids, count, occluded, stats);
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
