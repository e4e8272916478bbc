// Batch shading for the stream integrator (local ray streams sorted by material, shaded in
// coherent SIMD batches; Eisenacher et al. 2013, Áfra et al. HPG 2016) and for packet / single-
// ray modes. One kernel source (shade_kernel_impl.h) is compiled scalar (W = 1, baseline),
// 8-wide (AVX2) and 16-wide (AVX-512); shade() dispatches by Isa.
//
// What one shade call does per ray (path vertex x at bounce b = paths.bounce[path]):
//  1. Builds the surface point from the hit (interpolated position, normals, uv), evaluates
//     the material's shader (textures, procedural patterns) and builds its BSDF.
//  2. Emission: if the material emits toward -dir, adds throughput * Le * w to radiance[path]
//     with w = 1 if prev_pdf == 0 (camera ray or delta bounce), otherwise the power heuristic
//     between prev_pdf and the light-sampling pdf of x converted to solid angle.
//  3. If b >= max_depth: the path finishes (step 2 is all that happens).
//  4. Next-event estimation (skipped for all-delta BSDFs): picks the environment with
//     probability ctx.env.select_prob (a direction importance-sampled from its map, or for a
//     constant sky cosine-weighted about the outward geometric normal; shadow ray to infinity),
//     else an area light by power and a point uniformly on it, and appends a shadow ray whose
//     contrib = throughput * f*cos * Le * w / pdf (w = power heuristic against the BSDF pdf).
//     The integrator adds contrib if unoccluded, and weights the environment seen by
//     BSDF-sampled misses by the power heuristic against select_prob * env_pdf (a map) or the
//     env_pdf stored in the path state (a constant sky, whose pdf depends on the vertex).
//  5. Samples the BSDF; throughput *= f*cos/pdf; Russian roulette for b + 1 >= rr_start_bounce
//     (survival probability min(1, max component of throughput), throughput divided by it);
//     appends the extension ray, and updates bounce = b + 1, prev_pdf and (constant sky)
//     env_pdf in the path state.
//     Lanes that fail (absorbed, rejected sample, roulette) are appended to `finished`.
// So max_depth is the number of scattering events: max_depth = 1 gives direct lighting only.
//
// Random numbers: rng_bits_at(rng_path_key(seed, pixel, sample), b, dim) (= rng_bits) with the dims
// below; dims 8..15 of every bounce are left to the integrator (pixel jitter, lens, ...).
//
// Stream integrator loop (per thread, per local stream; two ShadeOutBuffers, double-buffered):
//   camera rays -> paths {throughput 1, radiance 0, pixel, sample, bounce 0, prev_pdf 0}
//   repeat: trace the ray stream into RayHitBuffers (hits), MaterialSorter::sort(prim, ...,
//           ctx.sort_rank) (key: the material's rank, kinds contiguous),
//           shade_sorted() over the material ranges; misses (key material_count) see the
//           environment and end (shade_misses() or the integrator's own loop);
//           trace out.shadow for occlusion and add contrib to radiance[path] if unoccluded,
//           add the radiance of out.finished paths to the image, then out.ext is the next ray stream.
// Packet mode: shade_mixed() on the packet's W ray ids. Scalar reference / single ray: call
// shade(Isa::scalar, ...) with count 1, or use the W = 1 templates directly (surface_point<1>,
// make_bsdf<1>, Bsdf<1>::eval/pdf/sample, sample_light<1>, sample_env_nee<1>, emitted<1>: shader.h,
// bsdf.h, light_sample.h, env_sample.h), which are the same code as the SIMD kernels.
#pragma once
#include <cstddef>
#include <cstdint>
#include "shade/counting_sort.h"
#include "shade/path_state.h"
#include "shade/shading_data.h"
#include "simd/isa.h"

namespace rs {

/// RNG dimensions used by shading at each bounce.
namespace shade_dim {
constexpr uint32_t light_select = 0, light_u = 1, light_v = 2, lobe = 3, bsdf_u = 4, bsdf_v = 5, roulette = 6;
constexpr uint32_t first_free = 8;  ///< dims first_free..dims_per_bounce-1 are the integrator's
}  // namespace shade_dim

struct ShadeConfig {
  uint32_t seed = 0;
  uint32_t max_depth = 8;        ///< maximum number of scattering events
  uint32_t rr_start_bounce = 3;  ///< Russian roulette from this bounce of the new ray on
};

/// SIMD utilization counters: executed = lanes of every SIMD batch run (W per batch),
/// active = lanes holding a ray. utilization = active / executed.
struct ShadeStats {
  uint64_t batches = 0, lanes_executed = 0, lanes_active = 0;
  uint64_t merged_batches = 0;  ///< of batches, those of shade_kind (collected remainders of one kind)
  uint64_t deferred = 0;        ///< hits shade_sorted() left for a later stage (counted again when shaded)
  uint64_t deferred_again = 0;  ///< of deferred, hits that had been deferred before
  double utilization() const { return lanes_executed ? double(lanes_active) / double(lanes_executed) : 0.0; }
  ShadeStats& operator+=(const ShadeStats& o) {
    batches += o.batches; lanes_executed += o.lanes_executed; lanes_active += o.lanes_active;
    merged_batches += o.merged_batches;
    deferred += o.deferred;
    deferred_again += o.deferred_again;
    return *this;
  }
};

/// Shades `count` rays that all hit material `material_id` (the stream mode: the full SIMD
/// calls of one material's range of the counting sort, or a remainder of one material). Each
/// ray id indexes `rays`; its path slot rays.path[id] indexes `paths`. Runs full W-wide batches, the last one masked. Thread-safe for disjoint
/// paths and distinct outputs. Every ray must hit (prim != invalid_prim).
void shade(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, uint32_t material_id,
           const uint32_t* ray_ids, size_t count, const RayHitSoA& rays, const PathStateSoA& paths,
           ShadeOutputs& out, ShadeStats& stats);

/// Shades `count` rays whose materials differ but share one shader kind (ctx.material_kind):
/// the shader's branches are uniform and its parameters are gathered per lane. A batch that
/// mixes textures looks texels up once per distinct texture, masked. Same effects per ray as
/// shade() with each ray's own material.
void shade_kind(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats);

/// Stream mode: shades every hit of a stream that `sorted` ordered by material rank
/// (MaterialSorter::sort with ctx.sort_rank). Each material's rays run in full SIMD batches
/// through shade(). With merge_tails, the remainder of each material (fewer rays than lanes) is
/// collected with the remainders of the other materials of its kind and shaded by shade_kind(),
/// so a kind idles lanes in its last batch only, not in one batch per material; without it,
/// each material's last batch is shaded on its own, masked (the scheme of Áfra et al.).
/// With `deferred` non-null, the last partial batch of each kind (of each material without
/// merge_tails) is not shaded: its ray ids are appended to `deferred` (room for as many ids as
/// the stream has rays) and the count is returned, so that the caller shades them with a later
/// stage's hits. Every batch run is then full. Rays with ids >= waited_from were deferred by an
/// earlier call: they are shaded first, and deferred again only if their kind (their material,
/// without merge_tails) runs no full batch with them. Returns 0 when `deferred` is null.
/// `scratch` holds scratch_size ids, at least as many as the stream has rays.
size_t shade_sorted(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, const MaterialSorter& sorted,
                    bool merge_tails, uint32_t* scratch, size_t scratch_size, const RayHitSoA& rays,
                    const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats, uint32_t* deferred = nullptr,
                    uint32_t waited_from = UINT32_MAX);

/// Packet / unsorted mode: rays with mixed materials (all must hit). Each W-wide batch is
/// shaded once per distinct material in it, masked to that material's lanes, so SIMD
/// utilization drops with incoherence. Same effects as shade() per ray.
void shade_mixed(Isa isa, const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids,
                 size_t count, const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out,
                 ShadeStats& stats);

/// Misses: appends their paths to out.finished (no environment contribution; the integrator
/// adds that itself, see tile_tracer.cpp).
void shade_misses(const uint32_t* ray_ids, size_t count, const RayHitSoA& rays, ShadeOutputs& out);

/// Throws std::logic_error for a triangle material id >= material_count (called by kernels).
[[noreturn]] void shade_bad_material(uint32_t id);

// Per-ISA kernels behind shade() / shade_mixed(); scalar is the baseline W = 1 build. Call
// shade() / shade_mixed() instead: they check the arguments, the kernels do not.
namespace scalar {
void shade_material(const ShadingContext&, const ShadeConfig&, uint32_t, const uint32_t*, size_t, const RayHitSoA&,
                    const PathStateSoA&, ShadeOutputs&, ShadeStats&);
void shade_kind(const ShadingContext&, const ShadeConfig&, const uint32_t*, size_t, const RayHitSoA&,
                const PathStateSoA&, ShadeOutputs&, ShadeStats&);
void shade_mixed_materials(const ShadingContext&, const ShadeConfig&, const uint32_t*, size_t, const RayHitSoA&,
                           const PathStateSoA&, ShadeOutputs&, ShadeStats&);
}  // namespace scalar
namespace avx2 {
void shade_material(const ShadingContext&, const ShadeConfig&, uint32_t, const uint32_t*, size_t, const RayHitSoA&,
                    const PathStateSoA&, ShadeOutputs&, ShadeStats&);
void shade_kind(const ShadingContext&, const ShadeConfig&, const uint32_t*, size_t, const RayHitSoA&,
                const PathStateSoA&, ShadeOutputs&, ShadeStats&);
void shade_mixed_materials(const ShadingContext&, const ShadeConfig&, const uint32_t*, size_t, const RayHitSoA&,
                           const PathStateSoA&, ShadeOutputs&, ShadeStats&);
}  // namespace avx2
namespace avx512 {
void shade_material(const ShadingContext&, const ShadeConfig&, uint32_t, const uint32_t*, size_t, const RayHitSoA&,
                    const PathStateSoA&, ShadeOutputs&, ShadeStats&);
void shade_kind(const ShadingContext&, const ShadeConfig&, const uint32_t*, size_t, const RayHitSoA&,
                const PathStateSoA&, ShadeOutputs&, ShadeStats&);
void shade_mixed_materials(const ShadingContext&, const ShadeConfig&, const uint32_t*, size_t, const RayHitSoA&,
                           const PathStateSoA&, ShadeOutputs&, ShadeStats&);
}  // namespace avx512

}  // namespace rs
