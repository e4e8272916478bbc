// BSDF lobes in the local shading frame (z = shading normal), templated on the lane width.
// Convention for every lobe: eval returns f * |cos(wi)| (the cosine IS included), pdf is
// per solid angle of wi, and sample returns wi with the same f*|cos| and pdf. Delta lobes have
// eval = pdf = 0; their samples carry pdf = the probability of picking that lobe and f*|cos|
// such that f/pdf is the sample weight. Radiance transport (1/eta^2 on refraction).
#pragma once
#include "shade/microfacet.h"

namespace rs {

template <int W>
struct LobeSample {
  Vec3v<W> wi;      ///< local frame
  Vec3v<W> f;       ///< f * |cos wi|
  vfloat<W> pdf;    ///< solid-angle pdf, or lobe probability for delta lanes
  vmask<W> valid;   ///< false: no sample (absorbed / below the surface)
  vmask<W> delta;   ///< true: sampled a delta lobe (no MIS, no eval)
};

// ---- Lambertian ----

template <int W>
RS_INLINE Vec3v<W> lambert_eval(const Vec3v<W>& albedo, const Vec3v<W>& wo, const Vec3v<W>& wi) {
  using F = vfloat<W>;
  auto ok = (wo.z > F(0.0f)) & (wi.z > F(0.0f));
  return albedo * select(ok, wi.z * F(inv_pi_f), F(0.0f));
}
template <int W> RS_INLINE vfloat<W> lambert_pdf(const Vec3v<W>& wo, const Vec3v<W>& wi) {
  using F = vfloat<W>;
  return select((wo.z > F(0.0f)) & (wi.z > F(0.0f)), wi.z * F(inv_pi_f), F(0.0f));
}
/// Cosine-weighted direction in the upper hemisphere (pdf = z / pi). u1 sets the azimuth as in
/// ggx_sample_visible, so a lobe choice between the two shares one sincos.
template <int W> RS_INLINE Vec3v<W> sample_cosine_hemisphere(vfloat<W> u1, vfloat<W> u2) {
  using F = vfloat<W>;
  F r = vsqrt(u2), s, c;
  vsincos<W>(F(2.0f * pi_f) * u1, s, c);
  return {r * c, r * s, vsqrt(vmax(F(1.0f) - u2, F(0.0f)))};
}
template <int W>
RS_INLINE LobeSample<W> lambert_sample(const Vec3v<W>& albedo, const Vec3v<W>& wo, vfloat<W> u1, vfloat<W> u2) {
  LobeSample<W> s;
  s.wi = sample_cosine_hemisphere<W>(u1, u2);
  s.f = lambert_eval(albedo, wo, s.wi);
  s.pdf = lambert_pdf(wo, s.wi);
  s.valid = s.pdf > vfloat<W>(0.0f);
  s.delta = vmask<W>(false);
  return s;
}

// ---- GGX microfacet reflection (conductor, plastic coat) with Fresnel values supplied ----

/// GGX reflection lobe without Fresnel, evaluated once for both uses: dg = D G / (4 cos_o)
/// (f*cos of the lobe is dg times F(wo . wm)) and pdf = G1(wo) D / (4 cos_o), the
/// visible-normal density of wm times the reflection Jacobian 1 / (4 wo . wm).
template <int W>
RS_INLINE void ggx_reflect(const Vec3v<W>& wo, const Vec3v<W>& wi, const Vec3v<W>& wm, vfloat<W> alpha,
                           vfloat<W>& dg, vfloat<W>& pdf) {
  using F = vfloat<W>;
  auto ok = (wo.z > F(0.0f)) & (wi.z > F(0.0f));
  F dq = ggx_d(wm, alpha) * rcp(F(4.0f) * vmax(wo.z, F(1e-8f)));
  F lo = ggx_lambda(wo, alpha), li = ggx_lambda(wi, alpha);
  dg = select(ok, dq / (F(1.0f) + lo + li), F(0.0f));
  pdf = select(ok, dq / (F(1.0f) + lo), F(0.0f));
}
template <int W> RS_INLINE Vec3v<W> half_vector(const Vec3v<W>& wo, const Vec3v<W>& wi) {
  Vec3v<W> h = wo + wi;
  vfloat<W> l2 = dot(h, h);
  return select(l2 > vfloat<W>(1e-20f), h * rcp(vsqrt(l2)), Vec3v<W>(vfloat<W>(0.0f), vfloat<W>(0.0f), vfloat<W>(1.0f)));
}

// ---- conductor Fresnel: complex IOR per channel or Schlick with F0 ----

template <int W>
RS_INLINE Vec3v<W> conductor_fresnel(bool complex_ior, const Vec3v<W>& f0, const Vec3v<W>& eta, const Vec3v<W>& k,
                                     vfloat<W> cos_i) {
  if (complex_ior)
    return {fresnel_conductor<W>(cos_i, eta.x, k.x), fresnel_conductor<W>(cos_i, eta.y, k.y),
            fresnel_conductor<W>(cos_i, eta.z, k.z)};
  return fresnel_schlick<W>(f0, cos_i);
}

// ---- dielectric (smooth and rough), pbrt-v4 DielectricBxDF; tint multiplies transmission ----

template <int W>
RS_INLINE LobeSample<W> dielectric_smooth_sample(const Vec3v<W>& tint, vfloat<W> ior, const Vec3v<W>& wo,
                                                 vfloat<W> ul) {
  using F = vfloat<W>;
  F r = fresnel_dielectric<W>(wo.z, ior);
  F t = F(1.0f) - r;
  auto refl = ul < r;
  Vec3v<W> wt;
  F etap;
  refract<W>(wo, Vec3v<W>(F(0.0f), F(0.0f), F(1.0f)), ior, wt, etap);
  LobeSample<W> s;
  s.wi = select(refl, Vec3v<W>(-wo.x, -wo.y, wo.z), wt);
  s.pdf = select(refl, r, t);
  s.f = select(refl, Vec3v<W>(r), tint * (t / (etap * etap)));
  s.valid = (s.pdf > F(0.0f)) & (wo.z != F(0.0f));
  s.delta = vmask<W>(true);
  return s;
}

/// Rough dielectric f*|cos wi| and pdf for a given pair (reflection or transmission).
template <int W>
RS_INLINE void dielectric_rough_eval_pdf(const Vec3v<W>& tint, vfloat<W> ior, vfloat<W> alpha, const Vec3v<W>& wo,
                                         const Vec3v<W>& wi, Vec3v<W>& f, vfloat<W>& pdf) {
  using F = vfloat<W>;
  F co = wo.z, ci = wi.z;
  auto reflect_ = (co * ci) > F(0.0f);
  F etap = select(reflect_, F(1.0f), select(co > F(0.0f), ior, F(1.0f) / ior));
  Vec3v<W> wm = wi * etap + wo;
  F l2 = dot(wm, wm);
  auto ok = (ci != F(0.0f)) & (co != F(0.0f)) & (l2 > F(1e-20f));
  wm = wm * rcp(vsqrt(vmax(l2, F(1e-20f))));
  wm = select(wm.z < F(0.0f), -wm, wm);
  F dwi = dot(wm, wi), dwo = dot(wm, wo);
  ok = ok & ((dwi * ci) >= F(0.0f)) & ((dwo * co) >= F(0.0f));  // back-facing microfacets
  F fr = fresnel_dielectric<W>(dwo, ior);
  F ft = F(1.0f) - fr;
  F d = ggx_d(wm, alpha), g = ggx_g(wo, wi, alpha);
  F vis = ggx_visible_pdf(wo, wm, alpha);
  // reflection
  F f_r = d * g * fr / (F(4.0f) * vabs(co));
  F pdf_r = vis / (F(4.0f) * vmax(vabs(dwo), F(1e-8f))) * fr;
  // transmission
  F den = fmadd(dwo, rcp(etap), dwi);
  den = vmax(den * den, F(1e-20f));
  F f_t = d * ft * g * vabs(dwi * dwo / (co * den)) / (etap * etap);
  F pdf_t = vis * vabs(dwi) / den * ft;
  f = select(reflect_, Vec3v<W>(f_r), tint * f_t);
  f = select(ok, f, Vec3v<W>(F(0.0f)));
  pdf = select(ok, select(reflect_, pdf_r, pdf_t), F(0.0f));
}

template <int W>
RS_INLINE LobeSample<W> dielectric_rough_sample(const Vec3v<W>& tint, vfloat<W> ior, vfloat<W> alpha,
                                                const Vec3v<W>& wo, vfloat<W> ul, vfloat<W> u1, vfloat<W> u2) {
  using F = vfloat<W>;
  Vec3v<W> wm = ggx_sample_visible<W>(wo, alpha, u1, u2);
  F fr = fresnel_dielectric<W>(dot(wo, wm), ior);
  auto refl = ul < fr;
  Vec3v<W> wt;
  F etap;
  auto ok_t = refract<W>(wo, wm, ior, wt, etap);
  LobeSample<W> s;
  s.wi = select(refl, reflect(wo, wm), wt);
  // sampled side must match the chosen event
  auto same = (s.wi.z * wo.z) > F(0.0f);
  vmask<W> side_ok = select(refl, vmask<W>(same), vmask<W>(ok_t & !same));
  dielectric_rough_eval_pdf<W>(tint, ior, alpha, wo, s.wi, s.f, s.pdf);
  s.valid = side_ok & (s.pdf > F(0.0f));
  s.delta = vmask<W>(false);
  return s;
}

// ---- plastic: Ashikhmin-Shirley diffuse base under a GGX coat with Schlick F0 = specular ----

/// Probability of sampling the coat: its Fresnel share, clamped to [0.1, 0.9].
template <int W>
RS_INLINE vfloat<W> plastic_coat_prob(const Vec3v<W>& albedo, const Vec3v<W>& f0, vfloat<W> co) {
  using F = vfloat<W>;
  F fs = luminance(fresnel_schlick<W>(f0, co));
  F fd = luminance(albedo) * (F(1.0f) - fs);
  return vclamp<W>(fs / vmax(fs + fd, F(1e-6f)), F(0.1f), F(0.9f));
}
/// Diffuse base f*cos: 28/(23 pi) albedo (1 - F0) (1 - (1 - ci/2)^5) (1 - (1 - co/2)^5) ci,
/// which keeps base + coat <= 1 and is reciprocal (Ashikhmin & Shirley 2000).
template <int W>
RS_INLINE Vec3v<W> plastic_base_eval(const Vec3v<W>& albedo, const Vec3v<W>& f0, const Vec3v<W>& wo,
                                     const Vec3v<W>& wi) {
  using F = vfloat<W>;
  auto p5 = [](F x) { F x2 = x * x; return x2 * x2 * x; };
  F ci = vmax(wi.z, F(0.0f)), co = vmax(wo.z, F(0.0f));
  F s = F(28.0f / (23.0f * pi_f)) * (F(1.0f) - p5(fnmadd(F(0.5f), ci, F(1.0f)))) *
        (F(1.0f) - p5(fnmadd(F(0.5f), co, F(1.0f)))) * ci;
  s = select((wo.z > F(0.0f)) & (wi.z > F(0.0f)), s, F(0.0f));
  return albedo * (Vec3v<W>(F(1.0f)) - f0) * s;
}

}  // namespace rs
