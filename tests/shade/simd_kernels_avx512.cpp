// The shader-block kernels at 16 lanes, compiled for AVX-512 (rs_add_avx512_objects).
// GCC 12 AVX-512 intrinsics use deliberately undefined vectors (-Wmaybe-uninitialized noise).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "simd_kernels.h"

namespace rs::avx512 {

#define RS_DEFINE_RUN(K)                                                                                      \
  void run_lanes(const test::K& kern, const float* const* in, size_t n_in, float* const* out, size_t n_out, \
                 size_t n) {                                                                                  \
    test::run_lanes<16>(kern, in, n_in, out, n_out, n);                                                       \
  }
RS_SIMD_TEST_KERNELS(RS_DEFINE_RUN)

}  // namespace rs::avx512
