// Running one traversal kernel over a whole ray file, as `trace` and `compare-kernels` do:
// SoA copies of the rays, results, timed runs (median of repeats) and counting runs (per-ray
// RayCost from the kernel's counting instantiation).
#pragma once
#include <cstdint>
#include <vector>
#include "core/aligned.h"
#include "core/ray.h"
#include "traverse/traverse.h"

namespace rs::lab {

/// Owned SoA copy of a ray file.
struct RayArrays {
  aligned_vector<float> ox, oy, oz, dx, dy, dz, tn, tf;
  explicit RayArrays(const std::vector<Ray>& r);
  size_t size() const { return ox.size(); }
  RaySoA view() const { return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tn.data(), tf.data()}; }
};

/// Results of one query over a ray file: hits (closest) or occlusion bytes.
struct TraceResults {
  aligned_vector<float> t, u, v;
  aligned_vector<uint32_t> prim;
  std::vector<uint8_t> occluded;
  explicit TraceResults(size_t n) : t(n), u(n), v(n), prim(n), occluded(n) {}
  HitSoA hits() { return {t.data(), u.data(), v.data(), prim.data()}; }
  std::vector<Hit> hit_records() const;
};

/// Rays per kernel call: the unit the stream kernels are designed for.
constexpr size_t trace_chunk = 4096;

/// Traces every ray (in chunks of trace_chunk on the TBB arena). With `cost` (size() entries)
/// the kernel's counting instantiation runs and cost[i] gets ray i's work (totals into
/// `totals` when given). Throws InputError when the kernel is not available here.
void trace_all(Kernel kernel, const Bvh8& bvh, const RayArrays& rays, bool occluded, TraceResults& out,
               RayCost* cost = nullptr, TraversalStats* totals = nullptr);

/// Median seconds of `repeat` uncounted trace_all runs.
double time_trace(Kernel kernel, const Bvh8& bvh, const RayArrays& rays, bool occluded, TraceResults& out, int repeat);

}  // namespace rs::lab
