// Bsdf<W>: the BSDF a material shader builds at W surface points. The material type and the
// smooth / complex-IOR flags are uniform over the batch (one shader kind per call, see
// ShaderKind); everything else is per lane. eval() returns f * |cos(wi)| (cosine included),
// pdf() is per solid angle, sample() returns wi, the weight f*|cos|/pdf, the pdf and a delta flag. World-space directions point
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
  vfloat<W> ior = vfloat<W>(1.5f);            ///< dielectric IOR (inside / outside)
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

  /// f * |cos wi| and the pdf of sampling wi, in the local frame, sharing the microfacet
  /// terms. Opaque kinds mirror both directions to wo.z >= 0.
  RS_INLINE void eval_pdf_local(Vec3v<W> wo, Vec3v<W> wi, Vec3v<W>& f, vfloat<W>& pdf) const {
    using F = vfloat<W>;
    if (opaque()) flip_to_front(wo, wi);
    F dg, pg;
    switch (type) {
      case MaterialType::diffuse:
        f = lambert_eval(albedo, wo, wi);
        pdf = lambert_pdf(wo, wi);
        return;
      case MaterialType::conductor: {
        if (smooth) break;
        Vec3v<W> wm = half_vector(wo, wi);
        ggx_reflect(wo, wi, wm, alpha, dg, pg);
        f = conductor_fresnel<W>(complex_ior, f0, eta, k, dot(wo, wm)) * dg;
        pdf = pg;
        return;
      }
      case MaterialType::plastic: {
        f = plastic_base_eval(albedo, f0, wo, wi);
        F pc = plastic_coat_prob(albedo, f0, wo.z);
        pdf = (F(1.0f) - pc) * lambert_pdf(wo, wi);
        if (smooth) return;
        Vec3v<W> wm = half_vector(wo, wi);
        ggx_reflect(wo, wi, wm, alpha, dg, pg);
        f = f + fresnel_schlick<W>(f0, dot(wo, wm)) * dg;
        pdf = fmadd(pc, pg, pdf);
        return;
      }
      case MaterialType::dielectric:
        if (smooth) break;
        dielectric_rough_eval_pdf<W>(albedo, ior, alpha, wo, wi, f, pdf);
        return;
    }
    f = Vec3v<W>(F(0.0f));  // delta lobes only
    pdf = F(0.0f);
  }
  RS_INLINE Vec3v<W> eval_local(const Vec3v<W>& wo, const Vec3v<W>& wi) const {
    Vec3v<W> f;
    vfloat<W> p;
    eval_pdf_local(wo, wi, f, p);
    return f;
  }
  RS_INLINE vfloat<W> pdf_local(const Vec3v<W>& wo, const Vec3v<W>& wi) const {
    Vec3v<W> f;
    vfloat<W> p;
    eval_pdf_local(wo, wi, f, p);
    return p;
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
          F dg;
          ggx_reflect(wo, s.wi, wm, alpha, dg, s.pdf);
          s.f = conductor_fresnel<W>(complex_ior, f0, eta, k, dot(wo, wm)) * dg;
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
          F dg, pg;
          ggx_reflect(wo, s.wi, wh, alpha, dg, pg);
          s.f = plastic_base_eval(albedo, f0, wo, s.wi) + fresnel_schlick<W>(f0, dot(wo, wh)) * dg;
          s.pdf = fmadd(pc, pg, (F(1.0f) - pc) * lambert_pdf(wo, s.wi));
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
  /// eval() and pdf() together (what next-event estimation needs), sharing the work.
  RS_INLINE void eval_pdf(const Vec3v<W>& wo, const Vec3v<W>& wi, Vec3v<W>& f, vfloat<W>& pdf) const {
    eval_pdf_local(frame.to_local(wo), frame.to_local(wi), f, pdf);
    vmask<W> ok = side_ok(wo, wi);
    f = select(ok, f, Vec3v<W>(vfloat<W>(0.0f)));
    pdf = select(ok, pdf, vfloat<W>(0.0f));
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
