// The vtypes checks against the W = 1 scalar definitions, templated on the width: run at 8
// lanes from vtypes_test.cpp and at 16 from vtypes_avx512.cpp (compiled for AVX-512). All of
// it has internal linkage, so each of the two TUs keeps its own copies; it uses no library
// template (std::mt19937 ...) that the baseline code also instantiates, whose one linked copy
// could then be the AVX-512 one (scripts/check_baseline_isa.sh found exactly that).
// GCC 12 AVX-512 intrinsics use deliberately undefined vectors (-Wmaybe-uninitialized noise).
#pragma once
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <gtest/gtest.h>
#include <algorithm>
#include <cstring>
#include "core/rng.h"
#include "simd/vtypes.h"

namespace rs::test {
namespace {

/// A small generator of test inputs (xorshift32) with internal linkage.
struct InputRng {
  uint32_t s;
  explicit InputRng(uint32_t seed) : s(seed * 2654435761u + 1u) {}
  uint32_t operator()() {
    s ^= s << 13;
    s ^= s >> 17;
    s ^= s << 5;
    return s;
  }
};

/// n floats uniform in [lo, hi) into out.
inline void random_floats(float* out, size_t n, uint32_t seed, float lo = -10.0f, float hi = 10.0f) {
  InputRng rng(seed);
  for (size_t i = 0; i < n; ++i) out[i] = lo + (hi - lo) * float(rng() >> 8) * 0x1p-24f;
}

template <int W>
void arithmetic_matches_scalar_lane_by_lane() {
  using F = vfloat<W>;
  float a[W], b[W], c[W];
  random_floats(a, W, 1), random_floats(b, W, 2, 0.5f, 4.0f), random_floats(c, W, 3);
  F va = loadu<W>(a), vb = loadu<W>(b), vc = loadu<W>(c);
  float out[8][16];
  storeu(out[0], va + vb * vc);
  storeu(out[1], fmadd(va, vb, vc));
  storeu(out[2], va / vb);
  storeu(out[3], vsqrt(vb));
  storeu(out[4], vfloor(va));
  storeu(out[5], select(va < vc, va, vc));
  storeu(out[6], copysign_(vb, va));
  storeu(out[7], vmin(va, vc) - vmax(va, vb));
  for (int i = 0; i < W; ++i) {
    EXPECT_EQ(out[0][i], a[i] + b[i] * c[i]) << i;
    EXPECT_EQ(out[1][i], fmadd(a[i], b[i], c[i])) << i;
    EXPECT_EQ(out[2][i], a[i] / b[i]) << i;
    EXPECT_EQ(out[3][i], vsqrt(b[i])) << i;
    EXPECT_EQ(out[4][i], vfloor(a[i])) << i;
    EXPECT_EQ(out[5][i], select(a[i] < c[i], a[i], c[i])) << i;
    EXPECT_EQ(out[6][i], copysign_(b[i], a[i])) << i;
    EXPECT_EQ(out[7][i], vmin(a[i], c[i]) - vmax(a[i], b[i])) << i;
  }
}

template <int W>
void integer_and_mask_ops_match_scalar() {
  using I = vint<W>;
  using U = vuint<W>;
  InputRng rng(7);
  int32_t a[16], b[16];
  uint32_t ua[16];
  for (int i = 0; i < W; ++i) {
    a[i] = int32_t(rng()) >> 4;
    b[i] = int32_t(rng() % 1000) - 500;
    ua[i] = rng();
  }
  I va = loadu<W>(a), vb = loadu<W>(b);
  U vu = loadu<W>(ua);
  int32_t o0[16], o1[16], o2[16];
  uint32_t o3[16];
  storeu(o0, (va + vb) * I(3) ^ (va >> 3));
  storeu(o1, select(va < vb, va, vb) & I(0xffff));
  storeu(o2, vmax(va, vb) - (vb << 2));
  storeu(o3, (vu >> 7) * U(0x9e3779b9u) + (vu ^ U(5)));
  auto m = va > vb;
  uint32_t bits = movemask(m);
  for (int i = 0; i < W; ++i) {
    EXPECT_EQ(o0[i], (a[i] + b[i]) * 3 ^ (a[i] >> 3));
    EXPECT_EQ(o1[i], std::min(a[i], b[i]) & 0xffff);
    EXPECT_EQ(o2[i], std::max(a[i], b[i]) - (b[i] << 2));
    EXPECT_EQ(o3[i], (ua[i] >> 7) * 0x9e3779b9u + (ua[i] ^ 5u));
    EXPECT_EQ(((bits >> i) & 1) != 0, a[i] > b[i]);
    EXPECT_EQ(lane(m, i), a[i] > b[i]);
  }
  EXPECT_EQ(popcount(m), __builtin_popcount(bits));
  EXPECT_EQ(any(m), bits != 0);
  EXPECT_EQ(none(m), bits == 0);
  EXPECT_EQ(movemask(first_lanes<W>(3)), 7u);
  EXPECT_TRUE(all(first_lanes<W>(W + 5)));
}

template <int W>
void compress_store_packs_active_lanes_in_order() {
  InputRng rng(11);
  float src[16];
  int32_t isrc[16];
  for (int i = 0; i < W; ++i) {
    src[i] = float(i) + 0.5f;
    isrc[i] = 100 + i;
  }
  for (int trial = 0; trial < 200; ++trial) {
    uint32_t bits = trial < 2 ? (trial == 0 ? 0u : (1u << W) - 1) : rng() & ((1u << W) - 1);
    vmask<W> m = vmask<W>::from_bits(bits);
    float dst[32];
    int32_t idst[32];
    std::fill(dst, dst + 32, -1.0f);
    std::fill(idst, idst + 32, -1);
    int n = compress_store(m, dst + 3, loadu<W>(src));
    int ni = compress_store(m, idst + 3, loadu<W>(isrc));
    ASSERT_EQ(n, __builtin_popcount(bits));
    ASSERT_EQ(ni, n);
    int k = 0;
    for (int i = 0; i < W; ++i)
      if (bits & (1u << i)) {
        EXPECT_EQ(dst[3 + k], src[i]) << "bits " << bits;
        EXPECT_EQ(idst[3 + k], isrc[i]);
        ++k;
      }
    EXPECT_EQ(dst[2], -1.0f);  // nothing before dst
    EXPECT_EQ(idst[2], -1);
  }
}

template <int W>
void gather_scatter_permute() {
  using I = vint<W>;
  float table[1000];
  random_floats(table, 1000, 5);
  int32_t itable[1000];
  for (int i = 0; i < 1000; ++i) itable[i] = i * 7 - 3;
  InputRng rng(3);
  int32_t idx[16];
  for (int i = 0; i < W; ++i) idx[i] = int32_t(rng() % 1000);
  I vi = loadu<W>(idx);
  float g[16], gm[16];
  int32_t gi[16];
  storeu(g, gather(table, vi));
  storeu(gi, gather(itable, vi));
  vmask<W> m = vmask<W>::from_bits(0x5555);
  storeu(gm, gather(m, table, vi, vfloat<W>(-2.0f)));
  for (int i = 0; i < W; ++i) {
    EXPECT_EQ(g[i], table[idx[i]]);
    EXPECT_EQ(gi[i], itable[idx[i]]);
    EXPECT_EQ(gm[i], (i % 2 == 0) ? table[idx[i]] : -2.0f);
  }
  // scatter to distinct slots
  float dst[W * 2] = {};
  int32_t sidx[16];
  for (int i = 0; i < W; ++i) sidx[i] = 2 * (W - 1 - i);
  scatter(m, dst, loadu<W>(sidx), loadu<W>(g));
  for (int i = 0; i < W; ++i) EXPECT_EQ(dst[sidx[i]], (i % 2 == 0) ? g[i] : 0.0f);
  // permute: reverse lanes
  int32_t rev[16];
  for (int i = 0; i < W; ++i) rev[i] = W - 1 - i;
  float p[16];
  storeu(p, permute(loadu<W>(g), loadu<W>(rev)));
  for (int i = 0; i < W; ++i) EXPECT_EQ(p[i], g[W - 1 - i]);
}

template <int W>
void transpose_swaps_rows_and_columns() {
  vfloat<W> r[W];
  for (int i = 0; i < W; ++i) {
    float row[16];
    for (int j = 0; j < W; ++j) row[j] = float(100 * i + j);
    r[i] = loadu<W>(row);
  }
  transpose(r);
  for (int i = 0; i < W; ++i) {
    float row[16];
    storeu(row, r[i]);
    for (int j = 0; j < W; ++j) EXPECT_EQ(row[j], float(100 * j + i)) << "row " << i << " lane " << j;
  }
}

template <int W>
void rng_bits_identical_to_scalar() {
  using U = vuint<W>;
  for (uint32_t base = 0; base < 4096; base += W) {
    uint32_t pix[16], smp[16], bnc[16], out[16];
    for (int i = 0; i < W; ++i) {
      pix[i] = base + uint32_t(i) * 977u;
      smp[i] = uint32_t(i) % 5;
      bnc[i] = (base / 16) % 9;
    }
    for (uint32_t dim = 0; dim < dims_per_bounce; dim += 5) {
      storeu(out, rng_bits<U>(42, loadu<W>(pix), loadu<W>(smp), loadu<W>(bnc), dim));
      for (int i = 0; i < W; ++i) ASSERT_EQ(out[i], rng_bits<uint32_t>(42, pix[i], smp[i], bnc[i], dim));
      float f[16];
      storeu(f, to_float(loadu<W>(out) >> 8) * vfloat<W>(0x1p-24f));
      for (int i = 0; i < W; ++i) ASSERT_EQ(f[i], bits_to_unit_float(out[i]));
    }
  }
}

}  // namespace
}  // namespace rs::test

/// The 16-lane instantiations (vtypes_avx512.cpp); call only where the CPU has AVX-512.
namespace rs::avx512 {
void arithmetic_matches_scalar_lane_by_lane();
void integer_and_mask_ops_match_scalar();
void compress_store_packs_active_lanes_in_order();
void gather_scatter_permute();
void transpose_swaps_rows_and_columns();
void rng_bits_identical_to_scalar();
}  // namespace rs::avx512
