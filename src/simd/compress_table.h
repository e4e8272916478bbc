// Lane permutations for AVX2 compress-stores: entry m moves the lanes set in m to the front.
#pragma once
#include <immintrin.h>
#include <array>
#include <cstdint>
#include "core/platform.h"

namespace rs {

namespace detail {
struct CompressTable8 {
  alignas(32) int32_t perm[256][8];
  constexpr CompressTable8() : perm{} {
    for (int m = 0; m < 256; ++m) {
      int k = 0;
      for (int i = 0; i < 8; ++i)
        if (m & (1 << i)) perm[m][k++] = i;
      for (int i = 0; k < 8; ++i) perm[m][k++] = i;  // fill the rest with any valid lane
    }
  }
};
inline constexpr CompressTable8 compress_table8{};
}  // namespace detail

/// Permutation vector for _mm256_permutevar8x32 that packs the lanes set in `bits` (< 256).
RS_INLINE __m256i compress_permutation8(uint32_t bits) {
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(detail::compress_table8.perm[bits]));
}

}  // namespace rs
