#include "shade/shade.h"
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
