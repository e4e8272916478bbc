// Instantiates the batch shading kernel at W = 1 in the baseline build: the scalar shading
// path (reference path tracer, single-ray mode, RS_FORCE_ISA=scalar).
#define RS_ISA scalar
#include "shade/shade_kernel_impl.h"

namespace rs::scalar {

void shade_material(const ShadingContext& ctx, const ShadeConfig& cfg, uint32_t material_id, const uint32_t* ray_ids,
                    size_t count, const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out,
                    ShadeStats& stats) {
  shade_material_t<1>(ctx, cfg, material_id, ray_ids, count, rays, paths, out, stats);
}

void shade_kind(const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  shade_kind_t<1>(ctx, cfg, ray_ids, count, rays, paths, out, stats);
}

void shade_mixed_materials(const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                           const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  shade_mixed_t<1>(ctx, cfg, ray_ids, count, rays, paths, out, stats);
}

}  // namespace rs::scalar
