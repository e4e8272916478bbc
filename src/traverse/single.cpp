// Per-ISA TU: single-ray kernels (intersect1, occluded1) and their stream entry points.
#include "traverse/kernel_table.h"
#include "traverse/stream_single_loop.h"
#include "traverse/single_impl.h"

namespace rs::RS_ISA {

namespace {

template <bool Stats>
void intersect1_impl(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalStats* stats) {
  TraversalStats st;
  const TravRay1 r = make_trav_ray1(ray);
  float tfar = ray.tfar;
  hit = Hit{};
  traverse1<false, Stats>(bvh, r, make_inner_ref(0), tfar, hit, st);
  if constexpr (Stats) {
    ++st.rays;
    *stats += st;
  }
}

void intersect1_fn(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalStats* stats) {
  if (stats) intersect1_impl<true>(bvh, ray, hit, stats);
  else intersect1_impl<false>(bvh, ray, hit, stats);
}

template <bool Stats>
bool occluded1_impl(const Bvh8& bvh, const Ray& ray, TraversalStats* stats) {
  TraversalStats st;
  const TravRay1 r = make_trav_ray1(ray);
  float tfar = ray.tfar;
  Hit unused;
  const bool occluded = traverse1<true, Stats>(bvh, r, make_inner_ref(0), tfar, unused, st);
  if constexpr (Stats) {
    ++st.rays;
    *stats += st;
  }
  return occluded;
}

bool occluded1_fn(const Bvh8& bvh, const Ray& ray, TraversalStats* stats) {
  return stats ? occluded1_impl<true>(bvh, ray, stats) : occluded1_impl<false>(bvh, ray, stats);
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
