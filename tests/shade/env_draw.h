// Environment sampling over W lanes from given uniforms, for the width comparison in
// env_light_test.cpp: W = 1 and 8 there, 16 in env_draw_avx512.cpp (compiled for AVX-512).
#pragma once
#include <cstddef>
#include "shade/env_sample.h"

namespace rs::test {

/// Samples the environment for the uniform pairs (a[i], b[i]), i < n (a multiple of 16), W at a
/// time: direction (dir[3 i + c]), red radiance and pdf.
template <int W>
void draw_env(const EnvLightView& view, const float* a, const float* b, size_t n, float* dir, float* red, float* pdf) {
  for (size_t i = 0; i < n; i += W) {
    EnvSample<W> s = sample_env<W>(view, loadu<W>(a + i), loadu<W>(b + i));
    for (int k = 0; k < W; ++k) {
      const Vec3 d = s.dir.lane3(k);
      for (int c = 0; c < 3; ++c) dir[3 * (i + size_t(k)) + size_t(c)] = d[c];
      red[i + size_t(k)] = lane(s.radiance.x, k);
      pdf[i + size_t(k)] = lane(s.pdf, k);
    }
  }
}

}  // namespace rs::test

/// draw_env<16> (env_draw_avx512.cpp); call only where the CPU has AVX-512.
namespace rs::avx512 {
void draw_env(const EnvLightView& view, const float* a, const float* b, size_t n, float* dir, float* red, float* pdf);
}
