// GGX (Trowbridge-Reitz) microfacet distribution, Smith shadowing, visible-normal sampling
// (Dupuy & Benyoub 2023 spherical caps) and Fresnel terms, in the local shading frame (z = n).
// Follows pbrt-v4's TrowbridgeReitzDistribution / FrDielectric and pbrt-v3's FrConductor.
#pragma once
#include "shade/vec3v.h"

namespace rs {

/// GGX normal distribution D(wm) for isotropic alpha.
template <int W>
RS_INLINE vfloat<W> ggx_d(const Vec3v<W>& wm, vfloat<W> alpha) {
  using F = vfloat<W>;
  F a2 = alpha * alpha;
  F c2 = wm.z * wm.z;
  F d = fmadd(c2, a2 - F(1.0f), F(1.0f));
  return select(wm.z > F(0.0f), a2 / (F(pi_f) * d * d), F(0.0f));
}

/// Smith Lambda(w) = (sqrt(1 + alpha^2 tan^2) - 1) / 2.
template <int W>
RS_INLINE vfloat<W> ggx_lambda(const Vec3v<W>& w, vfloat<W> alpha) {
  using F = vfloat<W>;
  F c2 = vmax(w.z * w.z, F(1e-12f));
  F t2 = vmax(F(1.0f) - c2, F(0.0f)) / c2;
  return (vsqrt(fmadd(alpha * alpha, t2, F(1.0f))) - F(1.0f)) * F(0.5f);
}
template <int W> RS_INLINE vfloat<W> ggx_g1(const Vec3v<W>& w, vfloat<W> alpha) {
  return rcp(vfloat<W>(1.0f) + ggx_lambda(w, alpha));
}
/// Height-correlated masking-shadowing G2.
template <int W> RS_INLINE vfloat<W> ggx_g(const Vec3v<W>& wo, const Vec3v<W>& wi, vfloat<W> alpha) {
  return rcp(vfloat<W>(1.0f) + ggx_lambda(wo, alpha) + ggx_lambda(wi, alpha));
}
/// Density of visible normals D_w(wm) = G1(w) / |cos w| * D(wm) * max(0, w . wm).
template <int W> RS_INLINE vfloat<W> ggx_visible_pdf(const Vec3v<W>& w, const Vec3v<W>& wm, vfloat<W> alpha) {
  using F = vfloat<W>;
  F c = vmax(vabs(w.z), F(1e-8f));
  return ggx_g1(w, alpha) / c * ggx_d(wm, alpha) * vabs(dot(w, wm));
}

/// Samples a visible normal for direction w (either hemisphere; the normal is in z >= 0).
template <int W>
RS_INLINE Vec3v<W> ggx_sample_visible(const Vec3v<W>& w, vfloat<W> alpha, vfloat<W> u1, vfloat<W> u2) {
  using F = vfloat<W>;
  // stretch to the hemisphere configuration
  Vec3v<W> wh = normalize(Vec3v<W>(alpha * w.x, alpha * w.y, w.z));
  wh = select(wh.z < F(0.0f), -wh, wh);
  // sample a spherical cap of height wh.z (Dupuy & Benyoub 2023)
  F s, c;
  vsincos<W>(F(2.0f * pi_f) * u1, s, c);
  F z = fmsub(F(1.0f) - u2, F(1.0f) + wh.z, wh.z);
  F st = vsqrt(vclamp<W>(fnmadd(z, z, F(1.0f)), F(0.0f), F(1.0f)));
  Vec3v<W> h(fmadd(st, c, wh.x), fmadd(st, s, wh.y), z + wh.z);
  // unstretch
  return normalize(Vec3v<W>(alpha * h.x, alpha * h.y, vmax(h.z, F(1e-6f))));
}

/// Mirror of w about n: 2 (w . n) n - w.
template <int W> RS_INLINE Vec3v<W> reflect(const Vec3v<W>& w, const Vec3v<W>& n) {
  return n * (vfloat<W>(2.0f) * dot(w, n)) - w;
}

/// Refraction of w through a surface with normal n (w on either side), relative IOR eta
/// (inside / outside of n). Returns the valid mask (false: total internal reflection);
/// etap receives the eta actually used (1/eta when w is below n).
template <int W>
RS_INLINE vmask<W> refract(const Vec3v<W>& w, Vec3v<W> n, vfloat<W> eta, Vec3v<W>& wt, vfloat<W>& etap) {
  using F = vfloat<W>;
  F ci = dot(n, w);
  auto inside = ci < F(0.0f);
  eta = select(inside, rcp(eta), eta);
  ci = vabs(ci);
  n = select(inside, -n, n);
  F s2i = vmax(F(0.0f), fnmadd(ci, ci, F(1.0f)));
  F s2t = s2i / (eta * eta);
  auto ok = s2t < F(1.0f);
  F ct = vsqrt(vmax(F(1.0f) - s2t, F(0.0f)));
  F ie = rcp(eta);
  wt = -w * ie + n * fmsub(ci, ie, ct);
  etap = eta;
  return ok;
}

/// Unpolarised Fresnel reflectance of a dielectric; cos_i may be negative (light from inside).
template <int W>
RS_INLINE vfloat<W> fresnel_dielectric(vfloat<W> cos_i, vfloat<W> eta) {
  using F = vfloat<W>;
  cos_i = vclamp<W>(cos_i, F(-1.0f), F(1.0f));
  auto inside = cos_i < F(0.0f);
  eta = select(inside, rcp(eta), eta);
  cos_i = vabs(cos_i);
  F s2t = vmax(F(0.0f), fnmadd(cos_i, cos_i, F(1.0f))) / (eta * eta);
  F ct = vsqrt(vmax(F(1.0f) - s2t, F(0.0f)));
  F rpa = (eta * cos_i - ct) / (eta * cos_i + ct);
  F rpe = (cos_i - eta * ct) / (cos_i + eta * ct);
  F r = (rpa * rpa + rpe * rpe) * F(0.5f);
  return select(s2t >= F(1.0f), F(1.0f), r);
}

/// Fresnel reflectance of a conductor with complex IOR eta + i k (one channel, from vacuum).
template <int W>
RS_INLINE vfloat<W> fresnel_conductor(vfloat<W> cos_i, vfloat<W> eta, vfloat<W> k) {
  using F = vfloat<W>;
  cos_i = vclamp<W>(cos_i, F(0.0f), F(1.0f));
  F c2 = cos_i * cos_i, s2 = F(1.0f) - c2;
  F e2 = eta * eta, k2 = k * k;
  F t0 = e2 - k2 - s2;
  F a2b2 = vsqrt(fmadd(t0, t0, F(4.0f) * e2 * k2));
  F t1 = a2b2 + c2;
  F a = vsqrt(vmax(F(0.5f) * (a2b2 + t0), F(0.0f)));
  F t2 = F(2.0f) * cos_i * a;
  F rs = (t1 - t2) / (t1 + t2);
  F t3 = fmadd(c2, a2b2, s2 * s2);
  F t4 = t2 * s2;
  F rp = rs * (t3 - t4) / (t3 + t4);
  return (rp + rs) * F(0.5f);
}

/// Schlick's approximation F0 + (1 - F0)(1 - cos)^5.
template <int W>
RS_INLINE Vec3v<W> fresnel_schlick(const Vec3v<W>& f0, vfloat<W> cos_i) {
  using F = vfloat<W>;
  F m = vclamp<W>(F(1.0f) - cos_i, F(0.0f), F(1.0f));
  F m2 = m * m;
  F m5 = m2 * m2 * m;
  return {fmadd(F(1.0f) - f0.x, m5, f0.x), fmadd(F(1.0f) - f0.y, m5, f0.y), fmadd(F(1.0f) - f0.z, m5, f0.z)};
}

}  // namespace rs
