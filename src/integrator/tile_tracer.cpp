#include "integrator/tile_tracer.h"
#include <algorithm>
#include <cmath>
#include "core/error.h"
#include "core/rng.h"

namespace rs {

TracerCounters& TracerCounters::operator+=(const TracerCounters& o) {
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

/// Walks the (pixel, sample) pairs of a job: tile by tile (tile_size^2 pixels, row-major
/// over the job), and inside a tile samples in chunks of `chunk` per pixel, the tile's pixels
/// in row order inside a chunk, so that one stream holds a whole tile at a few spp
/// (16 x 16 pixels x 8 spp = 2048 rays, the paper's default).
struct TileTracer::SampleCursor {
  const TileJob& job;
  int tile, chunk;
  int tx = 0, ty = 0;  ///< current tile's origin
  int chunk_begin, pixel = 0, s = 0;
  SampleCursor(const TileJob& j, int tile_size, int c)
      : job(j), tile(tile_size), chunk(c), tx(j.x0), ty(j.y0), chunk_begin(j.s0) {}
  bool done() const { return ty >= job.y1; }
  /// At the first pair of a chunk (a new wave of samples).
  bool at_chunk_start() const { return pixel == 0 && s == 0; }
  /// Current pair, then advance.
  void next(int& x, int& y, int& sample) {
    const int tw = std::min(tile, job.x1 - tx), tp = tw * std::min(tile, job.y1 - ty);
    x = tx + pixel % tw;
    y = ty + pixel / tw;
    sample = chunk_begin + s;
    const int chunk_len = std::min(chunk, job.s1 - chunk_begin);
    if (++s < chunk_len) return;
    s = 0;
    if (++pixel < tp) return;
    pixel = 0;
    chunk_begin += chunk_len;
    if (chunk_begin < job.s1) return;
    chunk_begin = job.s0;
    tx += tile;
    if (tx < job.x1) return;
    tx = job.x0;
    ty += tile;
  }
};

TileTracer::TileTracer(const Bvh8& bvh, const ShadingData& shading, const Environment& env, const CameraFrame& camera,
                       const TracerConfig& cfg)
    : bvh_(bvh), shading_(shading), env_(env), camera_(camera), cfg_(cfg) {
  RS_CHECK(cfg_.capacity >= 1, "stream capacity");
  const size_t n = cfg_.capacity;
  path_buf_.resize(n);
  paths_ = path_buf_.view();
  // Ray buffers trade places with the extension output stream each bounce, so both carry the
  // pack-store slack.
  cur_.resize(n + compress_slack);
  out_.resize(n);
  hit_ids_.resize(n);
  miss_ids_.resize(n);
  deferred_ids_.resize(n);
  zeros_.assign(n + compress_slack, 0.0f);
  infs_.assign(n + compress_slack, inf);
  occluded_.resize(n + compress_slack);
  if (cfg_.capture) capture_bounce_.resize(n);
}

size_t TileTracer::stream_bytes() const {
  const size_t n = cfg_.capacity, cap = n + compress_slack;
  size_t b = 0;
  b += n * (3 + 3 + 1) * sizeof(float) + n * 3 * sizeof(uint32_t);  // path state
  b += cap * (3 + 3 + 3) * sizeof(float) + cap * 2 * sizeof(uint32_t); // rays + hits
  b += cap * (6 * sizeof(float) + sizeof(uint32_t));                   // extension out
  b += cap * (10 * sizeof(float) + sizeof(uint32_t));                  // shadow out
  b += cap * sizeof(uint32_t);                                         // finished
  b += 3 * n * sizeof(uint32_t) + 2 * cap * sizeof(float);             // hit/miss/deferred ids, tnear/tfar
  b += 2 * n * sizeof(uint32_t) + cap;                                 // sort keys + ids, occlusion flags
  return b;
}

size_t TileTracer::generate(SampleCursor& cursor, size_t max_new) {
  StageScope scope(counters_.timers, Stage::ray_generation);
  size_t made = 0;
  // Without regeneration a call starts one wave and stops at its chunk's end, also where the
  // stream could hold more (a tile cut by the frame or a crop).
  while (made < max_new && !cursor.done() && !free_slots_.empty() &&
         !(made > 0 && !cfg_.regenerate && cursor.at_chunk_start())) {
    int x, y, s;
    cursor.next(x, y, s);
    const uint32_t slot = free_slots_.back();
    free_slots_.pop_back();
    const uint32_t pixel = uint32_t(y) * uint32_t(cfg_.frame_width) + uint32_t(x);
    // Box filter: a uniform position inside the pixel, keyed like every other random decision.
    const float jx = rng_uniform(cfg_.shade.seed, pixel, uint32_t(s), 0, shade_dim::first_free);
    const float jy = rng_uniform(cfg_.shade.seed, pixel, uint32_t(s), 0, shade_dim::first_free + 1);
    const Ray r = camera_.generate(float(x) + jx, float(y) + jy);
    const size_t i = cur_count_++;
    cur_.org[0][i] = r.org.x; cur_.org[1][i] = r.org.y; cur_.org[2][i] = r.org.z;
    cur_.dir[0][i] = r.dir.x; cur_.dir[1][i] = r.dir.y; cur_.dir[2][i] = r.dir.z;
    cur_.path[i] = slot;
    for (int c = 0; c < 3; ++c) {
      paths_.throughput[c][slot] = 1.0f;
      paths_.radiance[c][slot] = 0.0f;
    }
    paths_.pixel[slot] = pixel;
    paths_.sample[slot] = uint32_t(s);
    paths_.bounce[slot] = 0;
    paths_.prev_pdf[slot] = 0.0f;
    ++made;
  }
  counters_.camera_rays += made;
  move_deferred_to_the_end(cur_count_ - made);
  return made;
}

void TileTracer::move_deferred_to_the_end(size_t from) {
  // Rays appended at [from, cur_count_) follow the deferred block [traced_count_, from): rotate
  // them in front of it, so that the rays to intersect stay one contiguous range.
  if (from > traced_count_ && cur_count_ > from) {
    const auto rot = [&](auto& a) { std::rotate(a.begin() + traced_count_, a.begin() + from, a.begin() + cur_count_); };
    for (int c = 0; c < 3; ++c) {
      rot(cur_.org[c]);
      rot(cur_.dir[c]);
    }
    rot(cur_.path);
    rot(cur_.t);
    rot(cur_.u);
    rot(cur_.v);
    rot(cur_.prim);
  }
  traced_count_ += cur_count_ - from;
}

void TileTracer::trace_and_shade() {
  const size_t n = cur_count_, traced = traced_count_;
  const RaySoA rays{cur_.org[0].data(), cur_.org[1].data(), cur_.org[2].data(), cur_.dir[0].data(),
                    cur_.dir[1].data(), cur_.dir[2].data(), zeros_.data(),      infs_.data()};
  const HitSoA hits{cur_.t.data(), cur_.u.data(), cur_.v.data(), cur_.prim.data()};
  {
    StageScope scope(counters_.timers, Stage::intersection);
    if (traced > 0) {  // the rest are deferred hits
      intersect_stream(cfg_.kernel, bvh_, rays, nullptr, traced, hits);
      ++counters_.trace_batches;
    }
  }
  if (cfg_.capture) capture_traced(traced);  // hook: extension and camera rays, every mode
  const RayHitSoA rh = cur_.view();
  const ShadingContext& ctx = shading_.context();
  out_.clear();
  ShadeStats stats;
  size_t misses = 0;
  const uint32_t* miss_ids = miss_ids_.data();
  deferred_count_ = 0;
  if (cfg_.sort_by_material) {
    {
      StageScope scope(counters_.timers, Stage::sorting);
      sorter_.sort(cur_.prim.data(), n, ctx.geom.material, ctx.material_count, ctx.sort_rank);
    }
    StageScope scope(counters_.timers, Stage::shading);
    // hit_ids_ is free in sorted mode: it collects the tails merged by shader kind. Partial
    // batches wait for a later stage's hits, unless this stage has no new rays (nothing else
    // is left to shade with them); the rays that waited, [traced, n), go first.
    uint32_t* defer = cfg_.defer_tails && traced > 0 ? deferred_ids_.data() : nullptr;
    deferred_count_ = shade_sorted(cfg_.shade_isa, ctx, cfg_.shade, sorter_, cfg_.merge_tails, hit_ids_.data(),
                                   hit_ids_.size(), rh, paths_, out_.out, stats, defer, uint32_t(traced));
    misses = sorter_.end(ctx.material_count) - sorter_.begin(ctx.material_count);
    miss_ids = sorter_.ids() + sorter_.begin(ctx.material_count);
  } else {
    StageScope scope(counters_.timers, Stage::shading);
    size_t hit_count = 0;
    for (uint32_t i = 0; i < n; ++i) {
      if (cur_.prim[i] == invalid_prim)
        miss_ids_[misses++] = i;
      else
        hit_ids_[hit_count++] = i;
    }
    if (hit_count == 1)
      shade(cfg_.shade_isa, ctx, cfg_.shade, ctx.geom.material[cur_.prim[hit_ids_[0]]], hit_ids_.data(), 1, rh,
            paths_, out_.out, stats);
    else if (hit_count > 1)
      shade_mixed(cfg_.shade_isa, ctx, cfg_.shade, hit_ids_.data(), hit_count, rh, paths_, out_.out, stats);
  }
  if (cfg_.scalar_lane_accounting) {
    const uint64_t shaded = n - misses;  // unsorted modes defer nothing
    stats.lanes_active = shaded;
    stats.lanes_executed = shaded * uint64_t(cfg_.scalar_lane_accounting);
  }
  counters_.shading += stats;

  // Misses see the environment and end. A BSDF-sampled ray (prev_pdf > 0) is weighted by the
  // power heuristic against next-event estimation of the environment (ctx.env.select_prob > 0);
  // camera rays and delta bounces get weight 1.
  StageScope scope(counters_.timers, Stage::accumulation);
  FinishedOut& fin = out_.out.finished;
  const EnvLightView& ev = ctx.env;
  for (size_t k = 0; k < misses; ++k) {
    const uint32_t i = miss_ids[k], p = cur_.path[i];
    if (!env_.black()) {
      const Vec3 d{cur_.dir[0][i], cur_.dir[1][i], cur_.dir[2][i]};
      const Vec3 le = env_.radiance(d);
      float w = 1.0f;
      const float prev_pdf = paths_.prev_pdf[p];
      if (prev_pdf > 0.0f && ev.select_prob > 0.0f) {
        const float pdf_light = ev.select_prob * env_pdf(ev, d);
        w = prev_pdf * prev_pdf / (prev_pdf * prev_pdf + pdf_light * pdf_light);
      }
      for (int c = 0; c < 3; ++c) paths_.radiance[c][p] += paths_.throughput[c][p] * le[c] * w;
    }
    fin.path[fin.count++] = p;
  }
}

void TileTracer::resolve_shadows() {
  ShadowStreamOut& sh = out_.out.shadow;
  if (sh.count == 0) return;
  counters_.shadow_rays += sh.count;
  const RaySoA rays{sh.org[0], sh.org[1], sh.org[2], sh.dir[0], sh.dir[1], sh.dir[2], zeros_.data(), sh.tfar};
  {
    StageScope scope(counters_.timers, Stage::shadow);
    occluded_stream(cfg_.kernel, bvh_, rays, nullptr, sh.count, occluded_.data());
  }
  if (cfg_.capture) capture_shadows(rays, sh.count);  // hook: shadow rays, every mode
  StageScope scope(counters_.timers, Stage::accumulation);
  for (size_t i = 0; i < sh.count; ++i) {
    if (occluded_[i]) continue;
    const uint32_t p = sh.path[i];
    for (int c = 0; c < 3; ++c) paths_.radiance[c][p] += sh.contrib[c][i];
  }
}

void TileTracer::accumulate(const TileJob& job) {
  StageScope scope(counters_.timers, Stage::accumulation);
  const FinishedOut& fin = out_.out.finished;
  // Each finished path stores its radiance in its (pixel, sample) slot; run() sums a pixel's
  // slots in sample order at the end of the job. Which stage a path finishes in depends on
  // the rest of the stream (merged and deferred remainders), so summing in finishing order
  // would make the image depend on the tiling (--region) and on the shading schedule.
  const uint32_t spp = uint32_t(job.s1 - job.s0), s0 = uint32_t(job.s0);
  const uint32_t tw = uint32_t(job.x1 - job.x0), fw = uint32_t(cfg_.frame_width);
  for (size_t k = 0; k < fin.count; ++k) {
    const uint32_t p = fin.path[k];
    const float r = paths_.radiance[0][p], g = paths_.radiance[1][p], b = paths_.radiance[2][p];
    free_slots_.push_back(p);
    // A NaN/Inf sample (a numerical failure in a BSDF) must not poison the pixel: drop and count
    // it (its slot stays 0).
    if (!(std::isfinite(r) && std::isfinite(g) && std::isfinite(b))) {
      ++counters_.dropped_samples;
      continue;
    }
    const uint32_t px = paths_.pixel[p] % fw - uint32_t(job.x0), py = paths_.pixel[p] / fw - uint32_t(job.y0);
    float* dst = sample_radiance_.data() + ((size_t(py) * tw + px) * spp + (paths_.sample[p] - s0)) * 3;
    dst[0] = r;
    dst[1] = g;
    dst[2] = b;
    ++counters_.samples;
  }
}

void TileTracer::swap_in_extension_rays() {
  // Double buffering: the extension rays just appended become the stream to trace, and the old
  // stream's storage becomes the next output buffer.
  RayStreamOut& ext = out_.out.ext;
  // Deferred rays follow the new extension rays and keep their hits. The shadow stream's
  // buffers are free again after resolve_shadows(): they hold those hits meanwhile.
  const size_t base = ext.count, d = deferred_count_;
  float* const t = out_.sh_dir[0].data();
  float* const u = out_.sh_dir[1].data();
  float* const v = out_.sh_dir[2].data();
  uint32_t* const prim = out_.sh_path.data();
  for (size_t j = 0; j < d; ++j) {
    const uint32_t i = deferred_ids_[j];
    t[j] = cur_.t[i];
    u[j] = cur_.u[i];
    v[j] = cur_.v[i];
    prim[j] = cur_.prim[i];
    for (int c = 0; c < 3; ++c) {
      out_.ext_org[c][base + j] = cur_.org[c][i];
      out_.ext_dir[c][base + j] = cur_.dir[c][i];
    }
    out_.ext_path[base + j] = cur_.path[i];
  }
  for (int c = 0; c < 3; ++c) {
    std::swap(cur_.org[c], out_.ext_org[c]);
    std::swap(cur_.dir[c], out_.ext_dir[c]);
    ext.org[c] = out_.ext_org[c].data();
    ext.dir[c] = out_.ext_dir[c].data();
  }
  std::swap(cur_.path, out_.ext_path);
  ext.path = out_.ext_path.data();
  traced_count_ = base;
  cur_count_ = base + d;
  std::copy_n(t, d, cur_.t.begin() + base);
  std::copy_n(u, d, cur_.u.begin() + base);
  std::copy_n(v, d, cur_.v.begin() + base);
  std::copy_n(prim, d, cur_.prim.begin() + base);
  deferred_count_ = 0;
  counters_.extension_rays += ext.count;
}

void TileTracer::check_stream() const {
  // Every slot is either free or owned by exactly one ray of the stream: nothing lost, nothing
  // duplicated, and the stream is compact (exactly cur_count_ rays, no gaps).
  std::vector<uint8_t> owner(cfg_.capacity, 0);
  for (uint32_t s : free_slots_) {
    RS_CHECK(s < cfg_.capacity && !owner[s], "free slot out of range or listed twice");
    owner[s] = 1;
  }
  for (size_t i = 0; i < cur_count_; ++i) {
    const uint32_t p = cur_.path[i];
    RS_CHECK(p < cfg_.capacity && !owner[p], "stream ray with a free or duplicated path slot");
    owner[p] = 2;
  }
  RS_CHECK(free_slots_.size() + cur_count_ == cfg_.capacity, "path slots lost");
  RS_CHECK(traced_count_ <= cur_count_, "deferred block out of range");
  for (size_t i = traced_count_; i < cur_count_; ++i)
    RS_CHECK(cur_.prim[i] != invalid_prim, "deferred ray without its hit");
}

void TileTracer::capture_traced(size_t traced) {
  // Rays [0, traced) were just intersected; their paths' bounce is the one of the vertex they
  // hit, which is shaded (and casts its shadow ray) in this stage or, deferred, a later one.
  std::vector<std::vector<CapturedRay>> by_bounce;
  for (size_t i = 0; i < traced; ++i) {
    const uint32_t p = cur_.path[i], b = paths_.bounce[p];
    capture_bounce_[p] = b;
    if (by_bounce.size() <= b) by_bounce.resize(b + 1);
    CapturedRay r;
    r.ray = Ray{{cur_.org[0][i], cur_.org[1][i], cur_.org[2][i]}, 0.0f, {cur_.dir[0][i], cur_.dir[1][i], cur_.dir[2][i]}, inf};
    r.hit = Hit{cur_.t[i], cur_.u[i], cur_.v[i], cur_.prim[i]};
    r.pixel = paths_.pixel[p];
    r.sample = paths_.sample[p];
    by_bounce[b].push_back(r);
  }
  for (uint32_t b = 0; b < by_bounce.size(); ++b)
    if (!by_bounce[b].empty()) cfg_.capture->add(false, b, by_bounce[b]);
}

void TileTracer::capture_shadows(const RaySoA& rays, size_t count) {
  const uint32_t* path = out_.out.shadow.path;
  std::vector<std::vector<CapturedRay>> by_bounce;
  for (size_t i = 0; i < count; ++i) {
    const uint32_t p = path[i], b = capture_bounce_[p] + 1;
    if (by_bounce.size() <= b) by_bounce.resize(b + 1);
    CapturedRay r;
    r.ray = Ray{{rays.org_x[i], rays.org_y[i], rays.org_z[i]}, rays.tnear[i], {rays.dir_x[i], rays.dir_y[i], rays.dir_z[i]},
                rays.tfar[i]};
    r.occluded = occluded_[i];
    r.pixel = paths_.pixel[p];
    r.sample = paths_.sample[p];
    by_bounce[b].push_back(r);
  }
  for (uint32_t b = 0; b < by_bounce.size(); ++b)
    if (!by_bounce[b].empty()) cfg_.capture->add(true, b, by_bounce[b]);
}

void TileTracer::run(const TileJob& job, float* accum) {
  if (job.x1 <= job.x0 || job.y1 <= job.y0 || job.s1 <= job.s0) return;
  const size_t pixels = size_t(job.x1 - job.x0) * size_t(job.y1 - job.y0), spp = size_t(job.s1 - job.s0);
  sample_radiance_.assign(pixels * spp * 3, 0.0f);
  // Samples per wave from the full tile size, not this job's cut: a tile cut by the frame or a
  // --region crop runs the same waves as the full frame's tile.
  const int tile_pixels = cfg_.tile_size * cfg_.tile_size;
  SampleCursor cursor(job, cfg_.tile_size, std::max(1, int(cfg_.capacity) / std::max(1, tile_pixels)));
  free_slots_.clear();
  for (size_t i = cfg_.capacity; i-- > 0;) free_slots_.push_back(uint32_t(i));
  cur_count_ = traced_count_ = deferred_count_ = 0;
  generate(cursor, cfg_.capacity);
  while (cur_count_ > 0) {
    trace_and_shade();
    resolve_shadows();
    accumulate(job);
    swap_in_extension_rays();
    // Path regeneration tops the stream up every bounce; without it a new wave of camera
    // paths starts only when no new ray is left to trace (deferred rays may still wait: they
    // are shaded with the new wave's hits).
    if (cfg_.regenerate || traced_count_ == 0) generate(cursor, cfg_.capacity - cur_count_);
    if (cfg_.check_invariants) check_stream();
  }
  RS_CHECK(cursor.done() && free_slots_.size() == cfg_.capacity, "job ended with samples or paths left");
  StageScope scope(counters_.timers, Stage::accumulation);
  for (size_t px = 0; px < pixels; ++px) {
    const float* src = sample_radiance_.data() + px * spp * 3;
    float* dst = accum + px * 3;
    for (size_t k = 0; k < spp; ++k)
      for (int c = 0; c < 3; ++c) dst[c] += src[k * 3 + c];
  }
}

}  // namespace rs
