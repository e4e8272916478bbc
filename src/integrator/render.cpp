#include "integrator/render.h"
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include "core/error.h"
#include "core/timer.h"
#include "integrator/path_tracer.h"
#include "integrator/tile_tracer.h"
#include "simd/isa.h"

namespace rs {

const char* mode_name(RenderMode m) {
  switch (m) {
    case RenderMode::single: return "single";
    case RenderMode::packet: return "packet";
    case RenderMode::stream: return "stream";
  }
  return "?";
}

const char* traversal_name(StreamTraversal t) {
  switch (t) {
    case StreamTraversal::automatic: return "auto";
    case StreamTraversal::single: return "single";
    case StreamTraversal::drst: return "drst";
    case StreamTraversal::orst: return "orst";
  }
  return "?";
}

namespace {

constexpr int tile_size = 16;
/// A job (one task) holds about this many streams' worth of samples: several tiles at low spp.
/// A stream defers partial shading batches until the job's last stages, so its lanes idle
/// once per job instead of once per tile.
constexpr int job_streams = 4;
constexpr int max_job_tiles = 8;

/// SIMD width for packet / stream shading: the request, else the widest the CPU runs.
int resolve_width(int requested) {
  const int widest = isa_width(active_isa());
  if (requested == 0) return widest >= 8 ? widest : 8;
  if (requested != 8 && requested != 16) throw InputError("--simd must be 8 or 16");
  if (requested > widest) throw InputError("--simd " + std::to_string(requested) + " is not supported by this CPU");
  return requested;
}

TracerConfig make_config(const RenderSettings& s, int frame_width) {
  TracerConfig c;
  c.frame_width = frame_width;
  c.tile_size = tile_size;
  c.shade.seed = s.seed;
  c.shade.max_depth = uint32_t(s.max_depth);
  c.check_invariants = s.check_invariants;
  c.capture = s.capture;
  switch (s.mode) {
    case RenderMode::single:  // the PathTracer: one path at a time (capacity 1 sizes its jobs)
      c.capacity = 1;
      c.kernel = Kernel::single;
      c.shade_isa = Isa::scalar;
      break;
    case RenderMode::packet: {
      const int w = resolve_width(s.simd_width);
      c.capacity = size_t(w);
      c.kernel = w == 16 ? Kernel::packet16 : Kernel::packet8;
      c.shade_isa = w == 16 ? Isa::avx512 : Isa::avx2;
      break;
    }
    case RenderMode::stream: {
      const int w = resolve_width(s.simd_width);
      if (s.stream_size < 256 || s.stream_size > 16384) throw InputError("--stream-size must be in 256..16384");
      c.capacity = size_t(s.stream_size);
      c.kernel = stream_traversal_kernel(s.traversal);
      c.shade_isa = w == 16 ? Isa::avx512 : Isa::avx2;
      c.sort_by_material = true;
      c.regenerate = s.regenerate;
      c.merge_tails = s.merge_tails;
      c.defer_tails = s.defer_tails;
      break;
    }
  }
  if (!kernel_available(c.kernel, active_isa()))
    throw InputError(std::string("traversal kernel ") + kernel_name(c.kernel) + " is not available on this CPU");
  return c;
}

}  // namespace

Kernel render_traversal_kernel(const RenderSettings& s) { return make_config(s, s.width).kernel; }

Kernel stream_traversal_kernel(StreamTraversal t) {
  switch (t) {
    case StreamTraversal::single: return Kernel::single;
    case StreamTraversal::drst: return Kernel::drst;
    case StreamTraversal::orst: return Kernel::orst;
    case StreamTraversal::automatic: break;
  }
  return kernel_available(Kernel::orst, active_isa()) ? Kernel::orst : Kernel::single;
}

RenderOutput render(const Scene& scene, const Bvh8& bvh, const RenderSettings& s, const ProgressFn& progress,
                    const std::atomic<bool>* cancel) {
  if (s.width < 1 || s.height < 1) throw InputError("render: resolution must be at least 1x1");
  if (s.spp < 1) throw InputError("render: spp must be at least 1");
  if (s.max_depth < 1) throw InputError("render: max depth must be at least 1");
  Region region{0, 0, s.width, s.height};
  if (s.region) {
    region = *s.region;
    if (region.x0 < 0 || region.y0 < 0 || region.x1 > s.width || region.y1 > s.height || region.x0 >= region.x1 ||
        region.y0 >= region.y1)
      throw InputError("--region must lie inside the " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                       " frame with x0 < x1 and y0 < y1");
  }
  const TracerConfig cfg = make_config(s, s.width);

  Environment env;
  RenderOutput result;
  if (!s.env_map.empty())
    env = Environment::from_exr(s.env_map, s.env_scale);
  else if (s.sky)
    env = Environment::constant(*s.sky);
  else if (scene.lights.empty()) {
    env = Environment::constant(Vec3(s.env_scale));
    result.stats.env_default_white = true;
  }
  const ShadingData shading(scene, env.light());  // env is sampled by next-event estimation too
  const CameraFrame camera(scene.camera, s.width, s.height);

  // Tiles over the region, rendered in passes of `pass_spp(k)` samples per tile. Passes keep
  // jobs independent (each job renders a pass's samples of its tiles on its own), and the image
  // is always that of whole passes: cancellation and the time limit abandon the pass in flight
  // (within one job's work) and keep the passes before it. A pass must hold several streams' worth of
  // samples per tile for path regeneration to draw new samples from; the first pass is kept
  // short (two streams' worth) so that a first image exists early, then passes double.
  const int tiles_x = (region.width() + tile_size - 1) / tile_size;
  const int tiles_y = (region.height() + tile_size - 1) / tile_size;
  const size_t tile_count = size_t(tiles_x) * size_t(tiles_y);
  // A pass's jobs: runs of tiles along a tile row, each about job_streams streams of samples.
  const auto make_jobs = [&](int spp) {
    const int per_job = std::clamp(job_streams * int(cfg.capacity) / (tile_size * tile_size * spp), 1, max_job_tiles);
    std::vector<TileJob> jobs;
    for (int y = region.y0; y < region.y1; y += tile_size)
      for (int x = region.x0; x < region.x1; x += per_job * tile_size)
        jobs.push_back({x, y, std::min(x + per_job * tile_size, region.x1), std::min(y + tile_size, region.y1), 0, 0});
    return jobs;
  };
  // Samples per tile of one wave of camera rays: a stream's worth, capped at a 2K stream's 8 spp
  // (jobs of several tiles fill larger streams). The first pass is two waves: behind the default
  // 8K stream it would otherwise be 64 spp of the whole frame before a first image exists.
  const int wave_spp = std::clamp(int(cfg.capacity) / (tile_size * tile_size), 1, 8);
  const int max_pass_spp = std::max(4 * wave_spp, 16);
  const auto pass_spp = [&](int k) { return std::min(max_pass_spp, (2 * wave_spp) << std::min(k, 16)); };
  size_t passes = 0;
  for (int done = 0; done < s.spp; done += pass_spp(int(passes++))) {}

  const int rw = region.width(), rh = region.height();
  std::vector<float> sum(size_t(rw) * rh * 3, 0.0f), pass(sum.size());
  tbb::enumerable_thread_specific<std::unique_ptr<JobTracer>> tracers;
  const auto make_tracer = [&]() -> std::unique_ptr<JobTracer> {
    if (s.mode == RenderMode::single) return std::make_unique<PathTracer>(bvh, shading, env, camera, cfg.shade, s.width, cfg.capture);
    return std::make_unique<TileTracer>(bvh, shading, env, camera, cfg);
  };
  tbb::enumerable_thread_specific<std::vector<float>> scratch;

  Stopwatch clock;
  const double cpu_start = process_cpu_seconds();
  int done_spp = 0;
  std::atomic<size_t> tiles_done{0};  // for progress
  std::atomic<uint64_t> rays_done{0};
  std::mutex progress_mutex;
  uint64_t discarded_samples = 0;  // traced in the abandoned pass, not in the image
  const auto accumulated_samples = [&] {
    uint64_t n = 0;
    for (const auto& t : tracers) n += t->counters().samples + t->counters().dropped_samples;
    return n;
  };
  // Stops after the first pass is in: Ctrl-C before that still gets a first image.
  const auto stop = [&] {
    return done_spp > 0 && ((cancel && cancel->load()) || (s.time_limit > 0 && clock.seconds() >= s.time_limit));
  };
  for (int k = 0; done_spp < s.spp && !stop(); ++k) {
    const int s0 = s.sample_begin + done_spp, s1 = s0 + std::min(pass_spp(k), s.spp - done_spp);
    std::atomic<bool> abandoned{false};
    const uint64_t samples_before = accumulated_samples();
    const std::vector<TileJob> jobs = make_jobs(s1 - s0);
    tbb::parallel_for(size_t(0), jobs.size(), [&](size_t t) {
      if (abandoned.load(std::memory_order_relaxed) || stop()) {
        abandoned = true;
        return;
      }
      std::unique_ptr<JobTracer>& tracer = tracers.local();
      if (!tracer) tracer = make_tracer();
      TileJob job = jobs[t];
      job.s0 = s0;
      job.s1 = s1;
      std::vector<float>& acc = scratch.local();
      const int tw = job.x1 - job.x0, th = job.y1 - job.y0;
      acc.assign(size_t(tw) * th * 3, 0.0f);
      const auto rays_of = [](const TracerCounters& c) { return c.camera_rays + c.extension_rays + c.shadow_rays; };
      const uint64_t rays_before = rays_of(tracer->counters());
      tracer->run(job, acc.data());
      if (progress) {
        // Only this thread reads its tracer's counters; the totals go through atomics.
        const uint64_t rays = rays_done.fetch_add(rays_of(tracer->counters()) - rays_before) +
                              rays_of(tracer->counters()) - rays_before;
        const size_t job_tiles = size_t((tw + tile_size - 1) / tile_size);
        const size_t done = tiles_done.fetch_add(job_tiles) + job_tiles;
        std::unique_lock<std::mutex> lock(progress_mutex, std::try_to_lock);
        if (lock.owns_lock()) progress(double(done) / double(tile_count * passes), rays);
      }
      // Each pixel belongs to one job: no two tasks write the same entries.
      for (int y = 0; y < th; ++y)
        std::copy_n(acc.data() + size_t(y) * tw * 3, size_t(tw) * 3,
                    pass.data() + (size_t(job.y0 - region.y0 + y) * rw + (job.x0 - region.x0)) * 3);
    });
    if (abandoned) {
      discarded_samples = accumulated_samples() - samples_before;
      break;
    }
    for (size_t i = 0; i < sum.size(); ++i) sum[i] += pass[i];
    done_spp = s1 - s.sample_begin;
  }
  RenderStats& st = result.stats;
  st.render_seconds = clock.seconds();
  st.render_cpu_seconds = process_cpu_seconds() - cpu_start;
  st.spp_done = done_spp;

  TracerCounters total;
  for (const auto& t : tracers) {
    total += t->counters();
    st.stream_bytes_per_thread = std::max(st.stream_bytes_per_thread, t->stream_bytes());
    st.sample_buffer_bytes_per_thread = std::max(st.sample_buffer_bytes_per_thread, t->sample_buffer_bytes());
  }
  st.camera_rays = total.camera_rays;
  st.extension_rays = total.extension_rays;
  st.shadow_rays = total.shadow_rays;
  st.lanes_active = total.shading.lanes_active;
  st.lanes_executed = total.shading.lanes_executed;
  st.merged_batches = total.shading.merged_batches;
  st.deferred_hits = total.shading.deferred;
  st.deferred_again = total.shading.deferred_again;
  st.shading_batches = total.shading.batches;
  st.samples_accumulated = total.samples + total.dropped_samples - discarded_samples;
  st.dropped_samples = total.dropped_samples;
  st.trace_batches = total.trace_batches;
  st.simd_width = isa_width(cfg.shade_isa);  // 1 in single mode: one shading point per call
  // Stage cycles are summed over threads; report each stage's share of the wall time.
  const double all = double(total.timers.total());
  auto share = [&](Stage g) { return all > 0 ? st.render_seconds * double(total.timers.cycles[int(g)]) / all : 0.0; };
  st.t_ray_generation = share(Stage::ray_generation);
  st.t_intersection = share(Stage::intersection);
  st.t_sorting = share(Stage::sorting);
  st.t_shading = share(Stage::shading);
  st.t_shadow = share(Stage::shadow);
  st.t_accumulation = share(Stage::accumulation);

  result.film = Film(rw, rh);
  const float inv = done_spp > 0 ? 1.0f / float(done_spp) : 0.0f;
  for (size_t i = 0; i < sum.size(); ++i) result.film.rgb[i] = sum[i] * inv;
  return result;
}

}  // namespace rs
