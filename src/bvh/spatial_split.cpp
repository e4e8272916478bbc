#include "bvh/spatial_split.h"
#include <algorithm>
#include <cmath>
#include <vector>
#include "core/ray.h"

namespace rs::bvh_detail {
namespace {

constexpr int spatial_bins = 16;  // Embree uses 16 spatial bins too

/// Splits the part of triangle t inside box at x[axis] = pos into the bounds of its left and
/// right pieces (Embree's TriangleSplitter): vertices go to their side, edge crossings to
/// both, each widened by a relative 2^-20 against rounding, then clipped to box. A piece
/// that does not exist comes back empty. box by value: find_spatial passes its rest as box
/// and as right; by reference, resetting right emptied box before the clip (the left pieces
/// shrank to slivers at the plane and spatial splits were mis-costed).
struct Tri {
  alignas(16) float v[3][4];
  Tri(const TriangleMesh& mesh, uint32_t t) {
    for (int k = 0; k < 3; ++k) {
      Vec3 p = mesh.vertex(t, k);
      v[k][0] = p.x, v[k][1] = p.y, v[k][2] = p.z, v[k][3] = 0.0f;
    }
  }
};

void split_triangle(const Tri& tri, int axis, float pos, const Box4 box, Box4& left, Box4& right) {
  const float (&v)[3][4] = tri.v;
  left = Box4{};
  right = Box4{};
  for (int k = 0; k < 3; ++k) {
    const float* a = v[k];
    const float* b = v[(k + 1) % 3];
    const __m128 pa = _mm_load_ps(a);
    if (a[axis] <= pos) left.extend(pa);
    if (a[axis] >= pos) right.extend(pa);
    if ((a[axis] < pos && b[axis] > pos) || (a[axis] > pos && b[axis] < pos)) {
      const float f = (pos - a[axis]) / (b[axis] - a[axis]);
      const __m128 pb = _mm_load_ps(b);
      __m128 q = _mm_add_ps(pa, _mm_mul_ps(_mm_set1_ps(f), _mm_sub_ps(pb, pa)));
      const __m128 abs_q = _mm_max_ps(q, _mm_sub_ps(_mm_setzero_ps(), q));
      const __m128 pad = _mm_add_ps(_mm_mul_ps(abs_q, _mm_set1_ps(0x1p-20f)), _mm_set1_ps(1e-37f));
      Box4 qb{_mm_sub_ps(q, pad), _mm_add_ps(q, pad)};
      left.extend(qb);
      right.extend(qb);
    }
  }
  left.lo = _mm_max_ps(left.lo, box.lo), left.hi = _mm_min_ps(left.hi, box.hi);
  right.lo = _mm_max_ps(right.lo, box.lo), right.hi = _mm_min_ps(right.hi, box.hi);
}

/// Bins of one axis. bin() multiplies by the inverse step (a division per endpoint was half
/// of find_spatial's time); an endpoint within rounding of a bin boundary may land in the
/// neighbouring bin, which only moves that reference's estimate: the clipped boxes and the
/// children's bounds are computed exactly (split_triangle, partition_spatial).
struct Plane {
  double lo, step, inv_step;
  int bins;
  double at(int i) const { return lo + step * i; }
  int bin(float x) const { return std::clamp(int((double(x) - lo) * inv_step), 0, bins - 1); }
};

Plane plane_of(const PrimInfo& info, int axis) {
  double lo = info.geom.lo_at(axis), hi = info.geom.hi_at(axis);
  const double step = (hi - lo) / spatial_bins;
  return {lo, step, 1.0 / step, spatial_bins};
}

float lane3(__m128 v, int a) {
  alignas(16) float f[4];
  _mm_store_ps(f, v);
  return f[a];
}

}  // namespace

Split find_spatial(const PrimRef* prims, const PrimInfo& info, const TriangleMesh& mesh) {
  Split best;
  const size_t n = info.size();
  Vec3 ext = info.geom.to_bbox().extent();
  for (int a = 0; a < 3; ++a) {
    const double e = a == 0 ? ext.x : (a == 1 ? ext.y : ext.z);
    if (!(e > 0) || !std::isfinite(e)) continue;
    const Plane pl = plane_of(info, a);
    Box4 box[spatial_bins];
    uint32_t enter[spatial_bins] = {}, exit[spatial_bins] = {};
    // the bins of a batch first, read back by the updates: their addresses are then known
    // early (as in find_binned's Bins::add)
    constexpr size_t batch = 64;
    int32_t bin0[batch], bin1[batch];
    for (size_t s = info.begin; s < info.end; s += batch) {
      const size_t e = std::min(info.end, s + batch);
      for (size_t i = s; i < e; ++i) bin0[i - s] = pl.bin(lane3(prims[i].lo, a)), bin1[i - s] = pl.bin(lane3(prims[i].hi, a));
      for (size_t i = s; i < e; ++i) {
        const PrimRef& r = prims[i];
        const int b0 = bin0[i - s], b1 = bin1[i - s];
        ++enter[b0];
        ++exit[b1];
        if (b0 == b1) {
          box[b0].extend(r.box());
          continue;
        }
        const Tri tri(mesh, r.prim());
        Box4 rest = r.box(), piece;
        for (int b = b0; b < b1; ++b) {
          split_triangle(tri, a, float(pl.at(b + 1)), rest, piece, rest);
          if (!piece.empty()) box[b].extend(piece);
        }
        if (!rest.empty()) box[b1].extend(rest);
      }
    }
    double r_area[spatial_bins];
    uint32_t r_count[spatial_bins];
    Box4 r_box[spatial_bins];
    Box4 rb;
    uint32_t rc = 0;
    for (int i = spatial_bins - 1; i > 0; --i) {
      rb.extend(box[i]);
      rc += exit[i];
      r_box[i] = rb;
      r_area[i] = half_area(rb);
      r_count[i] = rc;
    }
    Box4 lb;
    uint32_t lc = 0;
    for (int i = 1; i < spatial_bins; ++i) {
      lb.extend(box[i - 1]);
      lc += enter[i - 1];
      if (lc == 0 || r_count[i] == 0 || lc >= n || r_count[i] >= n) continue;  // must make progress
      if (info.begin + lc + r_count[i] > info.cap) continue;                   // no room
      double cost = half_area(lb) * sah_blocks(lc) + r_area[i] * sah_blocks(r_count[i]);
      if (cost < best.sah) {
        best.sah = cost;
        best.kind = SplitKind::spatial;
        best.axis = a;
        best.pos = i;
        best.plane = float(pl.at(i));
        best.left_box = lb;
        best.right_box = r_box[i];
        best.left_count = lc;
        best.right_count = r_count[i];
      }
    }
  }
  return best;
}

void partition_spatial(PrimRef* prims, const PrimInfo& info, const Split& s, const TriangleMesh& mesh,
                       PrimInfo& left, PrimInfo& right) {
  thread_local std::vector<PrimRef> lrefs, rrefs;
  lrefs.clear();
  rrefs.clear();
  const Plane pl = plane_of(info, s.axis);
  const float plane = float(pl.at(s.pos));
  for (size_t i = info.begin; i < info.end; ++i) {
    const PrimRef& r = prims[i];
    const int b0 = pl.bin(lane3(r.lo, s.axis)), b1 = pl.bin(lane3(r.hi, s.axis));
    if (b1 < s.pos) {
      lrefs.push_back(r);
    } else if (b0 >= s.pos) {
      rrefs.push_back(r);
    } else {
      Box4 lbox, rbox;
      split_triangle(Tri(mesh, r.prim()), s.axis, plane, r.box(), lbox, rbox);
      // a part lost to rounding: keep the whole reference on the other side
      if (lbox.empty() || rbox.empty()) {
        (lbox.empty() ? rrefs : lrefs).push_back(r);
        continue;
      }
      lrefs.push_back(make_prim_ref(lbox, r.prim()));
      rrefs.push_back(make_prim_ref(rbox, r.prim()));
    }
  }
  // A failed clip can make a side empty; fall back to halving by index in the caller's
  // terms: here, put one reference over so both sides are non-empty.
  if (lrefs.empty()) lrefs.push_back(rrefs.back()), rrefs.pop_back();
  if (rrefs.empty()) rrefs.push_back(lrefs.back()), lrefs.pop_back();
  left = PrimInfo{};
  right = PrimInfo{};
  left.buf = right.buf = info.buf;
  size_t o = info.begin;
  for (const PrimRef& r : lrefs) prims[o++] = r, left.add(r);
  left.begin = info.begin;
  left.end = right.begin = o;
  for (const PrimRef& r : rrefs) prims[o++] = r, right.add(r);
  right.end = o;
}

}  // namespace rs::bvh_detail
