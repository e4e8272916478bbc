// Per-ISA TU: single-ray kernels (intersect1, occluded1) and their stream entry points, for
// both triangle tests (the BVH's leaf layout picks one).
#include "traverse/kernel_table.h"
#include "traverse/single_ray.h"
#include "traverse/stream_single_loop.h"

namespace rs::RS_ISA {

namespace {

template <bool Stats>
void intersect1_t(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalStats* stats) {
  TraversalStats st;
  if (bvh.triangle_test == TriangleTest::watertight) intersect1_with<TriangleTest::watertight, Stats>(bvh, ray, hit, st);
  else intersect1_with<TriangleTest::moller, Stats>(bvh, ray, hit, st);
  if constexpr (Stats) *stats += st;
}

void intersect1_fn(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalStats* stats) {
  if (stats) intersect1_t<true>(bvh, ray, hit, stats);
  else intersect1_t<false>(bvh, ray, hit, stats);
}

template <bool Stats>
bool occluded1_t(const Bvh8& bvh, const Ray& ray, TraversalStats* stats) {
  TraversalStats st;
  const bool occ = bvh.triangle_test == TriangleTest::watertight ? occluded1_with<TriangleTest::watertight, Stats>(bvh, ray, st)
                                                                 : occluded1_with<TriangleTest::moller, Stats>(bvh, ray, st);
  if constexpr (Stats) *stats += st;
  return occ;
}

bool occluded1_fn(const Bvh8& bvh, const Ray& ray, TraversalStats* stats) {
  return stats ? occluded1_t<true>(bvh, ray, stats) : occluded1_t<false>(bvh, ray, stats);
}

void intersect_stream_single(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                             const HitSoA& hits, TraversalStats* stats) {
  intersect_each(intersect1_fn, bvh, rays, ids, count, hits, stats);
}

void occluded_stream_single(const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids, size_t count,
                            uint8_t* occluded, TraversalStats* stats) {
  occluded_each(occluded1_fn, bvh, rays, ids, count, occluded, stats);
}

}  // namespace

void register_single_kernels(KernelTable& t) {
  t.intersect1 = intersect1_fn;
  t.occluded1 = occluded1_fn;
  t.intersect[int(Kernel::single)] = intersect_stream_single;
  t.occluded[int(Kernel::single)] = occluded_stream_single;
}

}  // namespace rs::RS_ISA
