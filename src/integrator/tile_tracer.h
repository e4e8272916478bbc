// Packet and stream mode: one TileTracer per thread keeps a local, compact SoA stream of
// `capacity` paths and runs each bounce through the stages of Áfra et al. 2016, one function per
// stage over explicit queues (the shape of pbrt-v4's wavefront integrator):
//
//   camera rays -> trace_extension_rays -> sort_by_material / split_hits -> shade_hits
//       (hits)         (hit and escaped-ray queues)           (next rays, shadow rays,
//                                                              finished paths, deferred hits)
//   -> handle_escaped_rays -> trace_shadow_rays -> finish_paths -> start_next_bounce
//      (environment + MIS;     (unoccluded          (per-sample       (next rays + deferred hits
//       finished paths)         contributions)       radiance)         become the stream)
//
// with optional path regeneration. The modes differ only in their TracerConfig:
//   packet: capacity W,        packet8/16 kernel,       SIMD shading once per material in the packet
//   stream: capacity 256..16K, single/DRST/ORST kernel, counting sort + SIMD shading per material
//           (remainders merged per shader kind; each kind's partial last batch kept in the
//           stream until later stages' hits fill it)
// Single mode is the plain path tracer of path_tracer.h.
#pragma once
#include <cstdint>
#include <vector>
#include "bvh/bvh8.h"
#include "integrator/environment.h"
#include "integrator/job_tracer.h"
#include "integrator/ray_capture.h"
#include "scene/camera.h"
#include "shade/counting_sort.h"
#include "shade/path_state.h"
#include "shade/shade.h"
#include "shade/shading_data.h"
#include "traverse/traverse.h"

namespace rs {

struct TracerConfig {
  size_t capacity = 8192;       ///< paths in flight in the local stream (RenderSettings::stream_size)
  Kernel kernel = Kernel::single;
  Isa shade_isa = Isa::scalar;
  bool sort_by_material = false;
  bool merge_tails = true;      ///< sorted mode: shade material remainders together per shader kind
  bool defer_tails = true;      ///< sorted mode: keep each partial last batch in the stream for later stages' hits
  bool regenerate = false;      ///< top the stream up with new camera paths after every bounce
  int frame_width = 0;          ///< full-frame width: pixel index = y * frame_width + x
  int tile_size = 16;           ///< a wave of camera rays covers one tile_size^2 tile at capacity / tile_size^2 spp
  ShadeConfig shade;
  /// Verify the stream after every bounce (compact, no path lost or duplicated); throws
  /// std::logic_error on a violation. O(capacity) per bounce: for tests.
  bool check_invariants = false;
  /// render --capture-rays: every traced ray and its result go here too (null: off).
  RayCapture* capture = nullptr;
};

/// --stats times every bounce of a stream of at least timed_rays_per_bounce paths; of a packet
/// every timed_packet_bounce_interval-th bounce, as a dozen timer reads per bounce of a few rays
/// would cost several per cent of packet mode (bench/RESULTS.md). A prime, so that the timed
/// bounces do not line up with a packet's bounce count.
constexpr size_t timed_rays_per_bounce = 256;
constexpr uint64_t timed_packet_bounce_interval = 17;

class TileTracer final : public JobTracer {
 public:
  /// All references must outlive the tracer. Allocates the stream buffers once.
  TileTracer(const Bvh8& bvh, const ShadingData& shading, const Environment& env, const CameraFrame& camera,
             const TracerConfig& cfg);

  /// See JobTracer::run. The image does not depend on which rays were shaded together either.
  void run(const TileJob& job, float* accum) override;

  /// Sum of the capacities of the stream's buffers, as allocated: path state, rays + hits, the
  /// output queues, sort buffers, id queues, the free-slot list, the occlusion flags and the
  /// traversal kernel's per-thread scratch (DRST/ORST), read on the tracer's thread after a job.
  size_t stream_bytes() const override;
  /// The per-sample radiance buffer of the largest job so far (not stream state: it is written
  /// once per finished path and read once at the end of the job).
  size_t sample_buffer_bytes() const override { return sample_radiance_.capacity() * sizeof(float); }

 private:
  struct SampleCursor;
  /// Ray ids (positions in the current stream) that a stage hands to the next.
  struct IdQueue {
    const uint32_t* ids = nullptr;
    size_t count = 0;
  };

  size_t generate_camera_rays(SampleCursor& cursor, size_t max_new);
  void trace_extension_rays();
  IdQueue sort_by_material();
  IdQueue split_hits();
  void shade_hits();
  void handle_escaped_rays(IdQueue escaped);
  void trace_shadow_rays();
  void finish_paths(const TileJob& job);
  void start_next_bounce();
  void move_deferred_to_the_end(size_t from);
  void check_stream() const;
  /// Charges its scope to stage s when this bounce is timed (for the bounces left out too).
  StageScope stage_timer(Stage s) { return StageScope(counters_.timers, s, timed_ ? timed_bounce_interval_ : 0); }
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
  /// arrays are double-buffered with the next-ray queue out_.out.ext.
  RayHitBuffers cur_;
  size_t cur_count_ = 0, traced_count_ = 0;
  // Queues of one bounce: hits (sorter_'s material ranges, or hit_ids_ unsorted), escaped rays
  // (the sorter's miss range, or miss_ids_); shading fills the next rays, shadow rays and
  // finished paths of out_ and the deferred hits in deferred_ids_.
  MaterialSorter sorter_;
  std::vector<uint32_t> hit_ids_, miss_ids_;  ///< sorted mode: hit_ids_ is shade_sorted's scratch, no miss_ids_
  size_t hit_count_ = 0;
  ShadeOutBuffers out_;
  std::vector<uint32_t> deferred_ids_;
  size_t deferred_count_ = 0;
  size_t kernel_scratch_ = 0;  ///< kernel_scratch_bytes() on this tracer's thread, largest after a job
  std::vector<float> sample_radiance_;  ///< the job's samples: [(pixel * spp + s) * 3 + c]
  aligned_vector<float> zeros_, infs_;
  std::vector<uint8_t> occluded_;
  uint64_t bounces_ = 0, timed_bounce_interval_ = 1;
  bool timed_ = true;  ///< whether the stages of the current bounce are timed
  std::vector<uint32_t> capture_bounce_;  ///< capture: per path slot, the bounce of its vertex being shaded
};

}  // namespace rs
