// vmath evaluated at a width W, for the lane-by-lane comparison of vmath_test.cpp: at 8 lanes
// there, at 16 in vmath_avx512.cpp (compiled for AVX-512). Internal linkage: each TU keeps its
// own copy.
// GCC 12 AVX-512 intrinsics use deliberately undefined vectors (-Wmaybe-uninitialized noise).
#pragma once
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <cstddef>
#include "simd/vmath.h"

namespace rs::test {
namespace {

/// out[i] = function k (sin, cos, exp, log, pow(x, 2.4), exp2) of xs[i], W lanes at a time;
/// n is a multiple of 16.
template <int W>
void eval_fn(int k, const float* xs, float* out, size_t n) {
  for (size_t i = 0; i < n; i += W) {
    vfloat<W> x = loadu<W>(xs + i), y;
    switch (k) {
      case 0: y = vsin<W>(x); break;
      case 1: y = vcos<W>(x); break;
      case 2: y = vexp<W>(x); break;
      case 3: y = vlog<W>(x); break;
      case 4: y = vpow<W>(x, vfloat<W>(2.4f)); break;
      default: y = vexp2<W>(x); break;
    }
    storeu(out + i, y);
  }
}

}  // namespace
}  // namespace rs::test

/// eval_fn at 16 lanes (vmath_avx512.cpp); call only where the CPU has AVX-512.
namespace rs::avx512 {
void vmath_eval(int k, const float* xs, float* out, size_t n);
}
