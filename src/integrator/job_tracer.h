// What render() runs on each thread: a tracer that renders jobs (pixel rectangles x sample
// ranges) and counts what it did. Single mode runs a PathTracer (path_tracer.h), packet and
// stream mode a TileTracer (tile_tracer.h).
#pragma once
#include <cstddef>
#include <cstdint>
#include "integrator/stage_timers.h"
#include "shade/shade.h"

namespace rs {

/// Pixels [x0, x1) x [y0, y1) of the full frame, samples [s0, s1) of each. A job may span
/// several tiles: their camera rays enter the stream tile by tile, one wave at a time.
struct TileJob {
  int x0, y0, x1, y1;
  int s0, s1;
};

/// Counters of one tracer, summed over the jobs it ran.
struct TracerCounters {
  uint64_t camera_rays = 0, extension_rays = 0, shadow_rays = 0;
  uint64_t samples = 0, dropped_samples = 0;
  uint64_t trace_batches = 0;  ///< extension-ray intersection calls (average fill = rays / batches)
  ShadeStats shading;
  StageTimers timers;
  TracerCounters& operator+=(const TracerCounters& o) {
    camera_rays += o.camera_rays;
    extension_rays += o.extension_rays;
    shadow_rays += o.shadow_rays;
    samples += o.samples;
    dropped_samples += o.dropped_samples;
    trace_batches += o.trace_batches;
    shading += o.shading;
    timers += o.timers;
    return *this;
  }
};

class JobTracer {
 public:
  virtual ~JobTracer() = default;
  /// Traces every sample of the job; adds each pixel's sum of sample radiance into
  /// accum[((y - y0) * (x1 - x0) + (x - x0)) * 3 + c], summed in sample order. Each sample's
  /// radiance depends only on (pixel, sample), so the result does not depend on how the frame
  /// is cut into jobs, on threads, or on earlier jobs. A NaN/Inf sample is dropped (counted).
  virtual void run(const TileJob& job, float* accum) = 0;
  const TracerCounters& counters() const { return counters_; }
  /// Bytes of stream storage allocated by this tracer (0 without a stream).
  virtual size_t stream_bytes() const { return 0; }
  /// Bytes of the per-sample radiance buffer of the largest job run so far (0 without one).
  virtual size_t sample_buffer_bytes() const { return 0; }

 protected:
  TracerCounters counters_;
};

}  // namespace rs
