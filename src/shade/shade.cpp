#include "shade/shade.h"
#include <algorithm>
#include <string>
#include "core/error.h"

namespace rs {

static void check_outputs(const ShadeOutputs& out, size_t count) {
  RS_CHECK(out.ext.count + count + compress_slack <= out.ext.capacity, "extension stream too small");
  RS_CHECK(out.shadow.count + count + compress_slack <= out.shadow.capacity, "shadow stream too small");
  RS_CHECK(out.finished.count + count + compress_slack <= out.finished.capacity, "finished stream too small");
}

void shade_bad_material(uint32_t id) { RS_CHECK(false, "triangle material id " + std::to_string(id) + " out of range"); }

void shade(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, uint32_t material_id, const uint32_t* ray_ids,
           size_t count, const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  RS_CHECK(material_id < ctx.material_count, "material id out of range");
  check_outputs(out, count);
  switch (isa) {
    case Isa::avx512: return avx512::shade_material(ctx, cfg, material_id, ray_ids, count, rays, paths, out, stats);
    case Isa::avx2: return avx2::shade_material(ctx, cfg, material_id, ray_ids, count, rays, paths, out, stats);
    case Isa::scalar: break;
  }
  scalar::shade_material(ctx, cfg, material_id, ray_ids, count, rays, paths, out, stats);
}

void shade_kind(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  if (count == 0) return;
  check_outputs(out, count);
  RS_CHECK(ctx.material_kind, "shading context without shader kinds (build it with ShadingData)");
  uint32_t first = 0, last = 0;
  for (size_t i = 0; i < count; ++i) {
    const uint32_t prim = rays.prim[ray_ids[i]];
    RS_CHECK(prim != invalid_prim, "shade_kind on a miss");
    const uint32_t m = ctx.geom.material[prim];
    if (m >= ctx.material_count) shade_bad_material(m);
    if (i == 0) first = last = m;
    if (m == last) continue;
    // the kernel takes every branch from the first ray's material
    RS_CHECK(ctx.material_kind[m] == ctx.material_kind[first] &&
                 shader_kind(ctx.materials[m]) == shader_kind(ctx.materials[first]),
             "shade_kind on materials of different kinds");
    last = m;
  }
  switch (isa) {
    case Isa::avx512: return avx512::shade_kind(ctx, cfg, ray_ids, count, rays, paths, out, stats);
    case Isa::avx2: return avx2::shade_kind(ctx, cfg, ray_ids, count, rays, paths, out, stats);
    case Isa::scalar: break;
  }
  scalar::shade_kind(ctx, cfg, ray_ids, count, rays, paths, out, stats);
}

size_t shade_sorted(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, const MaterialSorter& sorted,
                    bool merge_tails, uint32_t* scratch, size_t scratch_size, const RayHitSoA& rays,
                    const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats, uint32_t* deferred,
                    uint32_t waited_from) {
  RS_CHECK(ctx.by_rank && ctx.material_kind, "shading context without shader kinds (build it with ShadingData)");
  RS_CHECK(sorted.key_count() == ctx.material_count + 1 && sorted.rank() == ctx.sort_rank,
           "the stream was not sorted by this context's material ranks");
  RS_CHECK(scratch_size >= sorted.end(ctx.material_count), "shade_sorted scratch smaller than the stream");
  const size_t width = size_t(isa_width(isa));
  const uint32_t* ids = sorted.ids();
  const auto waited = [waited_from](uint32_t id) { return id >= waited_from; };
  size_t deferred_count = 0;
  // The sort is stable, so a material's range lists its ids in ascending order and the rays
  // that waited come last. Every batch is therefore cut the same way: full SIMD calls from the
  // back, the remainder from the front. With deferral the remainder is deferred, so a ray that
  // waited is deferred again only if its material runs no full call and its kind's collected
  // remainders (which put the rays that waited last) fill no call either.
  auto run = [&](const uint32_t* batch, size_t n, uint32_t material, bool mixed) {
    const size_t rem = deferred ? n % width : 0;
    if (n > rem) {
      if (mixed)
        shade_kind(isa, ctx, cfg, batch + rem, n - rem, rays, paths, out, stats);
      else
        shade(isa, ctx, cfg, material, batch + rem, n - rem, rays, paths, out, stats);
    }
    if (rem > 0) {
      std::copy(batch, batch + rem, deferred + deferred_count);
      stats.deferred_again += uint64_t(std::count_if(batch, batch + rem, waited));
      deferred_count += rem;
    }
  };
  // Remainders of the current kind: ids in scratch[0, tail), first from material tail_material.
  size_t tail = 0;
  uint32_t tail_material = 0;
  bool tail_mixed = false;
  auto flush = [&] {
    if (tail == 0) return;
    if (deferred && tail >= width) std::partition(scratch, scratch + tail, [&](uint32_t id) { return !waited(id); });
    run(scratch, tail, tail_material, tail_mixed);
    tail = 0;
    tail_mixed = false;
  };
  for (uint32_t r = 0; r < ctx.material_count; ++r) {
    const uint32_t m = ctx.by_rank[r], b = sorted.begin(r), n = sorted.end(r) - b;
    if (n == 0) continue;
    if (!merge_tails) {
      run(ids + b, n, m, false);
      continue;
    }
    if (tail > 0 && ctx.material_kind[m] != ctx.material_kind[tail_material]) flush();
    const size_t rem = n % width;
    if (n > rem) shade(isa, ctx, cfg, m, ids + b + rem, n - rem, rays, paths, out, stats);
    if (rem > 0) {
      if (tail == 0)
        tail_material = m;
      else
        tail_mixed = true;
      std::copy(ids + b, ids + b + rem, scratch + tail);
      tail += rem;
    }
  }
  flush();
  stats.deferred += deferred_count;
  return deferred_count;
}

void shade_mixed(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                 const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  check_outputs(out, count);
  switch (isa) {
    case Isa::avx512: return avx512::shade_mixed_materials(ctx, cfg, ray_ids, count, rays, paths, out, stats);
    case Isa::avx2: return avx2::shade_mixed_materials(ctx, cfg, ray_ids, count, rays, paths, out, stats);
    case Isa::scalar: break;
  }
  scalar::shade_mixed_materials(ctx, cfg, ray_ids, count, rays, paths, out, stats);
}

void shade_misses(const uint32_t* ray_ids, size_t count, const RayHitSoA& rays, ShadeOutputs& out) {
  RS_CHECK(out.finished.count + count <= out.finished.capacity, "finished stream too small");
  for (size_t i = 0; i < count; ++i) out.finished.path[out.finished.count++] = rays.path[ray_ids[i]];
}

}  // namespace rs
