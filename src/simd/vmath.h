// Fast transcendental functions templated on the lane width W (1, 8, 16): sin/cos, exp/exp2,
// log/log2, pow. Polynomials after Cephes (sinf, cosf, exp2f, logf). Every width runs the same
// sequence of IEEE operations (fma, floor, bit casts), so scalar and SIMD results agree to the
// bit in practice and always within 1e-6 relative; the absolute error versus libm is ~1e-7.
#pragma once
#include <cstdint>
#include "simd/vtypes.h"

namespace rs {

constexpr float pi_f = 3.14159265358979323846f;
constexpr float inv_pi_f = 0.318309886183790671538f;

/// sin and cos of x (radians), for |x| < ~1e4 (Cody-Waite reduction by pi/2, three parts).
template <int W>
RS_INLINE void vsincos(vfloat<W> x, vfloat<W>& s, vfloat<W>& c) {
  using F = vfloat<W>;
  using I = vint<W>;
  F j = vfloor(fmadd(x, F(0.636619772367581343f), F(0.5f)));
  I q = to_int(j) & I(3);
  F y = fnmadd(j, F(1.5703125f), x);
  y = fnmadd(j, F(4.837512969970703125e-4f), y);
  y = fnmadd(j, F(7.54978995489188216e-8f), y);
  F z = y * y;
  F ps = fmadd(fmadd(F(-1.9515295891e-4f), z, F(8.3321608736e-3f)), z, F(-1.6666654611e-1f));
  F sy = fmadd(y * z, ps, y);
  F pc = fmadd(fmadd(F(2.443315711809948e-5f), z, F(-1.388731625493765e-3f)), z, F(4.166664568298827e-2f));
  F cy = fmadd(z * z, pc, fnmadd(F(0.5f), z, F(1.0f)));
  // Quadrant q: sin = (s, c, -s, -c)[q], cos = (c, -s, -c, s)[q].
  auto odd = (q & I(1)) == I(1);
  F sv = select(odd, cy, sy);
  F cv = select(odd, sy, cy);
  s = select((q & I(2)) == I(2), -sv, sv);
  c = select(((q + I(1)) & I(2)) == I(2), -cv, cv);
}

template <int W> RS_INLINE vfloat<W> vsin(vfloat<W> x) { vfloat<W> s, c; vsincos<W>(x, s, c); return s; }
template <int W> RS_INLINE vfloat<W> vcos(vfloat<W> x) { vfloat<W> s, c; vsincos<W>(x, s, c); return c; }

/// 2^x, clamped to the normal range (x in [-126, 127]).
template <int W>
RS_INLINE vfloat<W> vexp2(vfloat<W> x) {
  using F = vfloat<W>;
  using I = vint<W>;
  x = vmin(vmax(x, F(-126.0f)), F(127.0f));
  F j = vfloor(x + F(0.5f));
  F f = x - j;  // in [-0.5, 0.5]
  F p = fmadd(F(1.535336188319500e-4f), f, F(1.339887440266574e-3f));
  p = fmadd(p, f, F(9.618437357674640e-3f));
  p = fmadd(p, f, F(5.550332471162809e-2f));
  p = fmadd(p, f, F(2.402264791363012e-1f));
  p = fmadd(p, f, F(6.931472028550421e-1f));
  F r = fmadd(p, f, F(1.0f));
  F scale = as_float((to_int(j) + I(127)) << 23);
  return r * scale;
}

/// e^x.
template <int W> RS_INLINE vfloat<W> vexp(vfloat<W> x) { return vexp2<W>(x * vfloat<W>(1.44269504088896341f)); }

/// Natural logarithm for x > 0 (x <= 0 and denormals are treated as FLT_MIN).
template <int W>
RS_INLINE vfloat<W> vlog(vfloat<W> x) {
  using F = vfloat<W>;
  using I = vint<W>;
  x = vmax(x, F(1.17549435e-38f));
  I bits = as_int(x);
  I e = ((bits >> 23) & I(0xff)) - I(127);
  F m = as_float((bits & I(0x7fffff)) | I(0x3f800000));  // [1, 2)
  auto big = m > F(1.41421356f);
  m = select(big, m * F(0.5f), m);
  F ef = to_float(select(big, e + I(1), e));
  F t = m - F(1.0f);
  F z = t * t;
  F p = fmadd(F(7.0376836292e-2f), t, F(-1.1514610310e-1f));
  p = fmadd(p, t, F(1.1676998740e-1f));
  p = fmadd(p, t, F(-1.2420140846e-1f));
  p = fmadd(p, t, F(1.4249322787e-1f));
  p = fmadd(p, t, F(-1.6668057665e-1f));
  p = fmadd(p, t, F(2.0000714765e-1f));
  p = fmadd(p, t, F(-2.4999993993e-1f));
  p = fmadd(p, t, F(3.3333331174e-1f));
  F y = fmadd(t * z, p, fnmadd(F(0.5f), z, t));
  return fmadd(ef, F(0.693147180559945f), y);
}

template <int W> RS_INLINE vfloat<W> vlog2(vfloat<W> x) { return vlog<W>(x) * vfloat<W>(1.44269504088896341f); }

/// x^y for x >= 0 (0 for x <= 0).
template <int W>
RS_INLINE vfloat<W> vpow(vfloat<W> x, vfloat<W> y) {
  using F = vfloat<W>;
  return select(x > F(0.0f), vexp2<W>(y * vlog2<W>(x)), F(0.0f));
}

/// Clamp to [lo, hi].
template <int W> RS_INLINE vfloat<W> vclamp(vfloat<W> x, vfloat<W> lo, vfloat<W> hi) { return vmin(vmax(x, lo), hi); }
/// a + t (b - a).
template <int W> RS_INLINE vfloat<W> vlerp(vfloat<W> t, vfloat<W> a, vfloat<W> b) { return fmadd(t, b - a, a); }
/// Hermite smoothstep of x between e0 and e1.
template <int W>
RS_INLINE vfloat<W> vsmoothstep(vfloat<W> e0, vfloat<W> e1, vfloat<W> x) {
  using F = vfloat<W>;
  F t = vclamp<W>((x - e0) / (e1 - e0), F(0.0f), F(1.0f));
  return t * t * fnmadd(F(2.0f), t, F(3.0f));
}
/// x - floor(x), in [0, 1).
template <int W> RS_INLINE vfloat<W> vfract(vfloat<W> x) { return x - vfloor(x); }

}  // namespace rs
