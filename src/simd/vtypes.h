// One family of SIMD types for every width: vfloat<W>, vint<W>, vuint<W>, vmask<W>.
// W = 1 is plain float / int32_t / uint32_t / bool (Embree's varying.h idea), so a kernel
// written once as a template over W is the scalar code at W = 1. W = 8 needs AVX2 (+FMA),
// W = 16 needs AVX-512 (F, DQ, BW, VL); include only from TUs compiled for such an ISA.
//
// Why own wrappers instead of std::experimental::simd: traversal and stream compaction need
// runtime permutes, compress-stores, gathers and movemask, which the TS lacks (see STYLE.md 2.3).
#pragma once
#include <cmath>
#include <cstdint>
#include "core/platform.h"
#include "simd/vtypes1.h"
#if defined(__AVX2__)
#include "simd/vtypes8.h"
#endif
#if defined(__AVX512F__)
#include "simd/vtypes16.h"
#endif

namespace rs {

template <int W> struct VTypes;
template <> struct VTypes<1> { using F = float; using I = int32_t; using U = uint32_t; using M = bool; };
#if defined(__AVX2__)
template <> struct VTypes<8> { using F = vfloat8; using I = vint8; using U = vuint8; using M = vmask8; };
#endif
#if defined(__AVX512F__)
template <> struct VTypes<16> { using F = vfloat16; using I = vint16; using U = vuint16; using M = vmask16; };
#endif

template <int W> using vfloat = typename VTypes<W>::F;
template <int W> using vint = typename VTypes<W>::I;
template <int W> using vuint = typename VTypes<W>::U;
template <int W> using vmask = typename VTypes<W>::M;

/// Lane i holds i (0, 1, ..., W-1); used to mask tail lanes: lane_index<W>() < count.
template <int W> RS_INLINE vint<W> lane_index();
template <> RS_INLINE int32_t lane_index<1>() { return 0; }
#if defined(__AVX2__)
template <> RS_INLINE vint8 lane_index<8>() { return vint8(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)); }
#endif
#if defined(__AVX512F__)
template <> RS_INLINE vint16 lane_index<16>() {
  return vint16(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
}
#endif

/// Mask of the first `count` lanes (count may exceed W).
template <int W> RS_INLINE vmask<W> first_lanes(int count) { return lane_index<W>() < vint<W>(count); }

}  // namespace rs

namespace rs {

/// Unaligned loads of W consecutive values (W = 1: a plain load).
template <int W> RS_INLINE vfloat<W> loadu(const float* p) {
  if constexpr (W == 1) return *p; else return vfloat<W>::loadu(p);
}
template <int W> RS_INLINE vint<W> loadu(const int32_t* p) {
  if constexpr (W == 1) return *p; else return vint<W>::loadu(p);
}
template <int W> RS_INLINE vuint<W> loadu(const uint32_t* p) {
  if constexpr (W == 1) return *p; else return vuint<W>::loadu(p);
}
RS_INLINE void storeu(float* p, float v) { *p = v; }
RS_INLINE void storeu(int32_t* p, int32_t v) { *p = v; }
RS_INLINE void storeu(uint32_t* p, uint32_t v) { *p = v; }
#if defined(__AVX2__)
RS_INLINE void storeu(float* p, vfloat8 v) { v.storeu(p); }
RS_INLINE void storeu(int32_t* p, vint8 v) { v.storeu(p); }
RS_INLINE void storeu(uint32_t* p, vuint8 v) { v.storeu(p); }
#endif
#if defined(__AVX512F__)
RS_INLINE void storeu(float* p, vfloat16 v) { v.storeu(p); }
RS_INLINE void storeu(int32_t* p, vint16 v) { v.storeu(p); }
RS_INLINE void storeu(uint32_t* p, vuint16 v) { v.storeu(p); }
#endif

}  // namespace rs
