// Environment sampling at 16 lanes, compiled for AVX-512 (rs_add_avx512_objects).
// GCC 12 AVX-512 intrinsics use deliberately undefined vectors (-Wmaybe-uninitialized noise).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "env_draw.h"

namespace rs::avx512 {

void draw_env(const EnvLightView& view, const float* a, const float* b, size_t n, float* dir, float* red, float* pdf) {
  test::draw_env<16>(view, a, b, n, dir, red, pdf);
}

}  // namespace rs::avx512
