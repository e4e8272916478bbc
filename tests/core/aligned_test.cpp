// AlignedAllocator: the alignment it promises, and sizes too large to round up to whole 2 MiB pages.
#include <gtest/gtest.h>
#include <cstdint>
#include <new>
#include "core/aligned.h"

namespace rs {
namespace {

using FloatAlloc = AlignedAllocator<float, 64>;

TEST(AlignedAllocator, SmallArraysAre64ByteAligned) {
  FloatAlloc a;
  for (std::size_t n : {1u, 3u, 17u, 1000u}) {
    float* p = a.allocate(n);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 64, 0u) << n;
    p[n - 1] = 1.0f;  // the whole array is usable
    a.deallocate(p, n);
  }
}

TEST(AlignedAllocator, LargeArraysAreHugePageAligned) {
  FloatAlloc a;
  const std::size_t n = FloatAlloc::huge_threshold / sizeof(float) + 5;  // just over the threshold
  float* p = a.allocate(n);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % FloatAlloc::huge_page, 0u);
  p[0] = 1.0f;
  p[n - 1] = 2.0f;
  a.deallocate(p, n);
}

TEST(AlignedAllocator, SizesWhoseRoundUpWouldWrapThrow) {
  FloatAlloc a;
  // n * 4 bytes fits in size_t, but rounding it up to whole 2 MiB pages would wrap to a few bytes
  const std::size_t wraps = (SIZE_MAX - FloatAlloc::huge_page / 2) / sizeof(float);
  EXPECT_THROW((void)a.allocate(wraps), std::bad_array_new_length);
  EXPECT_THROW((void)a.allocate(SIZE_MAX / sizeof(float)), std::bad_array_new_length);
  // past PTRDIFF_MAX no object can exist
  EXPECT_THROW((void)a.allocate(std::size_t(PTRDIFF_MAX) / sizeof(float)), std::bad_array_new_length);
}

}  // namespace
}  // namespace rs
