// Instantiates the batch shading kernel for one SIMD ISA (compiled per ISA by
// rs_add_isa_kernels: avx2 -> 8 lanes, avx512 -> 16 lanes).
// GCC 12's _mm512_i32gather_ps passes an intentionally undefined source vector, which
// -Wmaybe-uninitialized reports at every inlined gather (fixed in GCC 13).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "shade/shade_kernel_impl.h"

namespace rs::RS_ISA {

#if defined(RS_ISA_avx512)
constexpr int width = 16;
#else
constexpr int width = 8;
#endif

void shade_material(const ShadingContext& ctx, const ShadeConfig& cfg, uint32_t material_id, const uint32_t* ray_ids,
                    size_t count, const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out,
                    ShadeStats& stats) {
  shade_material_t<width>(ctx, cfg, material_id, ray_ids, count, rays, paths, out, stats);
}

void shade_kind(const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  shade_kind_t<width>(ctx, cfg, ray_ids, count, rays, paths, out, stats);
}

void shade_mixed_materials(const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                           const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  shade_mixed_t<width>(ctx, cfg, ray_ids, count, rays, paths, out, stats);
}

}  // namespace rs::RS_ISA
