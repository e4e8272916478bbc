#include "integrator/tile_tracer.h"
#include <algorithm>
#include <cmath>
#include "core/error.h"
#include "core/rng.h"

namespace rs {

namespace {

/// Pixel (x, y) of Z-order (Morton) index k in a square tile: its bits interleaved, x in the
/// even ones. Consecutive indices fill 2x1, 2x2, 4x2, 4x4 ... blocks.
void morton_pixel(uint32_t k, int& x, int& y) {
  const auto compact = [](uint32_t v) {
    v &= 0x55555555u;
    v = (v | (v >> 1)) & 0x33333333u;
    v = (v | (v >> 2)) & 0x0f0f0f0fu;
    v = (v | (v >> 4)) & 0x00ff00ffu;
    return int((v | (v >> 8)) & 0x0000ffffu);
  };
  x = compact(k);
  y = compact(k >> 1);
}

}  // namespace

/// Walks the (pixel, sample) pairs of a job: tile by tile (tile_size^2 pixels, row-major
/// over the job), and inside a tile samples in chunks of `chunk` per pixel, the tile's pixels
/// in Z order inside a chunk, so that one stream holds a whole tile at a few spp
/// (16 x 16 pixels x 8 spp = 2048 rays, the paper's default; the default 8K stream holds a tile
/// at 32 spp, or with regeneration several tiles at fewer) and a packet of W camera rays
/// a 4x4 (W = 16) or 4x2 (W = 8) block of pixels.
struct TileTracer::SampleCursor {
  const TileJob& job;
  int tile, chunk;
  int tx = 0, ty = 0;  ///< current tile's origin
  int chunk_begin, pixel = 0, s = 0;
  uint32_t code = 0;   ///< Z-order index of the current pixel in its tile
  SampleCursor(const TileJob& j, int tile_size, int c)
      : job(j), tile(tile_size), chunk(c), tx(j.x0), ty(j.y0), chunk_begin(j.s0) {
    RS_CHECK(tile > 0 && (tile & (tile - 1)) == 0 && tile <= 1 << 15, "tile size must be a power of two");
    skip_outside();
  }
  bool done() const { return ty >= job.y1; }
  /// At the first pair of a chunk (a new wave of samples).
  bool at_chunk_start() const { return pixel == 0 && s == 0; }
  /// Current pair, then advance.
  void next(int& x, int& y, int& sample) {
    const int tw = std::min(tile, job.x1 - tx), tp = tw * std::min(tile, job.y1 - ty);
    morton_pixel(code, x, y);
    x += tx;
    y += ty;
    sample = chunk_begin + s;
    const int chunk_len = std::min(chunk, job.s1 - chunk_begin);
    if (++s < chunk_len) return;
    s = 0;
    ++code;
    if (++pixel < tp) {
      skip_outside();
      return;
    }
    pixel = 0;
    code = 0;
    chunk_begin += chunk_len;
    if (chunk_begin >= job.s1) {
      chunk_begin = job.s0;
      tx += tile;
      if (tx >= job.x1) {
        tx = job.x0;
        ty += tile;
      }
    }
    if (!done()) skip_outside();
  }

 private:
  /// Moves code past the pixels outside a tile cut by the job's edge (the frame or a crop).
  void skip_outside() {
    const int tw = std::min(tile, job.x1 - tx), th = std::min(tile, job.y1 - ty);
    for (int x, y;; ++code) {
      morton_pixel(code, x, y);
      if (x < tw && y < th) return;
    }
  }
};

TileTracer::TileTracer(const Bvh8& bvh, const ShadingData& shading, const Environment& env, const CameraFrame& camera,
                       const TracerConfig& cfg)
    : bvh_(bvh), shading_(shading), env_(env), camera_(camera), cfg_(cfg) {
  RS_CHECK(cfg_.capacity >= 1, "stream capacity");
  const size_t n = cfg_.capacity;
  timed_bounce_interval_ = n >= timed_rays_per_bounce ? 1 : timed_packet_bounce_interval;
  path_buf_.resize(n);
  paths_ = path_buf_.view();
  free_slots_.reserve(n);
  // Ray buffers trade places with the next-ray queue each bounce, so both carry the
  // pack-store slack.
  cur_.resize(n + compress_slack);
  out_.resize(n);
  hit_ids_.resize(n);
  if (!cfg_.sort_by_material) miss_ids_.resize(n);  // sorted, the escaped rays are the sort's last range
  deferred_ids_.resize(n);
  zeros_.assign(n + compress_slack, 0.0f);
  infs_.assign(n + compress_slack, inf);
  occluded_.resize(n + compress_slack);
  if (cfg_.capture) capture_bounce_.resize(n);
}

namespace {
template <class Vec>
size_t capacity_bytes(const Vec& v) {
  return v.capacity() * sizeof(typename Vec::value_type);
}
}  // namespace

size_t TileTracer::stream_bytes() const {
  size_t b = 0;
  for (int c = 0; c < 3; ++c) {
    b += capacity_bytes(path_buf_.throughput[c]) + capacity_bytes(path_buf_.radiance[c]);
    b += capacity_bytes(cur_.org[c]) + capacity_bytes(cur_.dir[c]);
    b += capacity_bytes(out_.ext_org[c]) + capacity_bytes(out_.ext_dir[c]);
    b += capacity_bytes(out_.sh_org[c]) + capacity_bytes(out_.sh_dir[c]) + capacity_bytes(out_.sh_contrib[c]);
  }
  b += capacity_bytes(path_buf_.prev_pdf) + capacity_bytes(path_buf_.pixel) + capacity_bytes(path_buf_.sample) +
       capacity_bytes(path_buf_.bounce);
  b += capacity_bytes(cur_.t) + capacity_bytes(cur_.u) + capacity_bytes(cur_.v) + capacity_bytes(cur_.prim) +
       capacity_bytes(cur_.path);
  b += capacity_bytes(out_.ext_path) + capacity_bytes(out_.sh_tfar) + capacity_bytes(out_.sh_path) +
       capacity_bytes(out_.fin_path);
  b += sorter_.allocated_bytes();
  b += capacity_bytes(hit_ids_) + capacity_bytes(miss_ids_) + capacity_bytes(deferred_ids_) +
       capacity_bytes(free_slots_);
  b += capacity_bytes(zeros_) + capacity_bytes(infs_) + capacity_bytes(occluded_);
  return b + kernel_scratch_;
}

size_t TileTracer::generate_camera_rays(SampleCursor& cursor, size_t max_new) {
  const StageScope scope = stage_timer(Stage::ray_generation);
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
    const PathRng rng(cfg_.shade.seed, pixel, uint32_t(s));
    const float jx = rng.get(0, shade_dim::first_free), jy = rng.get(0, shade_dim::first_free + 1);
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
    paths_.env_pdf[slot] = 0.0f;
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

void TileTracer::trace_extension_rays() {
  // Closest hits of the new rays [0, traced_count_); the deferred rays after them keep theirs.
  const StageScope scope = stage_timer(Stage::intersection);
  if (traced_count_ == 0) return;
  const RaySoA rays{cur_.org[0].data(), cur_.org[1].data(), cur_.org[2].data(), cur_.dir[0].data(),
                    cur_.dir[1].data(), cur_.dir[2].data(), zeros_.data(),      infs_.data()};
  const HitSoA hits{cur_.t.data(), cur_.u.data(), cur_.v.data(), cur_.prim.data()};
  intersect_stream(cfg_.kernel, bvh_, rays, nullptr, traced_count_, hits);
  ++counters_.trace_batches;
  if (cfg_.capture) capture_traced(traced_count_);  // hook: extension and camera rays (packet and stream mode)
}

TileTracer::IdQueue TileTracer::sort_by_material() {
  // Stream mode: a counting sort of the stream by material rank gives one range of ray ids per
  // material (shader kinds contiguous) and, last, the escaped rays.
  const StageScope scope = stage_timer(Stage::sorting);
  const ShadingContext& ctx = shading_.context();
  sorter_.sort(cur_.prim.data(), cur_count_, ctx.geom.material, ctx.material_count, ctx.sort_rank);
  const uint32_t b = sorter_.begin(ctx.material_count);
  return {sorter_.ids() + b, sorter_.end(ctx.material_count) - b};
}

TileTracer::IdQueue TileTracer::split_hits() {
  // Packet mode: hits and escaped rays in stream order.
  const StageScope scope = stage_timer(Stage::shading);
  size_t misses = 0;
  hit_count_ = 0;
  for (uint32_t i = 0; i < cur_count_; ++i) {
    if (cur_.prim[i] == invalid_prim)
      miss_ids_[misses++] = i;
    else
      hit_ids_[hit_count_++] = i;
  }
  return {miss_ids_.data(), misses};
}

void TileTracer::shade_hits() {
  const StageScope scope = stage_timer(Stage::shading);
  const RayHitSoA rh = cur_.view();
  const ShadingContext& ctx = shading_.context();
  ShadeStats stats;
  deferred_count_ = 0;
  if (cfg_.sort_by_material) {
    // hit_ids_ is free in sorted mode: it collects the tails merged by shader kind. Partial
    // batches wait for a later stage's hits, unless this stage has no new rays (nothing else
    // is left to shade with them); the rays that waited, [traced, n), go first.
    uint32_t* defer = cfg_.defer_tails && traced_count_ > 0 ? deferred_ids_.data() : nullptr;
    deferred_count_ = shade_sorted(cfg_.shade_isa, ctx, cfg_.shade, sorter_, cfg_.merge_tails, hit_ids_.data(),
                                   hit_ids_.size(), rh, paths_, out_.out, stats, defer, uint32_t(traced_count_));
  } else if (hit_count_ == 1) {
    shade(cfg_.shade_isa, ctx, cfg_.shade, ctx.geom.material[cur_.prim[hit_ids_[0]]], hit_ids_.data(), 1, rh, paths_,
          out_.out, stats);
  } else if (hit_count_ > 1) {
    shade_mixed(cfg_.shade_isa, ctx, cfg_.shade, hit_ids_.data(), hit_count_, rh, paths_, out_.out, stats);
  }
  counters_.shading += stats;
}

void TileTracer::handle_escaped_rays(IdQueue escaped) {
  // Escaped rays see the environment, MIS-weighted against its next-event estimation, and end.
  const StageScope scope = stage_timer(Stage::accumulation);
  const EnvLightView& nee = shading_.context().env;
  FinishedOut& fin = out_.out.finished;
  for (size_t k = 0; k < escaped.count; ++k) {
    const uint32_t i = escaped.ids[k], p = cur_.path[i];
    if (!env_.black()) {
      const Vec3 d{cur_.dir[0][i], cur_.dir[1][i], cur_.dir[2][i]};
      const Vec3 le = escaped_radiance(env_, nee, d, paths_.prev_pdf[p], paths_.env_pdf[p]);
      for (int c = 0; c < 3; ++c) paths_.radiance[c][p] += paths_.throughput[c][p] * le[c];
    }
    fin.path[fin.count++] = p;
  }
}

void TileTracer::trace_shadow_rays() {
  // Each unoccluded shadow ray adds its (MIS-weighted) light sample to its path.
  ShadowStreamOut& sh = out_.out.shadow;
  if (sh.count == 0) return;
  counters_.shadow_rays += sh.count;
  const RaySoA rays{sh.org[0], sh.org[1], sh.org[2], sh.dir[0], sh.dir[1], sh.dir[2], zeros_.data(), sh.tfar};
  {
    const StageScope scope = stage_timer(Stage::shadow);
    occluded_stream(cfg_.kernel, bvh_, rays, nullptr, sh.count, occluded_.data());
  }
  if (cfg_.capture) capture_shadows(rays, sh.count);  // hook: shadow rays (packet and stream mode)
  const StageScope scope = stage_timer(Stage::accumulation);
  for (size_t i = 0; i < sh.count; ++i) {
    if (occluded_[i]) continue;
    const uint32_t p = sh.path[i];
    for (int c = 0; c < 3; ++c) paths_.radiance[c][p] += sh.contrib[c][i];
  }
}

void TileTracer::finish_paths(const TileJob& job) {
  const StageScope scope = stage_timer(Stage::accumulation);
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

void TileTracer::start_next_bounce() {
  // Double buffering: the next rays just queued become the stream to trace, and the old
  // stream's storage becomes the next-ray queue.
  RayStreamOut& ext = out_.out.ext;
  // Deferred hits follow the new rays and keep their hits. The shadow queue's buffers are free
  // again after trace_shadow_rays(): they hold those hits meanwhile.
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
  generate_camera_rays(cursor, cfg_.capacity);
  while (cur_count_ > 0) {
    timed_ = ++bounces_ % timed_bounce_interval_ == 0;
    // One bounce of every path in the stream, stage by stage.
    trace_extension_rays();
    const IdQueue escaped = cfg_.sort_by_material ? sort_by_material() : split_hits();
    out_.clear();
    shade_hits();
    handle_escaped_rays(escaped);
    trace_shadow_rays();
    finish_paths(job);
    start_next_bounce();
    // Path regeneration tops the stream up every bounce; without it a new wave of camera
    // paths starts only when no new ray is left to trace (deferred rays may still wait: they
    // are shaded with the new wave's hits).
    if (cfg_.regenerate || traced_count_ == 0) generate_camera_rays(cursor, cfg_.capacity - cur_count_);
    if (cfg_.check_invariants) check_stream();
  }
  RS_CHECK(cursor.done() && free_slots_.size() == cfg_.capacity, "job ended with samples or paths left");
  // The stream kernels keep their scratch per thread: only this thread can read its size.
  kernel_scratch_ = std::max(kernel_scratch_, kernel_scratch_bytes(cfg_.kernel, active_isa()));
  const StageScope scope(counters_.timers, Stage::accumulation);  // once per job: always timed
  for (size_t px = 0; px < pixels; ++px) {
    const float* src = sample_radiance_.data() + px * spp * 3;
    float* dst = accum + px * 3;
    for (size_t k = 0; k < spp; ++k)
      for (int c = 0; c < 3; ++c) dst[c] += src[k * 3 + c];
  }
}

}  // namespace rs
