// 8-wide AVX2 types: vfloat8, vint8, vuint8, vmask8 (mask as a full-width __m256).
#pragma once
#include <immintrin.h>
#include <cstdint>
#include "core/platform.h"
#include "simd/compress_table.h"

namespace rs {

struct vmask8;
struct vint8;
struct vuint8;

struct vfloat8 {
  __m256 v;
  RS_INLINE vfloat8() = default;
  RS_INLINE vfloat8(__m256 x) : v(x) {}
  RS_INLINE vfloat8(float s) : v(_mm256_set1_ps(s)) {}
  RS_INLINE operator __m256() const { return v; }
  static RS_INLINE vfloat8 load(const float* p) { return _mm256_load_ps(p); }   ///< 32-byte aligned
  static RS_INLINE vfloat8 loadu(const float* p) { return _mm256_loadu_ps(p); }
  RS_INLINE void store(float* p) const { _mm256_store_ps(p, v); }
  RS_INLINE void storeu(float* p) const { _mm256_storeu_ps(p, v); }
  RS_INLINE float operator[](int i) const { alignas(32) float t[8]; _mm256_store_ps(t, v); return t[i]; }
};

struct vmask8 {
  __m256 v;
  RS_INLINE vmask8() = default;
  RS_INLINE vmask8(__m256 x) : v(x) {}
  RS_INLINE explicit vmask8(__m256i x) : v(_mm256_castsi256_ps(x)) {}
  RS_INLINE vmask8(bool b) : v(_mm256_castsi256_ps(_mm256_set1_epi32(b ? -1 : 0))) {}
  RS_INLINE operator __m256() const { return v; }
  RS_INLINE bool operator[](int i) const { return (_mm256_movemask_ps(v) >> i) & 1; }
  /// Mask from the low 8 bits of `bits` (bit i = lane i).
  static RS_INLINE vmask8 from_bits(uint32_t bits) {
    __m256i b = _mm256_and_si256(_mm256_set1_epi32(int(bits)), _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128));
    return vmask8(_mm256_cmpeq_epi32(b, _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128)));
  }
};

struct vint8 {
  __m256i v;
  RS_INLINE vint8() = default;
  RS_INLINE vint8(__m256i x) : v(x) {}
  RS_INLINE vint8(int32_t s) : v(_mm256_set1_epi32(s)) {}
  RS_INLINE operator __m256i() const { return v; }
  static RS_INLINE vint8 load(const int32_t* p) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(p)); }
  static RS_INLINE vint8 loadu(const int32_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
  RS_INLINE void store(int32_t* p) const { _mm256_store_si256(reinterpret_cast<__m256i*>(p), v); }
  RS_INLINE void storeu(int32_t* p) const { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
  RS_INLINE int32_t operator[](int i) const { alignas(32) int32_t t[8]; store(t); return t[i]; }
};

/// Unsigned 32-bit lanes: >> is a logical shift and * wraps, as for uint32_t (hashing, bits).
struct vuint8 {
  __m256i v;
  RS_INLINE vuint8() = default;
  RS_INLINE vuint8(__m256i x) : v(x) {}
  RS_INLINE vuint8(uint32_t s) : v(_mm256_set1_epi32(int32_t(s))) {}
  RS_INLINE operator __m256i() const { return v; }
  static RS_INLINE vuint8 loadu(const uint32_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
  RS_INLINE void storeu(uint32_t* p) const { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
  RS_INLINE uint32_t operator[](int i) const { alignas(32) uint32_t t[8]; storeu(t); return t[i]; }
};

// ---- vfloat8 arithmetic and comparisons ----
RS_INLINE vfloat8 operator+(vfloat8 a, vfloat8 b) { return _mm256_add_ps(a, b); }
RS_INLINE vfloat8 operator-(vfloat8 a, vfloat8 b) { return _mm256_sub_ps(a, b); }
RS_INLINE vfloat8 operator*(vfloat8 a, vfloat8 b) { return _mm256_mul_ps(a, b); }
RS_INLINE vfloat8 operator/(vfloat8 a, vfloat8 b) { return _mm256_div_ps(a, b); }
RS_INLINE vfloat8 operator-(vfloat8 a) { return _mm256_xor_ps(a, _mm256_set1_ps(-0.0f)); }
RS_INLINE vfloat8& operator+=(vfloat8& a, vfloat8 b) { return a = a + b; }
RS_INLINE vfloat8& operator-=(vfloat8& a, vfloat8 b) { return a = a - b; }
RS_INLINE vfloat8& operator*=(vfloat8& a, vfloat8 b) { return a = a * b; }
RS_INLINE vfloat8& operator/=(vfloat8& a, vfloat8 b) { return a = a / b; }
RS_INLINE vmask8 operator<(vfloat8 a, vfloat8 b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
RS_INLINE vmask8 operator<=(vfloat8 a, vfloat8 b) { return _mm256_cmp_ps(a, b, _CMP_LE_OQ); }
RS_INLINE vmask8 operator>(vfloat8 a, vfloat8 b) { return _mm256_cmp_ps(a, b, _CMP_GT_OQ); }
RS_INLINE vmask8 operator>=(vfloat8 a, vfloat8 b) { return _mm256_cmp_ps(a, b, _CMP_GE_OQ); }
RS_INLINE vmask8 operator==(vfloat8 a, vfloat8 b) { return _mm256_cmp_ps(a, b, _CMP_EQ_OQ); }
RS_INLINE vmask8 operator!=(vfloat8 a, vfloat8 b) { return _mm256_cmp_ps(a, b, _CMP_NEQ_UQ); }
RS_INLINE vfloat8 vmin(vfloat8 a, vfloat8 b) { return _mm256_min_ps(a, b); }
RS_INLINE vfloat8 vmax(vfloat8 a, vfloat8 b) { return _mm256_max_ps(a, b); }
RS_INLINE vfloat8 fmadd(vfloat8 a, vfloat8 b, vfloat8 c) { return _mm256_fmadd_ps(a, b, c); }
RS_INLINE vfloat8 fmsub(vfloat8 a, vfloat8 b, vfloat8 c) { return _mm256_fmsub_ps(a, b, c); }
RS_INLINE vfloat8 fnmadd(vfloat8 a, vfloat8 b, vfloat8 c) { return _mm256_fnmadd_ps(a, b, c); }
RS_INLINE vfloat8 vsqrt(vfloat8 a) { return _mm256_sqrt_ps(a); }
RS_INLINE vfloat8 vabs(vfloat8 a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); }
RS_INLINE vfloat8 vfloor(vfloat8 a) { return _mm256_floor_ps(a); }
RS_INLINE vfloat8 rcp(vfloat8 a) { return _mm256_div_ps(_mm256_set1_ps(1.0f), a); }
RS_INLINE vfloat8 copysign_(vfloat8 a, vfloat8 s) {
  const __m256 sign = _mm256_set1_ps(-0.0f);
  return _mm256_or_ps(_mm256_andnot_ps(sign, a), _mm256_and_ps(sign, s));
}
/// a with its sign flipped where s is negative (sign bit set): a ^ (s & -0).
RS_INLINE vfloat8 xorsign(vfloat8 a, vfloat8 s) { return _mm256_xor_ps(a, _mm256_and_ps(s, _mm256_set1_ps(-0.0f))); }
RS_INLINE vmask8 is_finite_(vfloat8 a) { return vabs(a) <= vfloat8(3.402823466e38f); }
RS_INLINE vfloat8 select(vmask8 m, vfloat8 a, vfloat8 b) { return _mm256_blendv_ps(b, a, m); }
RS_INLINE float reduce_min(vfloat8 a) {
  __m128 m = _mm_min_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
  m = _mm_min_ps(m, _mm_movehl_ps(m, m));
  m = _mm_min_ss(m, _mm_movehdup_ps(m));
  return _mm_cvtss_f32(m);
}
RS_INLINE float reduce_max(vfloat8 a) {
  __m128 m = _mm_max_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
  m = _mm_max_ps(m, _mm_movehl_ps(m, m));
  m = _mm_max_ss(m, _mm_movehdup_ps(m));
  return _mm_cvtss_f32(m);
}
RS_INLINE float reduce_add(vfloat8 a) {
  __m128 s = _mm_add_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

// ---- masks ----
RS_INLINE vmask8 operator&(vmask8 a, vmask8 b) { return _mm256_and_ps(a, b); }
RS_INLINE vmask8 operator|(vmask8 a, vmask8 b) { return _mm256_or_ps(a, b); }
RS_INLINE vmask8 operator^(vmask8 a, vmask8 b) { return _mm256_xor_ps(a, b); }
RS_INLINE vmask8 operator!(vmask8 a) { return _mm256_xor_ps(a, _mm256_castsi256_ps(_mm256_set1_epi32(-1))); }
RS_INLINE vmask8& operator&=(vmask8& a, vmask8 b) { return a = a & b; }
RS_INLINE vmask8& operator|=(vmask8& a, vmask8 b) { return a = a | b; }
RS_INLINE vmask8 andnot(vmask8 a, vmask8 b) { return _mm256_andnot_ps(a, b); }  ///< !a & b
RS_INLINE vmask8 select(vmask8 m, vmask8 a, vmask8 b) { return _mm256_blendv_ps(b, a, m); }
RS_INLINE uint32_t movemask(vmask8 m) { return uint32_t(_mm256_movemask_ps(m)); }
RS_INLINE bool any(vmask8 m) { return _mm256_movemask_ps(m) != 0; }
RS_INLINE bool all(vmask8 m) { return _mm256_movemask_ps(m) == 0xFF; }
RS_INLINE bool none(vmask8 m) { return _mm256_movemask_ps(m) == 0; }
RS_INLINE int popcount(vmask8 m) { return __builtin_popcount(movemask(m)); }

// ---- vint8 ----
RS_INLINE vint8 operator+(vint8 a, vint8 b) { return _mm256_add_epi32(a, b); }
RS_INLINE vint8 operator-(vint8 a, vint8 b) { return _mm256_sub_epi32(a, b); }
RS_INLINE vint8 operator*(vint8 a, vint8 b) { return _mm256_mullo_epi32(a, b); }
RS_INLINE vint8 operator&(vint8 a, vint8 b) { return _mm256_and_si256(a, b); }
RS_INLINE vint8 operator|(vint8 a, vint8 b) { return _mm256_or_si256(a, b); }
RS_INLINE vint8 operator^(vint8 a, vint8 b) { return _mm256_xor_si256(a, b); }
RS_INLINE vint8 operator<<(vint8 a, int s) { return _mm256_slli_epi32(a, s); }
RS_INLINE vint8 operator>>(vint8 a, int s) { return _mm256_srai_epi32(a, s); }  ///< arithmetic, as int32_t
RS_INLINE vint8& operator+=(vint8& a, vint8 b) { return a = a + b; }
RS_INLINE vmask8 operator==(vint8 a, vint8 b) { return vmask8(_mm256_cmpeq_epi32(a, b)); }
RS_INLINE vmask8 operator!=(vint8 a, vint8 b) { return !(a == b); }
RS_INLINE vmask8 operator>(vint8 a, vint8 b) { return vmask8(_mm256_cmpgt_epi32(a, b)); }
RS_INLINE vmask8 operator<(vint8 a, vint8 b) { return vmask8(_mm256_cmpgt_epi32(b, a)); }
RS_INLINE vmask8 operator>=(vint8 a, vint8 b) { return !(a < b); }
RS_INLINE vmask8 operator<=(vint8 a, vint8 b) { return !(a > b); }
RS_INLINE vint8 vmin(vint8 a, vint8 b) { return _mm256_min_epi32(a, b); }
RS_INLINE vint8 vmax(vint8 a, vint8 b) { return _mm256_max_epi32(a, b); }
RS_INLINE vint8 select(vmask8 m, vint8 a, vint8 b) {
  return _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(b), _mm256_castsi256_ps(a), m));
}
RS_INLINE int32_t reduce_add(vint8 a) {
  __m128i s = _mm_add_epi32(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0x4E));
  s = _mm_add_epi32(s, _mm_shuffle_epi32(s, 0xB1));
  return _mm_cvtsi128_si32(s);
}

// ---- vuint8 ----
RS_INLINE vuint8 operator+(vuint8 a, vuint8 b) { return _mm256_add_epi32(a, b); }
RS_INLINE vuint8 operator-(vuint8 a, vuint8 b) { return _mm256_sub_epi32(a, b); }
RS_INLINE vuint8 operator*(vuint8 a, vuint8 b) { return _mm256_mullo_epi32(a, b); }
RS_INLINE vuint8 operator&(vuint8 a, vuint8 b) { return _mm256_and_si256(a, b); }
RS_INLINE vuint8 operator|(vuint8 a, vuint8 b) { return _mm256_or_si256(a, b); }
RS_INLINE vuint8 operator^(vuint8 a, vuint8 b) { return _mm256_xor_si256(a, b); }
RS_INLINE vuint8 operator<<(vuint8 a, int s) { return _mm256_slli_epi32(a, s); }
RS_INLINE vuint8 operator>>(vuint8 a, int s) { return _mm256_srli_epi32(a, s); }
RS_INLINE vmask8 operator==(vuint8 a, vuint8 b) { return vmask8(_mm256_cmpeq_epi32(a, b)); }
RS_INLINE vuint8 select(vmask8 m, vuint8 a, vuint8 b) {
  return _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(b), _mm256_castsi256_ps(a), m));
}

// ---- conversions ----
RS_INLINE vint8 to_int(vfloat8 a) { return _mm256_cvttps_epi32(a); }  ///< truncation
RS_INLINE vfloat8 to_float(vint8 a) { return _mm256_cvtepi32_ps(a); }
/// Exact for values < 2^24 (bits >> 8 in the RNG), as uint32 -> float there.
RS_INLINE vfloat8 to_float(vuint8 a) {
  // Split into high and low 16 bits so values >= 2^31 convert correctly.
  __m256i lo = _mm256_and_si256(a, _mm256_set1_epi32(0xFFFF));
  __m256i hi = _mm256_srli_epi32(a, 16);
  return _mm256_fmadd_ps(_mm256_cvtepi32_ps(hi), _mm256_set1_ps(65536.0f), _mm256_cvtepi32_ps(lo));
}
RS_INLINE vint8 as_int(vfloat8 a) { return _mm256_castps_si256(a); }
RS_INLINE vfloat8 as_float(vint8 a) { return _mm256_castsi256_ps(a); }
RS_INLINE vuint8 as_uint(vint8 a) { return vuint8(a.v); }
RS_INLINE vint8 as_int(vuint8 a) { return vint8(a.v); }
RS_INLINE vint8 as_int(vmask8 m) { return _mm256_castps_si256(m); }

// ---- memory: gather, scatter, compress (pack-store) ----
RS_INLINE vfloat8 gather(const float* base, vint8 idx) { return _mm256_i32gather_ps(base, idx, 4); }
RS_INLINE vint8 gather(const int32_t* base, vint8 idx) {
  return _mm256_i32gather_epi32(reinterpret_cast<const int*>(base), idx, 4);
}
RS_INLINE vuint8 gather(const uint32_t* base, vint8 idx) {
  return _mm256_i32gather_epi32(reinterpret_cast<const int*>(base), idx, 4);
}
/// Gathers active lanes; inactive lanes get `fallback` and are not read.
RS_INLINE vfloat8 gather(vmask8 m, const float* base, vint8 idx, vfloat8 fallback) {
  return _mm256_mask_i32gather_ps(fallback, base, idx, m, 4);
}
RS_INLINE void scatter(vmask8 m, float* base, vint8 idx, vfloat8 v) {
  alignas(32) int32_t i[8]; alignas(32) float f[8];
  idx.store(i); v.store(f);
  for (uint32_t bits = movemask(m); bits; bits &= bits - 1) { int k = __builtin_ctz(bits); base[i[k]] = f[k]; }
}
RS_INLINE void scatter(vmask8 m, int32_t* base, vint8 idx, vint8 v) {
  alignas(32) int32_t i[8]; alignas(32) int32_t f[8];
  idx.store(i); v.store(f);
  for (uint32_t bits = movemask(m); bits; bits &= bits - 1) { int k = __builtin_ctz(bits); base[i[k]] = f[k]; }
}
/// Permutes lanes: result lane i = a[idx[i] & 7].
RS_INLINE vfloat8 permute(vfloat8 a, vint8 idx) { return _mm256_permutevar8x32_ps(a, idx); }
RS_INLINE vint8 permute(vint8 a, vint8 idx) { return _mm256_permutevar8x32_epi32(a, idx); }
/// Transposes the 8x8 matrix of rows r[0..8): afterwards r[i] lane j is the old r[j] lane i
/// (W vectors of fields into W records; 24 shuffles).
RS_INLINE void transpose(vfloat8 (&r)[8]) {
  __m256 t[8], u[8];
  for (int i = 0; i < 8; i += 2) {
    t[i] = _mm256_unpacklo_ps(r[i], r[i + 1]);
    t[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);
  }
  for (int i = 0; i < 8; i += 4) {
    u[i] = _mm256_shuffle_ps(t[i], t[i + 2], 0x44);
    u[i + 1] = _mm256_shuffle_ps(t[i], t[i + 2], 0xEE);
    u[i + 2] = _mm256_shuffle_ps(t[i + 1], t[i + 3], 0x44);
    u[i + 3] = _mm256_shuffle_ps(t[i + 1], t[i + 3], 0xEE);
  }
  for (int i = 0; i < 4; ++i) {
    r[i] = _mm256_permute2f128_ps(u[i], u[i + 4], 0x20);
    r[i + 4] = _mm256_permute2f128_ps(u[i], u[i + 4], 0x31);
  }
}
/// Packs the active lanes of v to the front (AVX2 has no compress: a 256-entry permutation
/// table indexed by the movemask, as in Embree/protoray) and stores all 8 lanes unaligned at
/// dst, so dst needs 8 writable slots. Returns the number of active lanes.
RS_INLINE int compress_store(vmask8 m, float* dst, vfloat8 v) {
  uint32_t bits = movemask(m);
  _mm256_storeu_ps(dst, _mm256_permutevar8x32_ps(v, compress_permutation8(bits)));
  return __builtin_popcount(bits);
}
RS_INLINE int compress_store(vmask8 m, int32_t* dst, vint8 v) {
  uint32_t bits = movemask(m);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst), _mm256_permutevar8x32_epi32(v, compress_permutation8(bits)));
  return __builtin_popcount(bits);
}
RS_INLINE int compress_store(vmask8 m, uint32_t* dst, vuint8 v) {
  return compress_store(m, reinterpret_cast<int32_t*>(dst), vint8(v.v));
}
RS_INLINE float lane(vfloat8 a, int i) { return a[i]; }
RS_INLINE int32_t lane(vint8 a, int i) { return a[i]; }
RS_INLINE uint32_t lane(vuint8 a, int i) { return a[i]; }
RS_INLINE bool lane(vmask8 a, int i) { return a[i]; }

}  // namespace rs
