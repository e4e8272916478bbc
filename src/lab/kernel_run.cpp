#include "lab/kernel_run.h"
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <mutex>
#include <string>
#include "core/error.h"
#include "core/timer.h"

namespace rs::lab {

RayArrays::RayArrays(const std::vector<Ray>& r)
    : ox(r.size()), oy(r.size()), oz(r.size()), dx(r.size()), dy(r.size()), dz(r.size()), tn(r.size()), tf(r.size()) {
  for (size_t i = 0; i < r.size(); ++i) {
    ox[i] = r[i].org.x; oy[i] = r[i].org.y; oz[i] = r[i].org.z;
    dx[i] = r[i].dir.x; dy[i] = r[i].dir.y; dz[i] = r[i].dir.z;
    tn[i] = r[i].tnear; tf[i] = r[i].tfar;
  }
}

std::vector<Hit> TraceResults::hit_records() const {
  std::vector<Hit> out(t.size());
  for (size_t i = 0; i < t.size(); ++i) out[i] = {t[i], u[i], v[i], prim[i]};
  return out;
}

void trace_all(Kernel kernel, const Bvh8& bvh, const RayArrays& rays, bool occluded, TraceResults& out, RayCost* cost,
               TraversalStats* totals) {
  if (!kernel_available(kernel, active_isa()))
    throw InputError(std::string("kernel ") + kernel_name(kernel) + ": not available on this CPU / in this build");
  const RaySoA view = rays.view();
  const HitSoA hits = out.hits();
  std::mutex m;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), trace_chunk), [&](const tbb::blocked_range<size_t>& range) {
    std::vector<uint32_t> ids(range.size());
    for (size_t i = 0; i < ids.size(); ++i) ids[i] = uint32_t(range.begin() + i);
    TraversalStats st;
    st.per_ray = cost;
    TraversalStats* sp = cost ? &st : nullptr;
    if (occluded) occluded_stream(kernel, bvh, view, ids.data(), ids.size(), out.occluded.data(), sp);
    else intersect_stream(kernel, bvh, view, ids.data(), ids.size(), hits, sp);
    if (cost && totals) {
      std::lock_guard<std::mutex> lock(m);
      *totals += st;
    }
  });
}

double time_trace(Kernel kernel, const Bvh8& bvh, const RayArrays& rays, bool occluded, TraceResults& out, int repeat) {
  std::vector<double> times;
  for (int r = 0; r < repeat; ++r) {
    Stopwatch sw;
    trace_all(kernel, bvh, rays, occluded, out);
    times.push_back(sw.seconds());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace rs::lab
