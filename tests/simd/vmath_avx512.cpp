// vmath at 16 lanes, compiled for AVX-512 (rs_add_avx512_objects).
#include "vmath_eval.h"

namespace rs::avx512 {

void vmath_eval(int k, const float* xs, float* out, size_t n) { test::eval_fn<16>(k, xs, out, n); }

}  // namespace rs::avx512
