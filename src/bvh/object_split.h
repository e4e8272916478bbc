// Object splits for the builder: binned SAH (Wald 2007; Embree's bin mapping), exact SAH by
// sorting for small nodes, object median, and the in-place partitions that apply them.
#pragma once
#include <cstddef>
#include "bvh/builder.h"
#include "bvh/prim_ref.h"

namespace rs::bvh_detail {

/// Maps center2 to bins: bin = clamp(int((c2 - ofs) * scale), 0, bins - 1). An axis whose
/// centroid extent is zero (or whose scale would not be finite) gets scale 0: everything in
/// bin 0, so no split is found on it.
struct BinMapping {
  int bins = 1;
  __m128 ofs = _mm_setzero_ps(), scale = _mm_setzero_ps();

  BinMapping() = default;
  BinMapping(const PrimInfo& info, int max_bins);
  __m128i bin(__m128 c2) const {
    __m128i b = _mm_cvttps_epi32(_mm_mul_ps(_mm_sub_ps(c2, ofs), scale));
    return _mm_min_epi32(_mm_max_epi32(b, _mm_setzero_si128()), _mm_set1_epi32(bins - 1));
  }
};

enum class SplitKind { none, binned, sweep, median, spatial };

/// A chosen split of one PrimInfo. sah is the children's cost sum_i half_area_i * blocks_i
/// (without the constants), +inf when kind == none.
struct Split {
  SplitKind kind = SplitKind::none;
  double sah = std::numeric_limits<double>::infinity();
  int axis = 0;
  int pos = 0;          ///< binned: first bin of the right child; sweep/median: left count
  float plane = 0.0f;   ///< spatial: split coordinate
  BinMapping mapping;
  Box4 left_box, right_box;    ///< binned and spatial: the children's bounds
  uint32_t left_count = 0, right_count = 0;  ///< spatial: references on each side
};

/// After a partition of parent into left and right (adjacent, left first), moves right so
/// that the free space of parent past its references (spatial splits need room for the
/// references they duplicate) is shared between the children in proportion to their size.
void spread_free_space(PrimRef* const bufs[2], const PrimInfo& parent, PrimInfo& left, PrimInfo& right);

/// Blocks of 4 triangles needed for n references (Embree's sahBlockSize).
inline double sah_blocks(size_t n) { return double((n + 3) >> 2); }

/// Best binned SAH split (kind none if every candidate leaves one side empty). Bins in
/// parallel above a fixed size; the result does not depend on the thread count.
Split find_binned(const PrimRef* prims, const PrimInfo& info, int max_bins);
/// Exact SAH over all n-1 positions of the references sorted by center on each axis.
Split find_sweep(PrimRef* prims, const PrimInfo& info);
/// Object median of the axis with the largest centroid extent.
Split find_median(const PrimInfo& info);

/// Applies split (binned, sweep or median; kind none splits the range in half by index,
/// the fallback for coincident centroids) to the references of info in bufs[info.buf].
/// Small ranges are partitioned in place; large ones by a parallel stable partition into
/// the same range of the other buffer (the children's buf says where they are).
void partition(PrimRef* const bufs[2], const PrimInfo& info, const Split& split, PrimInfo& left, PrimInfo& right);

}  // namespace rs::bvh_detail
