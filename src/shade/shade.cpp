#include "shade/shade.h"
#include "core/error.h"

namespace rs {

void shade(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, uint32_t material_id, const uint32_t* ray_ids,
           size_t count, const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  switch (isa) {
    case Isa::avx512: return avx512::shade_material(ctx, cfg, material_id, ray_ids, count, rays, paths, out, stats);
    case Isa::avx2: return avx2::shade_material(ctx, cfg, material_id, ray_ids, count, rays, paths, out, stats);
    case Isa::scalar: break;
  }
  scalar::shade_material(ctx, cfg, material_id, ray_ids, count, rays, paths, out, stats);
}

void shade_mixed(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                 const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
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
