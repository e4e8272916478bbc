// Bsdf<W>: the BSDF a material shader builds at W surface points. The kind (material type) and
// the smooth flag are uniform over the batch (one material per call); everything else is per
// lane. eval() returns f * |cos(wi)| (cosine included), pdf() is per solid angle, sample()
// returns wi, the weight f*|cos|/pdf, the pdf and a delta flag. World-space directions point
// away from the surface (wo = -ray.dir). Opaque kinds are two-sided.
#pragma once
#include "scene/material.h"
#include "shade/bsdf_lobes.h"

namespace rs {

template <int W>
struct BsdfSample {
  Vec3v<W> wi;       ///< world space, unit
  Vec3v<W> weight;   ///< f * |cos wi| / pdf
  vfloat<W> pdf;     ///< solid-angle pdf; for delta lanes the lobe probability (not for MIS)
  vmask<W> valid;    ///< false: path absorbed
  vmask<W> delta;    ///< sampled a delta lobe: store prev_pdf = 0 (no MIS)
};

template <int W>
struct Bsdf {
  MaterialType type = MaterialType::diffuse;  ///< uniform over the batch
  bool smooth = false;                        ///< uniform: delta coat/reflection/refraction
  bool complex_ior = false;                   ///< uniform: conductor Fresnel from eta, k
  float ior = 1.5f;                           ///< uniform: dielectric IOR (inside / outside)
  Frame<W> frame;        ///< shading frame; frame.n is the outward (front) shading normal
  Vec3v<W> ng;           ///< geometric normal, same side as frame.n
  Vec3v<W> albedo;       ///< diffuse / plastic base albedo, dielectric transmission tint
  Vec3v<W> f0;           ///< conductor F0 (Schlick) or plastic coat F0
  Vec3v<W> eta, k;       ///< conductor complex IOR (complex_ior)
  vfloat<W> alpha;       ///< GGX alpha

  /// True if every lobe is a delta (no light sampling possible).
  bool all_delta() const {
    return smooth && (type == MaterialType::conductor || type == MaterialType::dielectric);
  }
  bool opaque() const { return type != MaterialType::dielectric; }

  /// f * |cos wi| in the local frame. Opaque kinds mirror both directions to wo.z >= 0.
  RS_INLINE Vec3v<W> eval_local(Vec3v<W> wo, Vec3v<W> wi) const {
    using F = vfloat<W>;
    if (opaque()) flip_to_front(wo, wi);
    switch (type) {
      case MaterialType::diffuse: return lambert_eval(albedo, wo, wi);
      case MaterialType::conductor: {
        if (smooth) return Vec3v<W>(F(0.0f));
        Vec3v<W> wm = half_vector(wo, wi);
        return conductor_fresnel<W>(complex_ior, f0, eta, k, dot(wo, wm)) * ggx_reflect_dg(wo, wi, wm, alpha);
      }
      case MaterialType::plastic: {
        Vec3v<W> f = plastic_base_eval(albedo, f0, wo, wi);
        if (smooth) return f;
        Vec3v<W> wm = half_vector(wo, wi);
        return f + fresnel_schlick<W>(f0, dot(wo, wm)) * ggx_reflect_dg(wo, wi, wm, alpha);
      }
      case MaterialType::dielectric: {
        if (smooth) return Vec3v<W>(F(0.0f));
        Vec3v<W> f;
        F pdf;
        dielectric_rough_eval_pdf<W>(albedo, ior, alpha, wo, wi, f, pdf);
        return f;
      }
    }
    return Vec3v<W>(F(0.0f));
  }

  RS_INLINE vfloat<W> pdf_local(Vec3v<W> wo, Vec3v<W> wi) const {
    using F = vfloat<W>;
    if (opaque()) flip_to_front(wo, wi);
    switch (type) {
      case MaterialType::diffuse: return lambert_pdf(wo, wi);
      case MaterialType::conductor:
        if (smooth) return F(0.0f);
        return ggx_reflect_pdf(wo, wi, half_vector(wo, wi), alpha);
      case MaterialType::plastic: {
        F pc = plastic_coat_prob(albedo, f0, wo.z);
        F pd = (F(1.0f) - pc) * lambert_pdf(wo, wi);
        if (smooth) return pd;
        return fmadd(pc, ggx_reflect_pdf(wo, wi, half_vector(wo, wi), alpha), pd);
      }
      case MaterialType::dielectric: {
        if (smooth) return F(0.0f);
        Vec3v<W> f;
        F pdf;
        dielectric_rough_eval_pdf<W>(albedo, ior, alpha, wo, wi, f, pdf);
        return pdf;
      }
    }
    return F(0.0f);
  }

  /// Samples wi for wo (local frame); ul picks the lobe, (u1, u2) the direction.
  RS_INLINE LobeSample<W> sample_local(Vec3v<W> wo, vfloat<W> ul, vfloat<W> u1, vfloat<W> u2) const {
    using F = vfloat<W>;
    using M = vmask<W>;
    LobeSample<W> s;
    F flip = F(1.0f);
    if (opaque()) {
      flip = copysign_(F(1.0f), wo.z);
      wo.z = wo.z * flip;
    }
    switch (type) {
      case MaterialType::diffuse: s = lambert_sample(albedo, wo, u1, u2); break;
      case MaterialType::conductor:
        if (smooth) {
          s.wi = Vec3v<W>(-wo.x, -wo.y, wo.z);
          s.f = conductor_fresnel<W>(complex_ior, f0, eta, k, wo.z);
          s.pdf = F(1.0f);
          s.valid = wo.z > F(0.0f);
          s.delta = M(true);
        } else {
          Vec3v<W> wm = ggx_sample_visible<W>(wo, alpha, u1, u2);
          s.wi = reflect(wo, wm);
          s.f = conductor_fresnel<W>(complex_ior, f0, eta, k, dot(wo, wm)) * ggx_reflect_dg(wo, s.wi, wm, alpha);
          s.pdf = ggx_reflect_pdf(wo, s.wi, wm, alpha);
          s.valid = s.pdf > F(0.0f);
          s.delta = M(false);
        }
        break;
      case MaterialType::plastic: {
        F pc = plastic_coat_prob(albedo, f0, wo.z);
        auto coat = ul < pc;
        Vec3v<W> wm = ggx_sample_visible<W>(wo, alpha, u1, u2);
        Vec3v<W> wd = sample_cosine_hemisphere<W>(u1, u2);
        if (smooth) {
          Vec3v<W> wr(-wo.x, -wo.y, wo.z);
          s.wi = select(coat, wr, wd);
          Vec3v<W> fd = plastic_base_eval(albedo, f0, wo, s.wi);
          F pd = (F(1.0f) - pc) * lambert_pdf(wo, s.wi);
          s.f = select(coat, fresnel_schlick<W>(f0, wo.z), fd);
          s.pdf = select(coat, pc, pd);
          s.delta = coat;
        } else {
          s.wi = select(coat, reflect(wo, wm), wd);
          Vec3v<W> wh = half_vector(wo, s.wi);
          s.f = plastic_base_eval(albedo, f0, wo, s.wi) + fresnel_schlick<W>(f0, dot(wo, wh)) *
                                                             ggx_reflect_dg(wo, s.wi, wh, alpha);
          s.pdf = fmadd(pc, ggx_reflect_pdf(wo, s.wi, wh, alpha), (F(1.0f) - pc) * lambert_pdf(wo, s.wi));
          s.delta = M(false);
        }
        s.valid = (s.pdf > F(0.0f)) & (wo.z > F(0.0f)) & (s.wi.z > F(0.0f));
        break;
      }
      case MaterialType::dielectric:
        s = smooth ? dielectric_smooth_sample<W>(albedo, ior, wo, ul)
                   : dielectric_rough_sample<W>(albedo, ior, alpha, wo, ul, u1, u2);
        break;
    }
    s.wi.z = s.wi.z * flip;
    return s;
  }

  // ---- world space ----

  /// f * |cos wi| for world directions; zero where wi and wo disagree in geometric side for
  /// opaque kinds (no light leaks through shading normals).
  RS_INLINE Vec3v<W> eval(const Vec3v<W>& wo, const Vec3v<W>& wi) const {
    Vec3v<W> f = eval_local(frame.to_local(wo), frame.to_local(wi));
    return select(side_ok(wo, wi), f, Vec3v<W>(vfloat<W>(0.0f)));
  }
  RS_INLINE vfloat<W> pdf(const Vec3v<W>& wo, const Vec3v<W>& wi) const {
    return select(side_ok(wo, wi), pdf_local(frame.to_local(wo), frame.to_local(wi)), vfloat<W>(0.0f));
  }
  RS_INLINE BsdfSample<W> sample(const Vec3v<W>& wo, vfloat<W> ul, vfloat<W> u1, vfloat<W> u2) const {
    using F = vfloat<W>;
    LobeSample<W> ls = sample_local(frame.to_local(wo), ul, u1, u2);
    BsdfSample<W> s;
    s.wi = normalize(frame.to_world(ls.wi));
    s.valid = ls.valid & side_ok(wo, s.wi) & (ls.pdf > F(0.0f));
    F inv = select(s.valid, rcp(vmax(ls.pdf, F(1e-30f))), F(0.0f));
    s.weight = ls.f * inv;
    s.pdf = select(s.valid, ls.pdf, F(0.0f));
    s.delta = ls.delta;
    return s;
  }

 private:
  RS_INLINE static void flip_to_front(Vec3v<W>& wo, Vec3v<W>& wi) {
    vfloat<W> s = copysign_(vfloat<W>(1.0f), wo.z);
    wo.z = wo.z * s;
    wi.z = wi.z * s;
  }
  RS_INLINE vmask<W> side_ok(const Vec3v<W>& wo, const Vec3v<W>& wi) const {
    if (!opaque()) return vmask<W>(true);
    return (dot(wo, ng) * dot(wi, ng)) > vfloat<W>(0.0f);
  }
};

}  // namespace rs
