#include "bvh/object_split.h"
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <algorithm>
#include <cmath>
#include <vector>

namespace rs::bvh_detail {
namespace {

constexpr int max_bins_cap = 32;
// Sizes above which binning / partitioning run in parallel. Fixed chunking (not per thread)
// keeps the output independent of the thread count.
constexpr size_t parallel_bin_threshold = 16 * 1024;
constexpr size_t parallel_partition_threshold = 64 * 1024;
constexpr size_t chunk = 8 * 1024;

struct Bins {
  Box4 box[max_bins_cap][3];
  size_t count[max_bins_cap][3] = {};

  void add(const PrimRef* prims, size_t begin, size_t end, const BinMapping& m) {
    for (size_t i = begin; i < end; ++i) {
      const PrimRef& p = prims[i];
      __m128i b = m.bin(p.center2());
      int bx = _mm_extract_epi32(b, 0), by = _mm_extract_epi32(b, 1), bz = _mm_extract_epi32(b, 2);
      Box4 pb = p.box();
      box[bx][0].extend(pb);
      box[by][1].extend(pb);
      box[bz][2].extend(pb);
      ++count[bx][0];
      ++count[by][1];
      ++count[bz][2];
    }
  }
  void merge(const Bins& o, int bins) {
    for (int i = 0; i < bins; ++i)
      for (int a = 0; a < 3; ++a) {
        box[i][a].extend(o.box[i][a]);
        count[i][a] += o.count[i][a];
      }
  }
};

float lane(__m128 v, int a) {
  alignas(16) float f[4];
  _mm_store_ps(f, v);
  return f[a];
}

bool goes_left(const PrimRef& p, const BinMapping& m, int axis, int pos) {
  __m128i lt = _mm_cmplt_epi32(m.bin(p.center2()), _mm_set1_epi32(pos));
  return (_mm_movemask_ps(_mm_castsi128_ps(lt)) >> axis) & 1;
}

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
  PrimInfo info;
  for (size_t i = begin; i < end; ++i) info.add(prims[i]);
  info.begin = begin;
  info.end = end;
  return info;
}

void partition_serial(PrimRef* prims, const PrimInfo& info, const Split& s, PrimInfo& left, PrimInfo& right) {
  size_t l = info.begin, r = info.end;  // [begin, l) is left, [r, end) is right
  for (;;) {
    while (l < r && goes_left(prims[l], s.mapping, s.axis, s.pos)) left.add(prims[l++]);
    while (l < r && !goes_left(prims[r - 1], s.mapping, s.axis, s.pos)) right.add(prims[--r]);
    if (l >= r) break;
    std::swap(prims[l], prims[r - 1]);
    left.add(prims[l++]);
    right.add(prims[--r]);
  }
  left.begin = info.begin;
  left.end = right.begin = l;
  right.end = info.end;
}

// Stable out-of-place partition through tmp: count per fixed chunk, prefix, scatter, copy back.
void partition_parallel(PrimRef* prims, PrimRef* tmp, const PrimInfo& info, const Split& s, PrimInfo& left,
                        PrimInfo& right) {
  const size_t n = info.size(), chunks = (n + chunk - 1) / chunk;
  std::vector<size_t> nleft(chunks);
  std::vector<PrimInfo> linfo(chunks), rinfo(chunks);
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    size_t b = info.begin + c * chunk, e = std::min(b + chunk, info.end), k = 0;
    for (size_t i = b; i < e; ++i) {
      if (goes_left(prims[i], s.mapping, s.axis, s.pos)) {
        linfo[c].add(prims[i]);
        ++k;
      } else {
        rinfo[c].add(prims[i]);
      }
    }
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
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    size_t b = info.begin + c * chunk, e = std::min(b + chunk, info.end);
    PrimRef* lo = tmp + info.begin + loff[c];
    PrimRef* ro = tmp + info.begin + roff[c];
    for (size_t i = b; i < e; ++i) {
      if (goes_left(prims[i], s.mapping, s.axis, s.pos))
        *lo++ = prims[i];
      else
        *ro++ = prims[i];
    }
  });
  tbb::parallel_for(tbb::blocked_range<size_t>(info.begin, info.end, chunk), [&](const tbb::blocked_range<size_t>& r) {
    std::copy(tmp + r.begin(), tmp + r.end(), prims + r.begin());
  });
  left = PrimInfo{};
  right = PrimInfo{};
  for (size_t c = 0; c < chunks; ++c) {
    left.merge(linfo[c]);
    right.merge(rinfo[c]);
  }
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
  if (info.size() >= parallel_bin_threshold) {
    bins = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(info.begin, info.end, 4096), Bins{},
        [&](const tbb::blocked_range<size_t>& r, Bins acc) {
          acc.add(prims, r.begin(), r.end(), m);
          return acc;
        },
        [nb](Bins a, const Bins& b) {
          a.merge(b, nb);
          return a;
        });
  } else {
    bins.add(prims, info.begin, info.end, m);
  }
  for (int a = 0; a < 3; ++a) {
    if (lane(m.scale, a) == 0.0f) continue;
    double r_area[max_bins_cap];
    size_t r_count[max_bins_cap];
    Box4 rb;
    size_t rc = 0;
    for (int i = nb - 1; i > 0; --i) {
      rb.extend(bins.box[i][a]);
      rc += bins.count[i][a];
      r_area[i] = half_area(rb);
      r_count[i] = rc;
    }
    Box4 lb;
    size_t lc = 0;
    for (int i = 1; i < nb; ++i) {
      lb.extend(bins.box[i - 1][a]);
      lc += bins.count[i - 1][a];
      if (lc == 0 || r_count[i] == 0) continue;
      double cost = half_area(lb) * sah_blocks(lc) + r_area[i] * sah_blocks(r_count[i]);
      if (cost < best.sah) {
        best.sah = cost;
        best.kind = SplitKind::binned;
        best.axis = a;
        best.pos = i;
      }
    }
  }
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

void partition(PrimRef* prims, PrimRef* tmp, const PrimInfo& info, const Split& s, PrimInfo& left,
               PrimInfo& right) {
  left = PrimInfo{};
  right = PrimInfo{};
  switch (s.kind) {
    case SplitKind::binned:
      if (info.size() >= parallel_partition_threshold)
        partition_parallel(prims, tmp, info, s, left, right);
      else
        partition_serial(prims, info, s, left, right);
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
      break;
    }
    case SplitKind::none:
    case SplitKind::spatial: {  // spatial splits are applied by spatial_split.cpp
      size_t mid = info.begin + info.size() / 2;
      left = bounds_of(prims, info.begin, mid);
      right = bounds_of(prims, mid, info.end);
      break;
    }
  }
}

}  // namespace rs::bvh_detail
