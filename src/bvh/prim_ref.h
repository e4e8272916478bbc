// Builder-internal primitive references and SSE boxes (not part of the node layout, so
// register types are fine here). Included only by src/bvh/*.cpp.
#pragma once
#include <immintrin.h>
#include <cstdint>
#include <limits>
#include "core/bbox.h"

namespace rs::bvh_detail {

/// Box with x, y, z in lanes 0..2; lane 3 is ignored.
struct Box4 {
  __m128 lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
  __m128 hi = _mm_set1_ps(-std::numeric_limits<float>::infinity());

  void extend(const Box4& b) {
    lo = _mm_min_ps(lo, b.lo);
    hi = _mm_max_ps(hi, b.hi);
  }
  void extend(__m128 p) {
    lo = _mm_min_ps(lo, p);
    hi = _mm_max_ps(hi, p);
  }
  bool empty() const { return (_mm_movemask_ps(_mm_cmpgt_ps(lo, hi)) & 7) != 0; }
  Bbox3 to_bbox() const {
    alignas(16) float l[4], h[4];
    _mm_store_ps(l, lo);
    _mm_store_ps(h, hi);
    Bbox3 b;
    b.lo = {l[0], l[1], l[2]};
    b.hi = {h[0], h[1], h[2]};
    return b;
  }
  float lo_at(int a) const { alignas(16) float l[4]; _mm_store_ps(l, lo); return l[a]; }
  float hi_at(int a) const { alignas(16) float h[4]; _mm_store_ps(h, hi); return h[a]; }
};

/// Half surface area in double: coordinates up to 1e38 and down to 1e-38 neither overflow
/// nor underflow there, so SAH comparisons stay meaningful on huge and tiny scenes.
inline double half_area(const Box4& b) {
  alignas(16) float l[4], h[4];
  _mm_store_ps(l, b.lo);
  _mm_store_ps(h, b.hi);
  double dx = double(h[0]) - l[0], dy = double(h[1]) - l[1], dz = double(h[2]) - l[2];
  if (dx < 0 || dy < 0 || dz < 0) return 0.0;
  return dx * dy + dy * dz + dz * dx;
}

/// Bounds of one reference plus its triangle index (stored in lo's lane 3).
struct alignas(32) PrimRef {
  __m128 lo, hi;

  uint32_t prim() const { return uint32_t(_mm_extract_epi32(_mm_castps_si128(lo), 3)); }
  /// Twice the box center: no multiply, and the same expression everywhere it is binned.
  __m128 center2() const { return _mm_add_ps(lo, hi); }
  Box4 box() const { return {lo, hi}; }
};

inline PrimRef make_prim_ref(const Box4& b, uint32_t prim) {
  PrimRef r;
  r.lo = _mm_castsi128_ps(_mm_insert_epi32(_mm_castps_si128(b.lo), int(prim), 3));
  r.hi = b.hi;
  return r;
}

/// A range [begin, end) of one of the builder's two reference arrays (buf: 0 or 1; large
/// partitions move references to the other array) with its geometry and center2 bounds.
struct PrimInfo {
  Box4 geom, cent;
  size_t begin = 0, end = 0;
  size_t cap = 0;  ///< [end, cap) is free space for the references spatial splits add
  int buf = 0;

  size_t size() const { return end - begin; }
  void add(const PrimRef& r) {
    geom.extend(r.box());
    cent.extend(r.center2());
  }
  void merge(const PrimInfo& o) {
    geom.extend(o.geom);
    cent.extend(o.cent);
  }
};

}  // namespace rs::bvh_detail
