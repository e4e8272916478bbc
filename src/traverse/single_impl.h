// Single-ray BVH8 traversal, closest and any hit: all 8 child boxes per step with 8-wide ops,
// near planes picked from the direction signs; closest hit pushes the hit children far-to-near
// in the node's order[octant] permutation (tinybvh's BVH8_CPU idea) with one compress, so the
// nearest is on top; any hit visits them largest box first (slot order). Hit children are
// prefetched. Leaves tested 8 triangles (two TriBlock4) at a time, watertight. Per-ISA TUs only.
#pragma once
#include "bvh/bvh8.h"
#include "core/error.h"
#include "simd/vtypes.h"
#include "traverse/traverse.h"
#include "traverse/watertight.h"

namespace rs::RS_ISA {

/// Traversal stack entries (node, entry distance); 7 pushes per level, so 64 levels deep.
constexpr int single_stack_size = 7 * 64;

/// A ray prepared for traversal: reciprocal direction and the fma offsets of the box test
/// (slab_offsets), byte offsets of the near planes inside Bvh8Node, and the watertight setup.
struct TravRay1 {
  vfloat8 rdir_x, rdir_y, rdir_z;
  vfloat8 cnear_x, cnear_y, cnear_z, cfar_x, cfar_y, cfar_z;
  vfloat8 org_kx, org_ky, org_kz;
  uint32_t near_x, near_y, near_z;
  uint32_t octant;
  WoopSetup w;
  float tnear;
  /// Bit a set: dir[a] == 0. Then cnear/cfar of axis a hold the origin and the box test uses
  /// (plane - org) * inf, which is -inf / +inf / NaN (ignored) as the origin lies inside, outside
  /// or on the plane. The fma form cannot express that: plane * inf - org * inf is NaN or inf by
  /// the signs alone, which ignored the axis and let axis-aligned rays enter every box along
  /// their line (thousands of nodes per ray on a closed sphere).
  uint32_t zero_axes;
  float dir_k[3];  ///< dir in the order kx, ky, kz, for plane_distance_exact
};

/// Offsets c for the one-fma slab distance t = fma(plane, rdir, c) ~ (plane - org) * rdir.
/// Unlike (plane - org) * rdir, the fma form has an absolute error of up to 2 ulps of
/// |org * rdir| (from rounding org * rdir); moving c by 4 ulps of it, outwards (down for near
/// planes, up for far planes), keeps the test conservative; the 3-ulp scaling in box_hits8
/// covers the relative error. Axes with rdir = inf use the exact form instead (TravRay1::zero_axes).
RS_INLINE void slab_offsets(float org, float rdir, vfloat8& cnear, vfloat8& cfar) {
  const float q = org * rdir;
  const float e = std::fabs(q) * 0x1p-22f;
  cnear = -q - e;
  cfar = -q + e;
}

RS_INLINE TravRay1 make_trav_ray1(const Ray& ray) {
  TravRay1 r;
  // 1/0 = +-inf on purpose: the box test's NaN-aware max/min (see box_hits8) then treats an
  // origin exactly on a slab plane as inside, instead of Embree's tiny-epsilon direction
  // that would reject a ray running inside the plane of a box face.
  // one vector division for the three reciprocals (IEEE-exact, the same as three scalar ones)
  alignas(16) float rcp[4];
  _mm_store_ps(rcp, _mm_div_ps(_mm_set1_ps(1.0f), _mm_setr_ps(ray.dir.x, ray.dir.y, ray.dir.z, 1.0f)));
  Vec3 rd{rcp[0], rcp[1], rcp[2]};
  r.rdir_x = rd.x; r.rdir_y = rd.y; r.rdir_z = rd.z;
  slab_offsets(ray.org.x, rd.x, r.cnear_x, r.cfar_x);
  slab_offsets(ray.org.y, rd.y, r.cnear_y, r.cfar_y);
  slab_offsets(ray.org.z, rd.z, r.cnear_z, r.cfar_z);
  r.zero_axes = 0;
  vfloat8* cn[3] = {&r.cnear_x, &r.cnear_y, &r.cnear_z};
  vfloat8* cf[3] = {&r.cfar_x, &r.cfar_y, &r.cfar_z};
  for (int a = 0; a < 3; ++a)
    if (ray.dir[a] == 0.0f) {
      r.zero_axes |= 1u << a;
      *cn[a] = *cf[a] = vfloat8(ray.org[a]);
    }
  bool nx = std::signbit(rd.x), ny = std::signbit(rd.y), nz = std::signbit(rd.z);
  r.near_x = nx ? 32u : 0u;
  r.near_y = ny ? 96u : 64u;
  r.near_z = nz ? 160u : 128u;
  r.octant = uint32_t(nx) | uint32_t(ny) << 1 | uint32_t(nz) << 2;
  r.w = woop_setup(ray.dir);
  r.org_kx = ray.org[r.w.kx]; r.org_ky = ray.org[r.w.ky]; r.org_kz = ray.org[r.w.kz];
  r.dir_k[0] = ray.dir[r.w.kx]; r.dir_k[1] = ray.dir[r.w.ky]; r.dir_k[2] = ray.dir[r.w.kz];
  r.tnear = ray.tnear;
  return r;
}

RS_INLINE vfloat8 node_plane(const Bvh8Node& n, uint32_t byte_offset) {
  return vfloat8::load(reinterpret_cast<const float*>(reinterpret_cast<const char*>(&n) + byte_offset));
}

/// Bits of the children whose (padded) slab interval overlaps [tnear, tfar]; tn gets their
/// entry distances. _mm256_max_ps/min_ps return the second operand when the first is NaN:
/// a slab axis giving NaN (direction 0 along it, rdir = inf) is thereby ignored.
RS_NOINLINE inline uint32_t box_hits8_zero_axes(const Bvh8Node& n, const TravRay1& r, float tnear, float tfar,
                                                vfloat8& tn) {
  const auto slab = [&](uint32_t off, vfloat8 rdir, vfloat8 c, int axis) {
    return (r.zero_axes >> axis & 1u) ? (node_plane(n, off) - c) * rdir : fmadd(node_plane(n, off), rdir, c);
  };
  const vfloat8 tnx = slab(r.near_x, r.rdir_x, r.cnear_x, 0), tfx = slab(r.near_x ^ 32u, r.rdir_x, r.cfar_x, 0);
  const vfloat8 tny = slab(r.near_y, r.rdir_y, r.cnear_y, 1), tfy = slab(r.near_y ^ 32u, r.rdir_y, r.cfar_y, 1);
  const vfloat8 tnz = slab(r.near_z, r.rdir_z, r.cnear_z, 2), tfz = slab(r.near_z ^ 32u, r.rdir_z, r.cfar_z, 2);
  tn = vmax(tnx, vmax(tny, vmax(tnz, vfloat8(tnear))));
  const vfloat8 tf = vmin(tfx, vmin(tfy, vmin(tfz, vfloat8(tfar))));
  return movemask(tn * vfloat8(box_round_down) <= tf * vfloat8(box_round_up));
}

RS_INLINE uint32_t box_hits8(const Bvh8Node& n, const TravRay1& r, float tnear, float tfar, vfloat8& tn) {
  if (RS_UNLIKELY(r.zero_axes)) return box_hits8_zero_axes(n, r, tnear, tfar, tn);
  const vfloat8 tnx = fmadd(node_plane(n, r.near_x), r.rdir_x, r.cnear_x);
  const vfloat8 tny = fmadd(node_plane(n, r.near_y), r.rdir_y, r.cnear_y);
  const vfloat8 tnz = fmadd(node_plane(n, r.near_z), r.rdir_z, r.cnear_z);
  const vfloat8 tfx = fmadd(node_plane(n, r.near_x ^ 32u), r.rdir_x, r.cfar_x);
  const vfloat8 tfy = fmadd(node_plane(n, r.near_y ^ 32u), r.rdir_y, r.cfar_y);
  const vfloat8 tfz = fmadd(node_plane(n, r.near_z ^ 32u), r.rdir_z, r.cfar_z);
  tn = vmax(tnx, vmax(tny, vmax(tnz, vfloat8(tnear))));
  const vfloat8 tf = vmin(tfx, vmin(tfy, vmin(tfz, vfloat8(tfar))));
#if defined(RS_ISA_avx512)
  return _mm256_cmp_ps_mask(tn * vfloat8(box_round_down), tf * vfloat8(box_round_up), _CMP_LE_OQ);
#else
  return movemask(tn * vfloat8(box_round_down) <= tf * vfloat8(box_round_up));
#endif
}

/// Lane i of the result = child slot of nibble 7 - i of `order`: far-to-near.
RS_INLINE vint8 far_to_near(uint32_t order) {
  return _mm256_and_si256(_mm256_srlv_epi32(_mm256_set1_epi32(int(order)), _mm256_setr_epi32(28, 24, 20, 16, 12, 8, 4, 0)),
                          _mm256_set1_epi32(7));
}

/// Packs the slots of `perm` whose child bit is set in `bits`, keeping perm's order.
RS_INLINE vint8 compress_slots(vint8 perm, uint32_t bits) {
  // The hit bits in permuted order: bit i = bits bit perm[i].
  const vint8 lane_bit = _mm256_sllv_epi32(_mm256_set1_epi32(1), perm);
  const vmask8 hit_p(_mm256_cmpeq_epi32(_mm256_and_si256(lane_bit, _mm256_set1_epi32(int(bits))), lane_bit));
#if defined(RS_ISA_avx512)
  // Register-form compress: the memory form is microcoded and slow on Zen 4.
  return _mm256_maskz_compress_epi32(__mmask8(movemask(hit_p)), perm);
#else
  return _mm256_permutevar8x32_epi32(perm, compress_permutation8(movemask(hit_p)));
#endif
}

/// 4 floats of each block in the two halves; for a lone block (Pair = false) one broadcast.
template <bool Pair>
RS_INLINE vfloat8 load_pair(const float* lo, const float* hi) {
  if constexpr (Pair) return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(lo)), _mm_load_ps(hi), 1);
  else return _mm256_broadcast_ps(reinterpret_cast<const __m128*>(lo));
}

/// Result of the watertight test on 8 triangles: hit bits plus per-lane t and edge values.
struct Tri8Result {
  uint32_t bits;
  vfloat8 t, v, w, det;
};

/// Watertight test (Woop et al. 2013) of one ray against the 4 + 4 triangles of blocks b0, b1
/// (b1 may alias b0; only lanes in `valid` count). Hit iff inside all three edges (ties on an
/// edge resolved in double) and tnear <= t <= tfar. Needs -ffp-contract=off: U of a shared
/// edge must come out exactly negated in the neighbouring triangle.
template <bool Pair>
RS_INLINE Tri8Result intersect_tri8(const TriBlock4& b0, const TriBlock4& b1, uint32_t valid, const TravRay1& r,
                                    float tnear, float tfar) {
  const float* p0 = b0.v0x;
  const float* p1 = b1.v0x;
  auto comp = [&](int vtx, int axis) { return load_pair<Pair>(p0 + (vtx * 3 + axis) * 4, p1 + (vtx * 3 + axis) * 4); };
  const vfloat8 sx(r.w.sx), sy(r.w.sy), sz(r.w.sz);
  const vfloat8 a_kz = comp(0, r.w.kz) - r.org_kz, b_kz = comp(1, r.w.kz) - r.org_kz, c_kz = comp(2, r.w.kz) - r.org_kz;
  // The shear may use fma: it maps each vertex the same way in every triangle, so shared
  // vertices stay bit-identical. Only the edge functions below must avoid fma.
  const vfloat8 ax = fnmadd(sx, a_kz, comp(0, r.w.kx) - r.org_kx), ay = fnmadd(sy, a_kz, comp(0, r.w.ky) - r.org_ky);
  const vfloat8 bx = fnmadd(sx, b_kz, comp(1, r.w.kx) - r.org_kx), by = fnmadd(sy, b_kz, comp(1, r.w.ky) - r.org_ky);
  const vfloat8 cx = fnmadd(sx, c_kz, comp(2, r.w.kx) - r.org_kx), cy = fnmadd(sy, c_kz, comp(2, r.w.ky) - r.org_ky);
  vfloat8 u = cx * by - cy * bx;
  vfloat8 v = ax * cy - ay * cx;
  vfloat8 w = bx * ay - by * ax;
  const vfloat8 zero(0.0f);
  if (uint32_t z = movemask((u == zero) | (v == zero) | (w == zero)) & valid; RS_UNLIKELY(z)) {
    alignas(32) float f[9][8];
    ax.store(f[0]); ay.store(f[1]); bx.store(f[2]); by.store(f[3]); cx.store(f[4]); cy.store(f[5]);
    u.store(f[6]); v.store(f[7]); w.store(f[8]);
    for (; z; z &= z - 1) {
      int i = __builtin_ctz(z);
      woop_edges_double(f[0][i], f[1][i], f[2][i], f[3][i], f[4][i], f[5][i], f[6][i], f[7][i], f[8][i]);
    }
    u = vfloat8::load(f[6]); v = vfloat8::load(f[7]); w = vfloat8::load(f[8]);
  }
  const vfloat8 det = u + v + w;
  const vmask8 inside = ((vmin(vmin(u, v), w) >= zero) | (vmax(vmax(u, v), w) <= zero)) & (det != zero);
  // Most tests end here: t (and its division) only for rays through the triangle's prism.
  const uint32_t cand = movemask(inside) & valid;
  if (cand == 0) return {0, det, v, w, det};
  // t from the plane (plane_distance), in the ray's permuted frame where d = d_kz * (sx, sy, 1)
  const vfloat8 va[3] = {comp(0, r.w.kx), comp(0, r.w.ky), comp(0, r.w.kz)};
  const vfloat8 vb[3] = {comp(1, r.w.kx), comp(1, r.w.ky), comp(1, r.w.kz)};
  const vfloat8 vc[3] = {comp(2, r.w.kx), comp(2, r.w.ky), comp(2, r.w.kz)};
  const vfloat8 o[3] = {r.org_kx, r.org_ky, r.org_kz}, d[3] = {sx, sy, vfloat8(1.0f)};
  vmask8 redo;
  vfloat8 t = plane_distance(va, vb, vc, o, d, redo) * sz;
  if (const uint32_t m = movemask(redo) & cand; RS_UNLIKELY(m)) {
    const vfloat8 dk[3] = {vfloat8(r.dir_k[0]), vfloat8(r.dir_k[1]), vfloat8(r.dir_k[2])};  // unsheared
    plane_distance_redo(t, m, va, vb, vc, o, dk);
  }
  const vmask8 ok = (t >= vfloat8(tnear)) & (t <= vfloat8(tfar));
  return {movemask(ok) & cand, t, v, w, det};
}

/// Valid-slot bits of blocks b0, b1 (lanes 4..7 only when b1 is a distinct block).
template <bool Pair>
RS_INLINE uint32_t valid_slots(const TriBlock4& b0, const TriBlock4& b1) {
  const vint8 prim = _mm256_castps_si256(load_pair<Pair>(reinterpret_cast<const float*>(b0.prim),
                                                          reinterpret_cast<const float*>(b1.prim)));
  return movemask(prim != vint8(int32_t(invalid_prim))) & (Pair ? 0xFFu : 0x0Fu);
}

/// Prefetches the node or the first two leaf blocks of child reference r: the loop is bound
/// by cache misses, and the children pushed now are mostly visited later, so their loads
/// overlap with the work on the nearest child's subtree.
RS_INLINE void prefetch_child(const Bvh8Node* nodes, const TriBlock4* blocks, NodeRef r) {
  if (is_inner(r)) {
    const char* p = reinterpret_cast<const char*>(nodes + node_index(r));
    _mm_prefetch(p, _MM_HINT_T0);
    _mm_prefetch(p + 64, _MM_HINT_T0);
    _mm_prefetch(p + 128, _MM_HINT_T0);
    _mm_prefetch(p + 192, _MM_HINT_T0);
  } else if (r != bvh8_empty) {
    // a 160-byte block at a 32-byte offset spans 3 cache lines: its first, +64 and last byte
    const TriBlock4* b = blocks + leaf_first_block(r);
    const uint32_t nb = leaf_block_count(r) > 1 ? 2 : 1;
    for (uint32_t k = 0; k < nb; ++k) {
      const char* p = reinterpret_cast<const char*>(b + k);
      _mm_prefetch(p, _MM_HINT_T0);
      _mm_prefetch(p + 64, _MM_HINT_T0);
      _mm_prefetch(p + sizeof(TriBlock4) - 1, _MM_HINT_T0);
    }
  }
}

/// Traverses the subtree at `root` for one ray. Closest hit (Any = false): shrinks tfar and
/// fills hit; returns false. Any hit: returns true at the first hit in [tnear, tfar].
template <bool Any, bool Stats>
RS_INLINE bool traverse1(const Bvh8& bvh, const TravRay1& r, NodeRef root, float& tfar, Hit& hit,
                         TraversalStats& st) {
  alignas(32) NodeRef stack_ref[single_stack_size + 8];
  alignas(32) float stack_dist[single_stack_size + 8];
  const Bvh8Node* nodes = bvh.nodes.data();
  const TriBlock4* blocks = bvh.blocks.data();
  const float tnear = r.tnear;
  float hit_v = 0.0f, hit_w = 0.0f, hit_det = 1.0f;
  uint32_t hit_prim = invalid_prim;
  stack_ref[0] = root;
  stack_dist[0] = tnear;
  int sp = 1;
  while (sp > 0) {
    // pop; entries farther than the closest hit so far are culled
    --sp;
    NodeRef ref = stack_ref[sp];
    if constexpr (!Any)
      if (stack_dist[sp] > tfar) continue;  // any hit: tfar never shrinks, nothing to cull

    // descend inner nodes, nearest child first
    while (is_inner(ref)) {
      const Bvh8Node& n = nodes[node_index(ref)];
      if constexpr (Stats) ++st.node_visits;
      vfloat8 tn;
      const uint32_t bits = box_hits8(n, r, tnear, tfar, tn);
      if (bits == 0) goto next;
      if ((bits & (bits - 1)) == 0) {
        ref = n.child[__builtin_ctz(bits)];
        continue;
      }
      for (uint32_t m = bits; m; m &= m - 1) prefetch_child(nodes, blocks, n.child[__builtin_ctz(m)]);
      if constexpr (Any) {
        // any hit: no distances to keep (tfar never shrinks). Hit children pushed in slot
        // order, so the last slot is visited first: the builder sorts slots by increasing box
        // area, so the largest box (the likeliest occluder) comes first. Near-to-far order
        // was 1.6-3x slower on rays from surfaces inside rooms (sponza, breakfast-room):
        // the near boxes hold the clutter around the origin, the far ones the walls.
        RS_CHECK(sp + 8 <= single_stack_size, "BVH8 deeper than the traversal stack");
        const vint8 child = vint8::load(reinterpret_cast<const int32_t*>(n.child));
#if defined(RS_ISA_avx512)
        const vint8 packed = _mm256_maskz_compress_epi32(__mmask8(bits), child);
#else
        const vint8 packed = _mm256_permutevar8x32_epi32(child, compress_permutation8(bits));
#endif
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(stack_ref + sp), packed);
        sp += __builtin_popcount(bits) - 1;
        ref = stack_ref[sp];
        continue;
      }
      if (__builtin_popcount(bits) == 2) {
        // two children: compare their distances, push the far one (cheaper than the compress)
        alignas(32) float d[8];
        tn.store(d);
        const int c0 = __builtin_ctz(bits), c1 = __builtin_ctz(bits & (bits - 1));
        const bool swap = d[c1] < d[c0];
        const int near = swap ? c1 : c0, far = swap ? c0 : c1;
        RS_CHECK(sp + 8 <= single_stack_size, "BVH8 deeper than the traversal stack");
        stack_ref[sp] = n.child[far];
        stack_dist[sp] = d[far];
        ++sp;
        ref = n.child[near];
        continue;
      }
      const vint8 slots = compress_slots(far_to_near(n.order[r.octant]), bits);
      const int count = __builtin_popcount(bits);
      RS_CHECK(sp + 8 <= single_stack_size, "BVH8 deeper than the traversal stack");
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(stack_ref + sp),
                          _mm256_permutevar8x32_epi32(vint8::load(reinterpret_cast<const int32_t*>(n.child)), slots));
      _mm256_storeu_ps(stack_dist + sp, _mm256_permutevar8x32_ps(tn, slots));
      sp += count - 1;
      ref = stack_ref[sp];
    }
    if (ref == bvh8_empty) continue;

    // intersect the leaf, two blocks at a time
    {
      if constexpr (Stats) ++st.leaf_visits;
      const uint32_t first = leaf_first_block(ref), count = leaf_block_count(ref);
      for (uint32_t b = 0; b < count; b += 2) {
        const bool pair = b + 1 < count;
        const TriBlock4& b0 = blocks[first + b];
        const TriBlock4& b1 = pair ? blocks[first + b + 1] : b0;
        const uint32_t valid = pair ? valid_slots<true>(b0, b1) : valid_slots<false>(b0, b1);
        if constexpr (Stats) st.tri_tests += __builtin_popcount(valid);
        const Tri8Result res =
            pair ? intersect_tri8<true>(b0, b1, valid, r, tnear, tfar) : intersect_tri8<false>(b0, b1, valid, r, tnear, tfar);
        if (res.bits == 0) continue;
        if constexpr (Any) return true;
        const vfloat8 tm = select(vmask8::from_bits(res.bits), res.t, vfloat8(inf));
        const float tmin = reduce_min(tm);
        const int lane = __builtin_ctz(movemask(tm == vfloat8(tmin)));
        // barycentrics divided once, after the loop (a closer hit may replace this one)
        alignas(32) float f[3][8];
        res.v.store(f[0]); res.w.store(f[1]); res.det.store(f[2]);
        tfar = tmin;
        hit_v = f[0][lane];
        hit_w = f[1][lane];
        hit_det = f[2][lane];
        hit_prim = (lane < 4 ? b0 : b1).prim[lane & 3];
      }
    }
  next:;
  }
  if constexpr (!Any)
    if (hit_prim != invalid_prim) {
      hit.t = tfar;
      hit.u = hit_v / hit_det;
      hit.v = hit_w / hit_det;
      hit.prim = hit_prim;
    }
  return false;
}

}  // namespace rs::RS_ISA
