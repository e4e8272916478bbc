// Material evaluation alone (surface point + shader -> BSDF parameters) on the sorted ranges:
// the shader part of shade_bench.cpp's BM_Shade without NEE, BSDF sampling and stream output.
// Instantiated at W = 1 / 8 in shade_bench.cpp and at 16 in shader_eval_avx512.cpp (compiled
// for AVX-512; the baseline TUs are built for x86-64-v3).
#pragma once
#include <algorithm>
#include "core/platform.h"
#include "shade/path_state.h"
#include "shade/counting_sort.h"
#include "shade/shader.h"

namespace rs::bench {

template <int W>
RS_NOINLINE void eval_shaders(const ShadingContext& ctx, const MaterialSorter& s, const RayHitSoA& r, float* sink) {
  using F = vfloat<W>;
  for (uint32_t m = 0; m < ctx.material_count; ++m) {
    const MaterialDesc& md = ctx.materials[m];
    for (uint32_t i = s.begin(m); i < s.end(m); i += W) {
      int n = int(std::min<uint32_t>(W, s.end(m) - i));
      alignas(64) int32_t tmp[W];
      for (int k = 0; k < W; ++k) tmp[k] = int32_t(s.ids()[i + uint32_t(std::min(k, n - 1))]);
      vint<W> rid = loadu<W>(tmp);
      Vec3v<W> dir(gather(r.dir[0], rid), gather(r.dir[1], rid), gather(r.dir[2], rid));
      SurfacePoint<W> sp = surface_point<W>(ctx.geom, as_int(gather(r.prim, rid)), gather(r.u, rid),
                                            gather(r.v, rid), dir, md.texture >= 0);
      Bsdf<W> b = make_bsdf<W>(ctx, md, sp);
      F v = b.albedo.x + b.albedo.y + b.albedo.z + b.alpha + b.frame.s.x;
      storeu(sink + (i & 4095u), v);
    }
  }
}

}  // namespace rs::bench

/// eval_shaders<16> (shader_eval_avx512.cpp); call only where the CPU has AVX-512.
namespace rs::avx512 {
void eval_shaders(const ShadingContext& ctx, const MaterialSorter& s, const RayHitSoA& r, float* sink);
}
