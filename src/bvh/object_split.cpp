#include "bvh/object_split.h"
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace rs::bvh_detail {
namespace {

constexpr int max_bins_cap = 32;
// Sizes above which binning / partitioning run in parallel. Fixed chunking (not per thread)
// keeps the output independent of the thread count.
constexpr size_t parallel_bin_threshold = 16 * 1024;
constexpr size_t parallel_partition_threshold = 64 * 1024;
constexpr size_t chunk = 8 * 1024;

/// Per-axis bin boxes and counts. Only the first `bins` entries are initialised (small
/// nodes use 4..5 bins, and clearing all 32 would dominate their cost).
struct Bins {
  /// Bin box per axis as one 8-wide (lo, -hi): one min extends both bounds, half the loads
  /// and stores of separate lo and hi.
  __m256 box[max_bins_cap][3];
  uint32_t count[max_bins_cap][4];

  static __m256 neg_hi() { return _mm256_setr_ps(0.0f, 0.0f, 0.0f, 0.0f, -0.0f, -0.0f, -0.0f, -0.0f); }
  /// (lo, -hi) of a reference (PrimRef is lo then hi, 32-byte aligned).
  static __m256 lo_neg_hi(const PrimRef& p) {
    return _mm256_xor_ps(_mm256_load_ps(reinterpret_cast<const float*>(&p)), neg_hi());
  }

  void clear(int bins) {
    const __m256 empty = _mm256_set1_ps(std::numeric_limits<float>::infinity());
    for (int i = 0; i < bins; ++i) {
      for (int a = 0; a < 3; ++a) box[i][a] = empty;
      _mm_storeu_si128(reinterpret_cast<__m128i*>(count[i]), _mm_setzero_si128());
    }
  }
  /// Adds one reference whose bins per axis are b[0..2].
  void add_one(const PrimRef& p, const int32_t* b) {
    const __m256 v = lo_neg_hi(p);
    box[b[0]][0] = _mm256_min_ps(box[b[0]][0], v);
    box[b[1]][1] = _mm256_min_ps(box[b[1]][1], v);
    box[b[2]][2] = _mm256_min_ps(box[b[2]][2], v);
    ++count[b[0]][0];
    ++count[b[1]][1];
    ++count[b[2]][2];
  }
  /// Bins [begin, end) into *this and into alt for every other reference: consecutive
  /// references usually land in the same bins, and two copies halve the store-to-load
  /// dependency chains through them. The caller merges alt. The bin indices of a batch are
  /// computed first and read back from memory: taken straight from the vector register
  /// (extract per axis) into the addresses of the bin updates, binning ran 3-4x slower
  /// (a 12K-reference micro-benchmark, 10.4 vs 2.6 ns per reference on Zen 5).
  void add(const PrimRef* prims, size_t begin, size_t end, const BinMapping& m, Bins& alt) {
    constexpr size_t batch = 64;
    alignas(16) int32_t ids[batch][4];
    for (size_t s = begin; s < end; s += batch) {
      const size_t e = std::min(end, s + batch);
      for (size_t i = s; i < e; ++i) _mm_store_si128(reinterpret_cast<__m128i*>(ids[i - s]), m.bin(prims[i].center2()));
      size_t i = s;
      for (; i + 1 < e; i += 2) {
        add_one(prims[i], ids[i - s]);
        alt.add_one(prims[i + 1], ids[i + 1 - s]);
      }
      if (i < e) add_one(prims[i], ids[i - s]);
    }
  }
  void merge(const Bins& o, int bins) {
    for (int i = 0; i < bins; ++i) {
      for (int a = 0; a < 3; ++a) box[i][a] = _mm256_min_ps(box[i][a], o.box[i][a]);
      for (int a = 0; a < 3; ++a) count[i][a] += o.count[i][a];
    }
  }
  Box4 box_of(int bin, int axis) const {
    const __m256 v = box[bin][axis];
    return Box4{_mm256_castps256_ps128(v), _mm_xor_ps(_mm256_extractf128_ps(v, 1), _mm_set1_ps(-0.0f))};
  }
};

/// Half area of (lo, hi) scaled by sc per axis, in float: callers scale by the node's
/// inverse extent so neither huge nor tiny scenes overflow or underflow.
inline float scaled_half_area(__m128 lo, __m128 hi, __m128 sc) {
  __m128 d = _mm_mul_ps(_mm_sub_ps(hi, lo), sc);
  __m128 p = _mm_mul_ps(d, _mm_shuffle_ps(d, d, _MM_SHUFFLE(3, 0, 2, 1)));  // xy, yz, zx
  __m128 s = _mm_add_ss(p, _mm_shuffle_ps(p, p, 1));
  return _mm_cvtss_f32(_mm_add_ss(s, _mm_shuffle_ps(p, p, 2)));
}

float lane(__m128 v, int a) {
  alignas(16) float f[4];
  _mm_store_ps(f, v);
  return f[a];
}

/// The side test of one binned split with its constants in registers (taking the Split by
/// reference made the compiler reload the mapping on every reference).
struct SideTest {
  __m128 ofs, scale;
  __m128i max_bin, pos;
  int axis;
  explicit SideTest(const Split& s)
      : ofs(s.mapping.ofs), scale(s.mapping.scale), max_bin(_mm_set1_epi32(s.mapping.bins - 1)),
        pos(_mm_set1_epi32(s.pos)), axis(s.axis) {}
  bool left(const PrimRef& p) const {
    __m128i b = _mm_cvttps_epi32(_mm_mul_ps(_mm_sub_ps(p.center2(), ofs), scale));
    b = _mm_min_epi32(_mm_max_epi32(b, _mm_setzero_si128()), max_bin);
    return (_mm_movemask_ps(_mm_castsi128_ps(_mm_cmplt_epi32(b, pos))) >> axis) & 1;
  }
};

/// PrimInfo bounds accumulated in locals (registers), not through a reference.
struct Acc {
  Box4 geom, cent;
  void add(const PrimRef& r) {
    geom.extend(r.box());
    cent.extend(r.center2());
  }
  void to(PrimInfo& info) const {
    info.geom = geom;
    info.cent = cent;
  }
};

/// Strict weak order by center on one axis; ties by triangle then by box, so sorting is
/// reproducible even with duplicated (spatially split) references.
struct CenterLess {
  int axis;
  bool operator()(const PrimRef& a, const PrimRef& b) const {
    float ca = lane(a.center2(), axis), cb = lane(b.center2(), axis);
    if (ca != cb) return ca < cb;
    if (a.prim() != b.prim()) return a.prim() < b.prim();
    return lane(a.lo, axis) < lane(b.lo, axis);
  }
};

PrimInfo bounds_of(const PrimRef* prims, size_t begin, size_t end) {
  Acc acc;
  for (size_t i = begin; i < end; ++i) acc.add(prims[i]);
  PrimInfo info;
  acc.to(info);
  info.begin = begin;
  info.end = end;
  return info;
}

/// In-place partition of a binned split without a data-dependent branch per reference (the
/// side is a coin flip for the branch predictor): BlockQuicksort's scheme (Edelkamp and Weiss
/// 2016). Blocks of block_size references are scanned from both ends, the offsets of those on
/// the wrong side collected branchlessly, and those pairs swapped, so only misplaced references
/// move; the unstable Lomuto scheme finishes the middle. The children's boxes are the split's
/// (the union of their bins), their center bounds one more pass over each side.
void partition_serial(PrimRef* prims, const PrimInfo& info, const Split& s, PrimInfo& left, PrimInfo& right) {
  constexpr size_t block_size = 64;
  const SideTest test(s);
  size_t lo = info.begin, hi = info.end;  // [begin, lo) is left, [hi, end) right
  uint8_t off_l[block_size], off_r[block_size];
  size_t nl = 0, nr = 0, sl = 0, sr = 0;  // pending offsets (count, first) of each side's block
  while (hi - lo > 2 * block_size) {
    if (nl == 0) {
      sl = 0;
      for (size_t j = 0; j < block_size; ++j) {
        off_l[nl] = uint8_t(j);
        nl += !test.left(prims[lo + j]);
      }
    }
    if (nr == 0) {
      sr = 0;
      for (size_t j = 0; j < block_size; ++j) {
        off_r[nr] = uint8_t(j);
        nr += test.left(prims[hi - 1 - j]);
      }
    }
    const size_t m = std::min(nl, nr);
    for (size_t j = 0; j < m; ++j) std::swap(prims[lo + off_l[sl + j]], prims[hi - 1 - off_r[sr + j]]);
    nl -= m, nr -= m, sl += m, sr += m;
    if (nl == 0) lo += block_size;
    if (nr == 0) hi -= block_size;
  }
  // Lomuto over the rest, [lo, k) left, with the sides computed first: the moves then wait
  // on no side test (the store addresses are known early)
  uint8_t side[2 * block_size];
  for (size_t i = lo; i < hi; ++i) side[i - lo] = test.left(prims[i]);
  size_t k = lo;
  for (size_t i = lo; i < hi; ++i) {
    const PrimRef p = prims[i];
    prims[i] = prims[k];
    prims[k] = p;
    k += side[i - lo];
  }
  Box4 lc, rc;
  for (size_t i = info.begin; i < k; ++i) lc.extend(prims[i].center2());
  for (size_t i = k; i < info.end; ++i) rc.extend(prims[i].center2());
  left.geom = s.left_box;
  left.cent = lc;
  right.geom = s.right_box;
  right.cent = rc;
  left.begin = info.begin;
  left.end = right.begin = k;
  right.end = info.end;
}

// Stable partition from prims into the same range of out: count per fixed chunk, prefix,
// scatter. No copy back: the children live in out.
void partition_parallel(const PrimRef* prims, PrimRef* out, const PrimInfo& info, const Split& s, PrimInfo& left,
                        PrimInfo& right) {
  const SideTest test(s);
  const size_t n = info.size(), chunks = (n + chunk - 1) / chunk;
  std::vector<size_t> nleft(chunks);
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    size_t b = info.begin + c * chunk, e = std::min(b + chunk, info.end), k = 0;
    for (size_t i = b; i < e; ++i) k += test.left(prims[i]);
    nleft[c] = k;
  });
  std::vector<size_t> loff(chunks), roff(chunks);
  size_t total_left = 0;
  for (size_t c = 0; c < chunks; ++c) {
    loff[c] = total_left;
    total_left += nleft[c];
  }
  for (size_t c = 0, acc = total_left; c < chunks; ++c) {
    roff[c] = acc;
    acc += std::min(chunk, n - c * chunk) - nleft[c];
  }
  std::vector<Acc> lacc(chunks), racc(chunks);
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    size_t b = info.begin + c * chunk, e = std::min(b + chunk, info.end);
    PrimRef* lo = out + info.begin + loff[c];
    PrimRef* ro = out + info.begin + roff[c];
    Acc la, ra;
    for (size_t i = b; i < e; ++i) {
      const PrimRef p = prims[i];
      if (test.left(p)) {
        *lo++ = p;
        la.add(p);
      } else {
        *ro++ = p;
        ra.add(p);
      }
    }
    lacc[c] = la;
    racc[c] = ra;
  });
  Acc la, ra;
  for (size_t c = 0; c < chunks; ++c) {
    la.geom.extend(lacc[c].geom), la.cent.extend(lacc[c].cent);
    ra.geom.extend(racc[c].geom), ra.cent.extend(racc[c].cent);
  }
  left = PrimInfo{};
  right = PrimInfo{};
  la.to(left);
  ra.to(right);
  left.begin = info.begin;
  left.end = right.begin = info.begin + total_left;
  right.end = info.end;
}

}  // namespace

BinMapping::BinMapping(const PrimInfo& info, int max_bins) {
  bins = std::clamp(int(4 + 0.05 * double(info.size())), 1, std::clamp(max_bins, 1, max_bins_cap));
  alignas(16) float lo[4], hi[4], sc[4];
  _mm_store_ps(lo, info.cent.lo);
  _mm_store_ps(hi, info.cent.hi);
  for (int a = 0; a < 4; ++a) {
    float ext = hi[a] - lo[a];
    float s = ext > 0.0f ? 0.99f * float(bins) / ext : 0.0f;
    sc[a] = (a < 3 && std::isfinite(s)) ? s : 0.0f;
  }
  ofs = info.cent.lo;
  scale = _mm_load_ps(sc);
}

Split find_binned(const PrimRef* prims, const PrimInfo& info, int max_bins) {
  Split best;
  best.mapping = BinMapping(info, max_bins);
  const BinMapping& m = best.mapping;
  const int nb = m.bins;
  if (nb < 2) return best;
  Bins bins;
  bins.clear(nb);
  if (info.size() >= parallel_bin_threshold) {
    Bins empty;
    empty.clear(nb);
    bins = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(info.begin, info.end, 4096), empty,
        [&](const tbb::blocked_range<size_t>& r, Bins acc) {
          Bins alt;
          alt.clear(nb);
          acc.add(prims, r.begin(), r.end(), m, alt);
          acc.merge(alt, nb);
          return acc;
        },
        [nb](Bins a, const Bins& b) {
          a.merge(b, nb);
          return a;
        });
  } else if (info.size() >= 16) {
    Bins alt;
    alt.clear(nb);
    bins.add(prims, info.begin, info.end, m, alt);
    bins.merge(alt, nb);
  } else {
    for (size_t i = info.begin; i < info.end; ++i) {
      alignas(16) int32_t b[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(b), m.bin(prims[i].center2()));
      bins.add_one(prims[i], b);
    }
  }
  // SAH sweep in float on the node scaled to unit size; reported back in absolute units.
  // All three axes at once, lane a = axis a (Embree's BinInfoT::best): branchless, since
  // which candidate wins is a coin flip for the branch predictor on small nodes.
  Vec3 ext = info.geom.to_bbox().extent();
  float inv = 1.0f / std::max(ext.x, std::max(ext.y, ext.z));
  if (!std::isfinite(inv)) inv = 1.0f;
  const __m128 sc = _mm_set1_ps(inv);
  const __m128i three = _mm_set1_epi32(3), zero = _mm_setzero_si128();
  auto blocks = [&](__m128i count) { return _mm_cvtepi32_ps(_mm_srli_epi32(_mm_add_epi32(count, three), 2)); };
  auto areas = [&](const Box4 (&b)[3]) {
    return _mm_setr_ps(scaled_half_area(b[0].lo, b[0].hi, sc), scaled_half_area(b[1].lo, b[1].hi, sc),
                       scaled_half_area(b[2].lo, b[2].hi, sc), 0.0f);
  };
  auto count_at = [&](int i) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(bins.count[i])); };
  __m128 r_cost[max_bins_cap];
  __m128i r_count[max_bins_cap];
  {
    Box4 r[3];
    __m128i rc = zero;
    for (int i = nb - 1; i > 0; --i) {
      for (int a = 0; a < 3; ++a) r[a].extend(bins.box_of(i, a));
      rc = _mm_add_epi32(rc, count_at(i));
      r_cost[i] = _mm_mul_ps(areas(r), blocks(rc));
      r_count[i] = rc;
    }
  }
  // axes whose centroids spread (lane 3 is never one: its scale is 0)
  const __m128 axis_ok = _mm_cmpneq_ps(m.scale, _mm_setzero_ps());
  const __m128 pinf = _mm_set1_ps(std::numeric_limits<float>::infinity());
  __m128 best_cost = pinf;
  __m128i best_pos = zero;
  {
    Box4 l[3];
    __m128i lc = zero;
    for (int i = 1; i < nb; ++i) {
      for (int a = 0; a < 3; ++a) l[a].extend(bins.box_of(i - 1, a));
      lc = _mm_add_epi32(lc, count_at(i - 1));
      const __m128 cost = _mm_add_ps(_mm_mul_ps(areas(l), blocks(lc)), r_cost[i]);
      const __m128i one_side_empty = _mm_or_si128(_mm_cmpeq_epi32(lc, zero), _mm_cmpeq_epi32(r_count[i], zero));
      const __m128 better =
          _mm_andnot_ps(_mm_castsi128_ps(one_side_empty), _mm_and_ps(_mm_cmplt_ps(cost, best_cost), axis_ok));
      best_cost = _mm_blendv_ps(best_cost, cost, better);
      best_pos = _mm_castps_si128(_mm_blendv_ps(_mm_castsi128_ps(best_pos), _mm_castsi128_ps(_mm_set1_epi32(i)), better));
    }
  }
  // the cheapest axis, ties to the lowest one (the order of the former per-axis loops)
  int axis = -1;
  float cost = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a)
    if (lane(best_cost, a) < cost) cost = lane(best_cost, a), axis = a;
  if (axis < 0) return best;
  alignas(16) int32_t pos[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(pos), best_pos);
  best.kind = SplitKind::binned;
  best.axis = axis;
  best.pos = pos[axis];
  for (int i = 0; i < nb; ++i) (i < best.pos ? best.left_box : best.right_box).extend(bins.box_of(i, axis));
  best.sah = double(cost) / (double(inv) * double(inv));
  return best;
}

Split find_sweep(PrimRef* prims, const PrimInfo& info) {
  Split best;
  const size_t n = info.size();
  if (n < 2) return best;
  thread_local std::vector<PrimRef> sorted;
  thread_local std::vector<double> r_area;
  sorted.assign(prims + info.begin, prims + info.end);
  r_area.resize(n);
  for (int a = 0; a < 3; ++a) {
    std::sort(sorted.begin(), sorted.end(), CenterLess{a});
    Box4 rb;
    for (size_t i = n - 1; i > 0; --i) {
      rb.extend(sorted[i].box());
      r_area[i] = half_area(rb);
    }
    Box4 lb;
    for (size_t k = 1; k < n; ++k) {  // k = left count
      lb.extend(sorted[k - 1].box());
      double cost = half_area(lb) * sah_blocks(k) + r_area[k] * sah_blocks(n - k);
      if (cost < best.sah) {
        best.sah = cost;
        best.kind = SplitKind::sweep;
        best.axis = a;
        best.pos = int(k);
      }
    }
  }
  return best;
}

Split find_median(const PrimInfo& info) {
  Split s;
  if (info.size() < 2) return s;
  Vec3 ext = info.cent.to_bbox().extent();
  s.axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  s.kind = SplitKind::median;
  s.pos = int(info.size() / 2);
  return s;
}

void spread_free_space(PrimRef* const bufs[2], const PrimInfo& parent, PrimInfo& left, PrimInfo& right) {
  left.cap = left.end;
  right.cap = right.end;
  if (parent.cap <= right.end) return;
  const size_t extra = parent.cap - right.end;
  const size_t extra_left = size_t(double(extra) * double(left.size()) / double(left.size() + right.size()));
  if (extra_left) {
    PrimRef* p = bufs[right.buf];
    std::memmove(static_cast<void*>(p + right.begin + extra_left), p + right.begin, right.size() * sizeof(PrimRef));
  }
  left.cap = left.end + extra_left;
  right.begin += extra_left;
  right.end += extra_left;
  right.cap = parent.cap;
}

void partition(PrimRef* const bufs[2], const PrimInfo& info, const Split& s, PrimInfo& left, PrimInfo& right) {
  PrimRef* prims = bufs[info.buf];
  left = PrimInfo{};
  right = PrimInfo{};
  left.buf = right.buf = info.buf;
  switch (s.kind) {
    case SplitKind::binned:
      if (info.size() >= parallel_partition_threshold) {
        partition_parallel(prims, bufs[1 - info.buf], info, s, left, right);
        left.buf = right.buf = 1 - info.buf;
      } else {
        partition_serial(prims, info, s, left, right);
      }
      break;
    case SplitKind::sweep:
    case SplitKind::median: {
      PrimRef* b = prims + info.begin;
      PrimRef* mid = b + s.pos;
      if (s.kind == SplitKind::sweep)
        std::sort(b, prims + info.end, CenterLess{s.axis});
      else
        std::nth_element(b, mid, prims + info.end, CenterLess{s.axis});
      left = bounds_of(prims, info.begin, info.begin + s.pos);
      right = bounds_of(prims, info.begin + s.pos, info.end);
      left.buf = right.buf = info.buf;
      break;
    }
    case SplitKind::none:
    case SplitKind::spatial: {  // spatial splits are applied by spatial_split.cpp
      size_t mid = info.begin + info.size() / 2;
      left = bounds_of(prims, info.begin, mid);
      right = bounds_of(prims, mid, info.end);
      left.buf = right.buf = info.buf;
      break;
    }
  }
}

}  // namespace rs::bvh_detail
