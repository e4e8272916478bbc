// 16-wide AVX-512 types: vfloat16, vint16, vuint16, vmask16 (an opmask register).
#pragma once
#include <immintrin.h>
#include <cstdint>
#include "core/platform.h"

namespace rs {

struct vmask16 {
  __mmask16 v;
  RS_INLINE vmask16() = default;
  RS_INLINE vmask16(__mmask16 x) : v(x) {}
  RS_INLINE vmask16(bool b) : v(b ? 0xFFFF : 0) {}
  RS_INLINE operator __mmask16() const { return v; }
  RS_INLINE bool operator[](int i) const { return (v >> i) & 1; }
  static RS_INLINE vmask16 from_bits(uint32_t bits) { return __mmask16(bits); }
};

struct vfloat16 {
  __m512 v;
  RS_INLINE vfloat16() = default;
  RS_INLINE vfloat16(__m512 x) : v(x) {}
  RS_INLINE vfloat16(float s) : v(_mm512_set1_ps(s)) {}
  RS_INLINE operator __m512() const { return v; }
  static RS_INLINE vfloat16 load(const float* p) { return _mm512_load_ps(p); }  ///< 64-byte aligned
  static RS_INLINE vfloat16 loadu(const float* p) { return _mm512_loadu_ps(p); }
  RS_INLINE void store(float* p) const { _mm512_store_ps(p, v); }
  RS_INLINE void storeu(float* p) const { _mm512_storeu_ps(p, v); }
  RS_INLINE float operator[](int i) const { alignas(64) float t[16]; _mm512_store_ps(t, v); return t[i]; }
};

struct vint16 {
  __m512i v;
  RS_INLINE vint16() = default;
  RS_INLINE vint16(__m512i x) : v(x) {}
  RS_INLINE vint16(int32_t s) : v(_mm512_set1_epi32(s)) {}
  RS_INLINE operator __m512i() const { return v; }
  static RS_INLINE vint16 load(const int32_t* p) { return _mm512_load_si512(p); }
  static RS_INLINE vint16 loadu(const int32_t* p) { return _mm512_loadu_si512(p); }
  RS_INLINE void store(int32_t* p) const { _mm512_store_si512(p, v); }
  RS_INLINE void storeu(int32_t* p) const { _mm512_storeu_si512(p, v); }
  RS_INLINE int32_t operator[](int i) const { alignas(64) int32_t t[16]; store(t); return t[i]; }
};

/// Unsigned 32-bit lanes: >> is a logical shift and * wraps, as for uint32_t.
struct vuint16 {
  __m512i v;
  RS_INLINE vuint16() = default;
  RS_INLINE vuint16(__m512i x) : v(x) {}
  RS_INLINE vuint16(uint32_t s) : v(_mm512_set1_epi32(int32_t(s))) {}
  RS_INLINE operator __m512i() const { return v; }
  static RS_INLINE vuint16 loadu(const uint32_t* p) { return _mm512_loadu_si512(p); }
  RS_INLINE void storeu(uint32_t* p) const { _mm512_storeu_si512(p, v); }
  RS_INLINE uint32_t operator[](int i) const { alignas(64) uint32_t t[16]; storeu(t); return t[i]; }
};

// ---- vfloat16 ----
RS_INLINE vfloat16 operator+(vfloat16 a, vfloat16 b) { return _mm512_add_ps(a, b); }
RS_INLINE vfloat16 operator-(vfloat16 a, vfloat16 b) { return _mm512_sub_ps(a, b); }
RS_INLINE vfloat16 operator*(vfloat16 a, vfloat16 b) { return _mm512_mul_ps(a, b); }
RS_INLINE vfloat16 operator/(vfloat16 a, vfloat16 b) { return _mm512_div_ps(a, b); }
RS_INLINE vfloat16 operator-(vfloat16 a) {
  return _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a), _mm512_set1_epi32(int32_t(0x80000000u))));
}
RS_INLINE vfloat16& operator+=(vfloat16& a, vfloat16 b) { return a = a + b; }
RS_INLINE vfloat16& operator-=(vfloat16& a, vfloat16 b) { return a = a - b; }
RS_INLINE vfloat16& operator*=(vfloat16& a, vfloat16 b) { return a = a * b; }
RS_INLINE vfloat16& operator/=(vfloat16& a, vfloat16 b) { return a = a / b; }
RS_INLINE vmask16 operator<(vfloat16 a, vfloat16 b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); }
RS_INLINE vmask16 operator<=(vfloat16 a, vfloat16 b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ); }
RS_INLINE vmask16 operator>(vfloat16 a, vfloat16 b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OQ); }
RS_INLINE vmask16 operator>=(vfloat16 a, vfloat16 b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OQ); }
RS_INLINE vmask16 operator==(vfloat16 a, vfloat16 b) { return _mm512_cmp_ps_mask(a, b, _CMP_EQ_OQ); }
RS_INLINE vmask16 operator!=(vfloat16 a, vfloat16 b) { return _mm512_cmp_ps_mask(a, b, _CMP_NEQ_UQ); }
RS_INLINE vfloat16 vmin(vfloat16 a, vfloat16 b) { return _mm512_min_ps(a, b); }
RS_INLINE vfloat16 vmax(vfloat16 a, vfloat16 b) { return _mm512_max_ps(a, b); }
RS_INLINE vfloat16 fmadd(vfloat16 a, vfloat16 b, vfloat16 c) { return _mm512_fmadd_ps(a, b, c); }
RS_INLINE vfloat16 fmsub(vfloat16 a, vfloat16 b, vfloat16 c) { return _mm512_fmsub_ps(a, b, c); }
RS_INLINE vfloat16 fnmadd(vfloat16 a, vfloat16 b, vfloat16 c) { return _mm512_fnmadd_ps(a, b, c); }
RS_INLINE vfloat16 vsqrt(vfloat16 a) { return _mm512_sqrt_ps(a); }
RS_INLINE vfloat16 vabs(vfloat16 a) { return _mm512_abs_ps(a); }
RS_INLINE vfloat16 vfloor(vfloat16 a) { return _mm512_roundscale_ps(a, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC); }
RS_INLINE vfloat16 rcp(vfloat16 a) { return _mm512_div_ps(_mm512_set1_ps(1.0f), a); }
RS_INLINE vfloat16 copysign_(vfloat16 a, vfloat16 s) {
  const __m512i sign = _mm512_set1_epi32(int32_t(0x80000000u));
  // sign ? s : a, bitwise, as one ternary-logic op
  return _mm512_castsi512_ps(
      _mm512_ternarylogic_epi32(sign, _mm512_castps_si512(s), _mm512_castps_si512(a), 0xCA));
}
/// a with its sign flipped where s is negative (sign bit set): a ^ (s & -0).
RS_INLINE vfloat16 xorsign(vfloat16 a, vfloat16 s) { return _mm512_xor_ps(a, _mm512_and_ps(s, _mm512_set1_ps(-0.0f))); }
RS_INLINE vmask16 is_finite_(vfloat16 a) { return vabs(a) <= vfloat16(3.402823466e38f); }
RS_INLINE vfloat16 select(vmask16 m, vfloat16 a, vfloat16 b) { return _mm512_mask_blend_ps(m, b, a); }
RS_INLINE float reduce_min(vfloat16 a) { return _mm512_reduce_min_ps(a); }
RS_INLINE float reduce_max(vfloat16 a) { return _mm512_reduce_max_ps(a); }
RS_INLINE float reduce_add(vfloat16 a) { return _mm512_reduce_add_ps(a); }

// ---- masks ----
RS_INLINE vmask16 operator&(vmask16 a, vmask16 b) { return __mmask16(a.v & b.v); }
RS_INLINE vmask16 operator|(vmask16 a, vmask16 b) { return __mmask16(a.v | b.v); }
RS_INLINE vmask16 operator^(vmask16 a, vmask16 b) { return __mmask16(a.v ^ b.v); }
RS_INLINE vmask16 operator!(vmask16 a) { return __mmask16(~a.v); }
RS_INLINE vmask16& operator&=(vmask16& a, vmask16 b) { return a = a & b; }
RS_INLINE vmask16& operator|=(vmask16& a, vmask16 b) { return a = a | b; }
RS_INLINE vmask16 andnot(vmask16 a, vmask16 b) { return __mmask16(~a.v & b.v); }  ///< !a & b
RS_INLINE vmask16 select(vmask16 m, vmask16 a, vmask16 b) { return __mmask16((m.v & a.v) | (~m.v & b.v)); }
RS_INLINE uint32_t movemask(vmask16 m) { return m.v; }
RS_INLINE bool any(vmask16 m) { return m.v != 0; }
RS_INLINE bool all(vmask16 m) { return m.v == 0xFFFF; }
RS_INLINE bool none(vmask16 m) { return m.v == 0; }
RS_INLINE int popcount(vmask16 m) { return __builtin_popcount(m.v); }

// ---- vint16 ----
RS_INLINE vint16 operator+(vint16 a, vint16 b) { return _mm512_add_epi32(a, b); }
RS_INLINE vint16 operator-(vint16 a, vint16 b) { return _mm512_sub_epi32(a, b); }
RS_INLINE vint16 operator*(vint16 a, vint16 b) { return _mm512_mullo_epi32(a, b); }
RS_INLINE vint16 operator&(vint16 a, vint16 b) { return _mm512_and_si512(a, b); }
RS_INLINE vint16 operator|(vint16 a, vint16 b) { return _mm512_or_si512(a, b); }
RS_INLINE vint16 operator^(vint16 a, vint16 b) { return _mm512_xor_si512(a, b); }
RS_INLINE vint16 operator<<(vint16 a, int s) { return _mm512_slli_epi32(a, unsigned(s)); }
RS_INLINE vint16 operator>>(vint16 a, int s) { return _mm512_srai_epi32(a, unsigned(s)); }  ///< arithmetic
RS_INLINE vint16& operator+=(vint16& a, vint16 b) { return a = a + b; }
RS_INLINE vmask16 operator==(vint16 a, vint16 b) { return _mm512_cmpeq_epi32_mask(a, b); }
RS_INLINE vmask16 operator!=(vint16 a, vint16 b) { return _mm512_cmpneq_epi32_mask(a, b); }
RS_INLINE vmask16 operator>(vint16 a, vint16 b) { return _mm512_cmpgt_epi32_mask(a, b); }
RS_INLINE vmask16 operator<(vint16 a, vint16 b) { return _mm512_cmplt_epi32_mask(a, b); }
RS_INLINE vmask16 operator>=(vint16 a, vint16 b) { return _mm512_cmpge_epi32_mask(a, b); }
RS_INLINE vmask16 operator<=(vint16 a, vint16 b) { return _mm512_cmple_epi32_mask(a, b); }
RS_INLINE vint16 vmin(vint16 a, vint16 b) { return _mm512_min_epi32(a, b); }
RS_INLINE vint16 vmax(vint16 a, vint16 b) { return _mm512_max_epi32(a, b); }
RS_INLINE vint16 select(vmask16 m, vint16 a, vint16 b) { return _mm512_mask_blend_epi32(m, b, a); }
RS_INLINE int32_t reduce_add(vint16 a) { return _mm512_reduce_add_epi32(a); }

// ---- vuint16 ----
RS_INLINE vuint16 operator+(vuint16 a, vuint16 b) { return _mm512_add_epi32(a, b); }
RS_INLINE vuint16 operator-(vuint16 a, vuint16 b) { return _mm512_sub_epi32(a, b); }
RS_INLINE vuint16 operator*(vuint16 a, vuint16 b) { return _mm512_mullo_epi32(a, b); }
RS_INLINE vuint16 operator&(vuint16 a, vuint16 b) { return _mm512_and_si512(a, b); }
RS_INLINE vuint16 operator|(vuint16 a, vuint16 b) { return _mm512_or_si512(a, b); }
RS_INLINE vuint16 operator^(vuint16 a, vuint16 b) { return _mm512_xor_si512(a, b); }
RS_INLINE vuint16 operator<<(vuint16 a, int s) { return _mm512_slli_epi32(a, unsigned(s)); }
RS_INLINE vuint16 operator>>(vuint16 a, int s) { return _mm512_srli_epi32(a, unsigned(s)); }
RS_INLINE vmask16 operator==(vuint16 a, vuint16 b) { return _mm512_cmpeq_epi32_mask(a, b); }
RS_INLINE vuint16 select(vmask16 m, vuint16 a, vuint16 b) { return _mm512_mask_blend_epi32(m, b, a); }

// ---- conversions ----
RS_INLINE vint16 to_int(vfloat16 a) { return _mm512_cvttps_epi32(a); }
RS_INLINE vfloat16 to_float(vint16 a) { return _mm512_cvtepi32_ps(a); }
RS_INLINE vfloat16 to_float(vuint16 a) { return _mm512_cvtepu32_ps(a); }
RS_INLINE vint16 as_int(vfloat16 a) { return _mm512_castps_si512(a); }
RS_INLINE vfloat16 as_float(vint16 a) { return _mm512_castsi512_ps(a); }
RS_INLINE vuint16 as_uint(vint16 a) { return vuint16(a.v); }
RS_INLINE vint16 as_int(vuint16 a) { return vint16(a.v); }
RS_INLINE vint16 as_int(vmask16 m) { return _mm512_movm_epi32(m); }

// ---- memory ----
RS_INLINE vfloat16 gather(const float* base, vint16 idx) { return _mm512_i32gather_ps(idx, base, 4); }
RS_INLINE vint16 gather(const int32_t* base, vint16 idx) { return _mm512_i32gather_epi32(idx, base, 4); }
RS_INLINE vuint16 gather(const uint32_t* base, vint16 idx) { return _mm512_i32gather_epi32(idx, base, 4); }
RS_INLINE vfloat16 gather(vmask16 m, const float* base, vint16 idx, vfloat16 fallback) {
  return _mm512_mask_i32gather_ps(fallback, m, idx, base, 4);
}
RS_INLINE void scatter(vmask16 m, float* base, vint16 idx, vfloat16 v) { _mm512_mask_i32scatter_ps(base, m, idx, v, 4); }
RS_INLINE void scatter(vmask16 m, int32_t* base, vint16 idx, vint16 v) {
  _mm512_mask_i32scatter_epi32(base, m, idx, v, 4);
}
/// Result lane i = a[idx[i] & 15].
RS_INLINE vfloat16 permute(vfloat16 a, vint16 idx) { return _mm512_permutexvar_ps(idx, a); }
RS_INLINE vint16 permute(vint16 a, vint16 idx) { return _mm512_permutexvar_epi32(idx, a); }
/// Transposes the 16x16 matrix of rows r[0..16): afterwards r[i] lane j is the old r[j] lane i
/// (W vectors of fields into W records; 64 shuffles).
RS_INLINE void transpose(vfloat16 (&r)[16]) {
  __m512 t[16], u[16];
  for (int i = 0; i < 16; i += 2) {  // per 128-bit lane q: (a0 b0 a1 b1), (a2 b2 a3 b3)
    t[i] = _mm512_unpacklo_ps(r[i], r[i + 1]);
    t[i + 1] = _mm512_unpackhi_ps(r[i], r[i + 1]);
  }
  for (int i = 0; i < 16; i += 4) {  // u[i + m], lane q: column 4q + m of rows i..i+3
    const auto pd = [](__m512 a) { return _mm512_castps_pd(a); };
    u[i] = _mm512_castpd_ps(_mm512_unpacklo_pd(pd(t[i]), pd(t[i + 2])));
    u[i + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(pd(t[i]), pd(t[i + 2])));
    u[i + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(pd(t[i + 1]), pd(t[i + 3])));
    u[i + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(pd(t[i + 1]), pd(t[i + 3])));
  }
  for (int m = 0; m < 4; ++m) {  // row 4q + m = lane q of u[m], u[4 + m], u[8 + m], u[12 + m]
    const __m512 even0 = _mm512_shuffle_f32x4(u[m], u[4 + m], 0x88), odd0 = _mm512_shuffle_f32x4(u[m], u[4 + m], 0xDD);
    const __m512 even1 = _mm512_shuffle_f32x4(u[8 + m], u[12 + m], 0x88),
                 odd1 = _mm512_shuffle_f32x4(u[8 + m], u[12 + m], 0xDD);
    r[m] = _mm512_shuffle_f32x4(even0, even1, 0x88);
    r[8 + m] = _mm512_shuffle_f32x4(even0, even1, 0xDD);
    r[4 + m] = _mm512_shuffle_f32x4(odd0, odd1, 0x88);
    r[12 + m] = _mm512_shuffle_f32x4(odd0, odd1, 0xDD);
  }
}
/// Native compress-store: writes only the active lanes, packed, at dst. Returns their count.
RS_INLINE int compress_store(vmask16 m, float* dst, vfloat16 v) {
  _mm512_mask_compressstoreu_ps(dst, m, v);
  return popcount(m);
}
RS_INLINE int compress_store(vmask16 m, int32_t* dst, vint16 v) {
  _mm512_mask_compressstoreu_epi32(dst, m, v);
  return popcount(m);
}
RS_INLINE int compress_store(vmask16 m, uint32_t* dst, vuint16 v) {
  _mm512_mask_compressstoreu_epi32(dst, m, v.v);
  return popcount(m);
}
RS_INLINE float lane(vfloat16 a, int i) { return a[i]; }
RS_INLINE int32_t lane(vint16 a, int i) { return a[i]; }
RS_INLINE uint32_t lane(vuint16 a, int i) { return a[i]; }
RS_INLINE bool lane(vmask16 a, int i) { return a[i]; }

}  // namespace rs
