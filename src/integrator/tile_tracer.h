// The path-tracing loop shared by all three render modes. One TileTracer per thread keeps a
// local, compact SoA stream of `capacity` paths and runs them through the stages of Áfra et
// al. 2016: ray generation -> extension-ray intersection -> (counting sort by material) ->
// shading (extension and shadow rays appended with pack-stores, finished paths filtered out)
// -> shadow-ray occlusion -> accumulation, with optional path regeneration. The modes differ
// only in their TracerConfig:
//   single: capacity 1,        single-ray kernel,       scalar shading
//   packet: capacity W,        packet8/16 kernel,       SIMD shading once per material in the packet
//   stream: capacity 256..16K, single/DRST/ORST kernel, counting sort + SIMD shading per material
//           (remainders merged per shader kind; each kind's partial last batch kept in the
//           stream until later stages' hits fill it)
#pragma once
#include <cstdint>
#include <vector>
#include "bvh/bvh8.h"
#include "integrator/environment.h"
#include "integrator/ray_capture.h"
#include "integrator/stage_timers.h"
#include "scene/camera.h"
#include "shade/counting_sort.h"
#include "shade/path_state.h"
#include "shade/shade.h"
#include "shade/shading_data.h"
#include "traverse/traverse.h"

namespace rs {

struct TracerConfig {
  size_t capacity = 2048;       ///< paths in flight in the local stream
  Kernel kernel = Kernel::single;
  Isa shade_isa = Isa::scalar;
  bool sort_by_material = false;
  bool merge_tails = true;      ///< sorted mode: shade material remainders together per shader kind
  bool defer_tails = true;      ///< sorted mode: keep each partial last batch in the stream for later stages' hits
  bool regenerate = false;      ///< top the stream up with new camera paths after every bounce
  int frame_width = 0;          ///< full-frame width: pixel index = y * frame_width + x
  int tile_size = 16;           ///< a wave of camera rays covers one tile_size^2 tile at capacity / tile_size^2 spp
  ShadeConfig shade;
  /// Single mode counts each shaded hit as this many executed lanes (1 active), as the paper
  /// compares scalar shading against SIMD; 0 = count what the shading kernel reports.
  int scalar_lane_accounting = 0;
  /// Verify the stream after every bounce (compact, no path lost or duplicated); throws
  /// std::logic_error on a violation. O(capacity) per bounce: for tests.
  bool check_invariants = false;
  /// render --capture-rays: every traced ray and its result go here too (null: off).
  RayCapture* capture = nullptr;
};

/// Pixels [x0, x1) x [y0, y1) of the full frame, samples [s0, s1) of each. A job may span
/// several tiles: their camera rays enter the stream tile by tile, one wave at a time.
struct TileJob {
  int x0, y0, x1, y1;
  int s0, s1;
};

/// Counters of one TileTracer, summed over the jobs it ran.
struct TracerCounters {
  uint64_t camera_rays = 0, extension_rays = 0, shadow_rays = 0;
  uint64_t samples = 0, dropped_samples = 0;
  uint64_t trace_batches = 0;  ///< extension-ray intersection calls (average fill = rays / batches)
  ShadeStats shading;
  StageTimers timers;
  TracerCounters& operator+=(const TracerCounters& o);
};

class TileTracer {
 public:
  /// All references must outlive the tracer. Allocates the stream buffers once.
  TileTracer(const Bvh8& bvh, const ShadingData& shading, const Environment& env, const CameraFrame& camera,
             const TracerConfig& cfg);

  /// Traces every sample of the job; adds each pixel's sum of sample radiance into
  /// accum[((y - y0) * (x1 - x0) + (x - x0)) * 3 + c], summed in sample order. Each sample's
  /// radiance depends only on (pixel, sample), so the result does not depend on how the frame
  /// is cut into jobs, on threads, on earlier jobs, or on which rays were shaded together.
  void run(const TileJob& job, float* accum);

  const TracerCounters& counters() const { return counters_; }
  /// Bytes of stream storage this tracer holds (paths, rays + hits, output streams, sort).
  size_t stream_bytes() const;
  /// Bytes of the per-sample radiance buffer of the largest job run so far (not stream state:
  /// it is written once per finished path and read once at the end of the job).
  size_t sample_buffer_bytes() const { return sample_radiance_.capacity() * sizeof(float); }

 private:
  struct SampleCursor;
  size_t generate(SampleCursor& cursor, size_t max_new);
  void trace_and_shade();
  void resolve_shadows();
  void accumulate(const TileJob& job);
  void swap_in_extension_rays();
  void move_deferred_to_the_end(size_t from);
  void check_stream() const;
  void capture_traced(size_t traced);
  void capture_shadows(const RaySoA& rays, size_t count);

  const Bvh8& bvh_;
  const ShadingData& shading_;
  const Environment& env_;
  const CameraFrame& camera_;
  TracerConfig cfg_;

  PathBuffers path_buf_;
  PathStateSoA paths_;
  std::vector<uint32_t> free_slots_;
  /// The ray stream: [0, traced_count_) to be intersected (new extension and camera rays),
  /// [traced_count_, cur_count_) deferred by earlier shading stages, hits kept. The ray
  /// arrays are double-buffered with out_.ext.
  RayHitBuffers cur_;
  size_t cur_count_ = 0, traced_count_ = 0;
  ShadeOutBuffers out_;
  MaterialSorter sorter_;
  std::vector<uint32_t> hit_ids_, miss_ids_;  ///< sorted mode: hit_ids_ is shade_sorted's scratch
  std::vector<uint32_t> deferred_ids_;        ///< stream positions shade_sorted() deferred
  size_t deferred_count_ = 0;
  std::vector<float> sample_radiance_;        ///< the job's samples: [(pixel * spp + s) * 3 + c]
  aligned_vector<float> zeros_, infs_;
  std::vector<uint8_t> occluded_;
  std::vector<uint32_t> capture_bounce_;      ///< capture: per path slot, the bounce of its vertex being shaded
  TracerCounters counters_;
};

}  // namespace rs
