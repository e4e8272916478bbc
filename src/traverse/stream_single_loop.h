// Stream entry points built from single-ray functions: ray ids[i] is loaded from the SoA batch,
// traced alone, and its result stored at index ids[i]. Shared by the baseline scalar kernels
// and the per-ISA single-ray kernels (RS_INLINE templates, so safe in both kinds of TU).
#pragma once
#include "core/platform.h"
#include "traverse/traverse.h"

namespace rs {

RS_INLINE Ray load_soa_ray(const RaySoA& rs, uint32_t id) {
  return Ray{{rs.org_x[id], rs.org_y[id], rs.org_z[id]}, rs.tnear[id], {rs.dir_x[id], rs.dir_y[id], rs.dir_z[id]},
             rs.tfar[id]};
}

/// intersect1(bvh, ray, hit, stats) per ray of the batch.
template <class Intersect1>
RS_INLINE void intersect_each(Intersect1 intersect1, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids,
                              size_t count, const HitSoA& hits, TraversalStats* stats) {
  if (stats && stats->per_ray) {  // counting: each ray's share of the totals to per_ray[id]
    for (size_t i = 0; i < count; ++i) {
      const uint32_t id = ids ? ids[i] : uint32_t(i);
      const TraversalStats before = *stats;
      Hit h;
      intersect1(bvh, load_soa_ray(rays, id), h, stats);
      stats->charge_ray(id, stats->cost_since(before));
      hits.t[id] = h.t;
      hits.u[id] = h.u;
      hits.v[id] = h.v;
      hits.prim[id] = h.prim;
    }
    return;
  }
  for (size_t i = 0; i < count; ++i) {
    const uint32_t id = ids ? ids[i] : uint32_t(i);
    Hit h;
    intersect1(bvh, load_soa_ray(rays, id), h, stats);
    hits.t[id] = h.t;
    hits.u[id] = h.u;
    hits.v[id] = h.v;
    hits.prim[id] = h.prim;
  }
}

/// occluded1(bvh, ray, stats) per ray of the batch.
template <class Occluded1>
RS_INLINE void occluded_each(Occluded1 occluded1, const Bvh8& bvh, const RaySoA& rays, const uint32_t* ids,
                             size_t count, uint8_t* occluded, TraversalStats* stats) {
  if (stats && stats->per_ray) {
    for (size_t i = 0; i < count; ++i) {
      const uint32_t id = ids ? ids[i] : uint32_t(i);
      const TraversalStats before = *stats;
      occluded[id] = occluded1(bvh, load_soa_ray(rays, id), stats) ? 1 : 0;
      stats->charge_ray(id, stats->cost_since(before));
    }
    return;
  }
  for (size_t i = 0; i < count; ++i) {
    const uint32_t id = ids ? ids[i] : uint32_t(i);
    occluded[id] = occluded1(bvh, load_soa_ray(rays, id), stats) ? 1 : 0;
  }
}

}  // namespace rs
