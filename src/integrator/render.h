// Rendering entry point shared by the three modes (single, packet, stream).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include "bvh/bvh8.h"
#include "image/film.h"
#include "integrator/ray_capture.h"
#include "scene/scene.h"
#include "traverse/traverse.h"

namespace rs {

enum class RenderMode { single, packet, stream };
/// Stream-mode traversal of extension and shadow rays. automatic: ORST, the fastest measured on
/// the shared interiors (bench/RESULTS.md section 9), where the ISA has stream kernels (AVX2 and
/// up), else the single-ray kernel (RS_FORCE_ISA=scalar).
enum class StreamTraversal { automatic, single, drst, orst };

const char* mode_name(RenderMode m);
const char* traversal_name(StreamTraversal t);

/// Crop window of the full frame in pixels, x1 / y1 exclusive.
struct Region {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

struct RenderSettings {
  int width = 640, height = 360;
  int spp = 16;
  int sample_begin = 0;          ///< first sample index (for --sample-range); renders [begin, begin + spp)
  int max_depth = 8;             ///< maximum number of bounces (path vertices after the camera)
  uint32_t seed = 0;
  int threads = 0;               ///< 0 = all hardware threads
  RenderMode mode = RenderMode::stream;
  StreamTraversal traversal = StreamTraversal::automatic;
  int simd_width = 0;            ///< packet / stream shading width: 8 or 16; 0 = widest available
  int stream_size = 8192;
  /// stream mode: top the stream up with new camera paths every bounce. The image is the same
  /// bit for bit either way (each sample's radiance depends only on its pixel and sample, summed
  /// in sample order); a full stream gives ORST more rays per node (bench/RESULTS.md section 9).
  bool regenerate = true;
  bool merge_tails = true;       ///< stream mode: shade material remainders together per shader kind
  bool defer_tails = true;       ///< stream mode: partial shading batches wait for later stages' hits
  std::optional<Region> region;  ///< crop of the full width x height frame
  std::string env_map;           ///< equirectangular EXR environment, empty = none
  float env_scale = 1.0f;
  std::optional<Vec3> sky;       ///< uniform environment radiance (instead of env_map), also with lights
  double time_limit = 0.0;       ///< seconds; 0 = none (progressive passes until the limit)
  bool check_invariants = false; ///< verify stream compaction every bounce (tests; slow)
  RayCapture* capture = nullptr; ///< collects the traced rays and their results (--capture-rays)
};

/// Per-stage times and counters, as written by `render --stats` (see README).
struct RenderStats {
  uint64_t camera_rays = 0, extension_rays = 0, shadow_rays = 0;
  uint64_t lanes_active = 0, lanes_executed = 0;
  uint64_t shading_batches = 0, merged_batches = 0;  ///< SIMD shading calls; of them, merged kind tails
  uint64_t deferred_hits = 0;        ///< hits left for a later stage (shaded then, counted once in lanes_active)
  uint64_t deferred_again = 0;       ///< of deferred_hits, hits that had been deferred before
  double render_seconds = 0;
  double render_cpu_seconds = 0;     ///< CPU time of the process during the render, all threads
  double t_ray_generation = 0, t_intersection = 0, t_sorting = 0, t_shading = 0, t_shadow = 0, t_accumulation = 0;
  uint64_t samples_accumulated = 0;  ///< path samples that reached the image (width x height x spp)
  uint64_t dropped_samples = 0;      ///< of those, samples dropped as NaN/Inf
  int spp_done = 0;                  ///< samples per pixel actually reached (time limit / interrupt)
  size_t stream_bytes_per_thread = 0;
  size_t sample_buffer_bytes_per_thread = 0;  ///< per-sample radiance of a job (summed in sample order)
  uint64_t trace_batches = 0;        ///< extension-ray intersection calls
  int simd_width = 1;                ///< shading width used (1 in single mode)
  bool env_default_white = false;    ///< the scene had no light; lit by a uniform white environment
  uint64_t total_rays() const { return camera_rays + extension_rays + shadow_rays; }
};

/// Progress callback: fraction done in [0, 1] and rays traced so far. Called from one thread.
using ProgressFn = std::function<void(double fraction, uint64_t rays)>;

struct RenderOutput {
  Film film;  ///< region size when a region is set, else width x height
  RenderStats stats;
};

/// Renders scene (whose BVH is bvh) with settings. `cancel` (optional), once set, stops the
/// render within one tile's work once the first pass is done; the image and stats.spp_done
/// are those of the passes completed (the pass in flight is dropped). Throws InputError on bad settings.
/// The traversal kernel a render with settings s traces with.
Kernel render_traversal_kernel(const RenderSettings& s);
/// The kernel of a stream-mode traversal, automatic resolved for the active ISA.
Kernel stream_traversal_kernel(StreamTraversal t);

RenderOutput render(const Scene& scene, const Bvh8& bvh, const RenderSettings& settings,
                    const ProgressFn& progress = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace rs
