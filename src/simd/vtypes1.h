// W = 1 "SIMD" operations on plain scalars, with the same names as the wide types.
#pragma once
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include "core/platform.h"

namespace rs {

RS_INLINE float select(bool m, float a, float b) { return m ? a : b; }
RS_INLINE int32_t select(bool m, int32_t a, int32_t b) { return m ? a : b; }
RS_INLINE uint32_t select(bool m, uint32_t a, uint32_t b) { return m ? a : b; }
RS_INLINE bool select(bool m, bool a, bool b) { return m ? a : b; }
RS_INLINE bool any(bool m) { return m; }
RS_INLINE bool all(bool m) { return m; }
RS_INLINE bool none(bool m) { return !m; }
RS_INLINE uint32_t movemask(bool m) { return m ? 1u : 0u; }
RS_INLINE int popcount(bool m) { return m ? 1 : 0; }
RS_INLINE bool andnot(bool a, bool b) { return !a && b; }  ///< !a & b, as the wide versions

RS_INLINE float vmin(float a, float b) { return a < b ? a : b; }
RS_INLINE float vmax(float a, float b) { return a > b ? a : b; }
RS_INLINE int32_t vmin(int32_t a, int32_t b) { return a < b ? a : b; }
RS_INLINE int32_t vmax(int32_t a, int32_t b) { return a > b ? a : b; }
RS_INLINE float fmadd(float a, float b, float c) { return std::fma(a, b, c); }   ///< a*b+c
RS_INLINE float fmsub(float a, float b, float c) { return std::fma(a, b, -c); }  ///< a*b-c
RS_INLINE float fnmadd(float a, float b, float c) { return std::fma(-a, b, c); } ///< -a*b+c
RS_INLINE float vsqrt(float a) { return std::sqrt(a); }
RS_INLINE float vabs(float a) { return std::fabs(a); }
RS_INLINE float vfloor(float a) { return std::floor(a); }
RS_INLINE float rcp(float a) { return 1.0f / a; }
RS_INLINE float copysign_(float a, float s) { return std::copysign(a, s); }
/// a with its sign flipped where s is negative (sign bit set): a ^ (s & -0).
RS_INLINE float xorsign(float a, float s) {
  return std::bit_cast<float>(std::bit_cast<uint32_t>(a) ^ (std::bit_cast<uint32_t>(s) & 0x80000000u));
}
RS_INLINE float reduce_min(float a) { return a; }
RS_INLINE float reduce_max(float a) { return a; }
RS_INLINE float reduce_add(float a) { return a; }
RS_INLINE int32_t reduce_add(int32_t a) { return a; }
RS_INLINE bool is_finite_(float a) { return std::isfinite(a); }
RS_INLINE int32_t to_int(float a) { return int32_t(a); }         ///< truncation
RS_INLINE float to_float(int32_t a) { return float(a); }
RS_INLINE float to_float(uint32_t a) { return float(a); }
RS_INLINE int32_t as_int(float a) { return std::bit_cast<int32_t>(a); }
RS_INLINE float as_float(int32_t a) { return std::bit_cast<float>(a); }
RS_INLINE uint32_t as_uint(int32_t a) { return uint32_t(a); }
RS_INLINE int32_t as_int(uint32_t a) { return int32_t(a); }

/// Masked scalar load / store (W = 1 forms of the wide gathers and compress stores).
RS_INLINE float gather(const float* base, int32_t idx) { return base[idx]; }
RS_INLINE int32_t gather(const int32_t* base, int32_t idx) { return base[idx]; }
RS_INLINE uint32_t gather(const uint32_t* base, int32_t idx) { return base[idx]; }
RS_INLINE float gather(bool m, const float* base, int32_t idx, float fallback) { return m ? base[idx] : fallback; }
RS_INLINE void scatter(bool m, float* base, int32_t idx, float v) { if (m) base[idx] = v; }
RS_INLINE void scatter(bool m, int32_t* base, int32_t idx, int32_t v) { if (m) base[idx] = v; }
/// Writes v to dst if m; returns the number of values written (pack-store).
RS_INLINE int compress_store(bool m, float* dst, float v) { if (m) *dst = v; return m; }
RS_INLINE int compress_store(bool m, int32_t* dst, int32_t v) { if (m) *dst = v; return m; }
RS_INLINE int compress_store(bool m, uint32_t* dst, uint32_t v) { if (m) *dst = v; return m; }

/// Lane access (identity for W = 1).
RS_INLINE float lane(float a, int) { return a; }
RS_INLINE int32_t lane(int32_t a, int) { return a; }
RS_INLINE uint32_t lane(uint32_t a, int) { return a; }
RS_INLINE bool lane(bool a, int) { return a; }

template <class T> RS_INLINE T load(const T* p) { return *p; }
template <class T> RS_INLINE void store(T* p, T v) { *p = v; }

}  // namespace rs
