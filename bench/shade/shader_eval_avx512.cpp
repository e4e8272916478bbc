// The shader-evaluation benchmark body at 16 lanes, compiled for AVX-512 (rs_add_avx512_objects).
// GCC 12 AVX-512 intrinsics use deliberately undefined vectors (-Wmaybe-uninitialized noise).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "shader_eval.h"

namespace rs::avx512 {

void eval_shaders(const ShadingContext& ctx, const MaterialSorter& s, const RayHitSoA& r, float* sink) {
  bench::eval_shaders<16>(ctx, s, r, sink);
}

}  // namespace rs::avx512
