// The batch shading kernel, written once for W lanes (see shade.h for what it computes).
// Included only by the instantiation TUs (shade_kernels_scalar.cpp, shade_kernels_isa.cpp),
// which define RS_ISA; everything lands in namespace rs::RS_ISA. Argument checks happen in the
// baseline dispatcher (shade.cpp): no std::string or other non-inline library code may be
// instantiated here, or the linker could keep this ISA's copy for baseline callers.
#pragma once
#include <algorithm>
#include "core/rng.h"
#include "shade/env_sample.h"
#include "shade/light_sample.h"
#include "shade/mis.h"
#include "shade/shade.h"
#include "shade/shader.h"

#ifndef RS_ISA
#error "shade_kernel_impl.h needs RS_ISA (scalar, avx2 or avx512)"
#endif

namespace rs::RS_ISA {

/// Uniform float in [0, 1) per lane from the top 24 bits.
template <int W> RS_INLINE vfloat<W> unit_float(vuint<W> bits) { return to_float(bits >> 8) * vfloat<W>(0x1p-24f); }

/// Origin offset off the surface toward the side of d (relative + absolute epsilon).
template <int W>
RS_INLINE Vec3v<W> offset_origin(const Vec3v<W>& p, const Vec3v<W>& ng, const Vec3v<W>& d) {
  using F = vfloat<W>;
  F mag = vmax(vabs(p.x), vmax(vabs(p.y), vabs(p.z)));
  F eps = fmadd(mag, F(1e-5f), F(1e-4f));
  return p + ng * copysign_(eps, dot(d, ng));
}

template <int W>
RS_INLINE void scatter3(vmask<W> m, float* const* base, vint<W> idx, const Vec3v<W>& v) {
  scatter(m, base[0], idx, v.x);
  scatter(m, base[1], idx, v.y);
  scatter(m, base[2], idx, v.z);
}

/// One next-event-estimation candidate: shadow ray (org, wi, tfar), radiance and its
/// solid-angle pdf (selection included); valid lanes can contribute if unoccluded.
template <int W>
struct NeeSample {
  Vec3v<W> org, wi, le;
  vfloat<W> pdf, tfar;
  vmask<W> valid;
};

/// A point on an area light (shadow ray stops just short of it).
template <int W>
RS_INLINE NeeSample<W> nee_area(const ShadingContext& ctx, const SurfacePoint<W>& sp, vfloat<W> u_sel, vfloat<W> u1,
                                vfloat<W> u2) {
  using F = vfloat<W>;
  const F zero(0.0f);
  LightSample<W> ls = sample_light<W>(ctx.lights, ctx.geom, u_sel, u1, u2);
  NeeSample<W> s;
  s.org = offset_origin<W>(sp.p, sp.ng, ls.p - sp.p);
  Vec3v<W> d = ls.p - s.org;
  F dist2 = dot(d, d);
  F dist = vsqrt(dist2);
  s.wi = d * rcp(vmax(dist, F(1e-30f)));
  F cos_l = -dot(s.wi, ls.n);
  s.valid = select(ls.two_sided, cos_l != zero, cos_l > zero) & (dist2 > F(1e-20f));
  s.pdf = ls.pdf_area * dist2 / vmax(vabs(cos_l), F(1e-8f));
  s.le = ls.emission;
  s.tfar = dist * F(1.0f - 1e-3f);
  return s;
}

/// A direction toward the environment (sample_env_nee; shadow ray to infinity).
template <int W>
RS_INLINE NeeSample<W> nee_env(const EnvLightView& env, const SurfacePoint<W>& sp, vfloat<W> u1, vfloat<W> u2) {
  using F = vfloat<W>;
  EnvSample<W> es = sample_env_nee<W>(env, sp.outward(), u1, u2);
  NeeSample<W> s;
  s.org = offset_origin<W>(sp.p, sp.ng, es.dir);
  s.wi = es.dir;
  s.le = es.radiance;
  s.pdf = es.pdf * F(env.select_prob);
  s.tfar = F(inf);
  s.valid = s.pdf > F(0.0f);
  return s;
}

/// Shades the `active` lanes (ray ids rid): m gives the shader kind, p each lane's material
/// parameters. Inactive lanes hold valid ids.
template <int W>
RS_INLINE void shade_lanes(const ShadingContext& ctx, const ShadeConfig& cfg, const MaterialDesc& m,
                           const MaterialParams<W>& p, vint<W> rid, vmask<W> active, const RayHitSoA& rays,
                           const PathStateSoA& paths, ShadeOutputs& out) {
  using F = vfloat<W>;
  using I = vint<W>;
  using U = vuint<W>;
  using M = vmask<W>;
  using V = Vec3v<W>;
  const F zero(0.0f);

  // gather the ray, its hit and its path
  V dir = gather_soa<W>(rays.dir, rid);
  F t = gather(rays.t, rid);
  I prim = as_int(gather(rays.prim, rid));
  I path = as_int(gather(rays.path, rid));
  SurfacePoint<W> sp = surface_point<W>(ctx.geom, prim, gather(rays.u, rid), gather(rays.v, rid), dir, m.texture >= 0);
  V tp = gather_soa<W>(paths.throughput, path);
  U pixel = gather(paths.pixel, path), sample = gather(paths.sample, path), bounce = gather(paths.bounce, path);
  const U key = rng_path_key<U>(cfg.seed, pixel, sample);
  auto rnd = [&](uint32_t dim) { return unit_float<W>(rng_bits_at<U>(key, bounce, dim)); };

  // the shader builds the BSDF
  Bsdf<W> bsdf = make_bsdf<W>(ctx, m, p, sp);

  // emission of a hit light, MIS-weighted against light sampling from the previous vertex
  if (m.light_pdf_area > 0.0f) {
    V le = emitted<W>(m, p, sp);
    F prev_pdf = gather(paths.prev_pdf, path);
    F dist2 = t * t * dot(dir, dir);
    F cos_l = vmax(vabs(dot(sp.ngw, sp.wo)), F(1e-8f));
    F pdf_light = p.light_pdf_area * dist2 / cos_l;
    F w = bsdf_sampled_weight<W>(prev_pdf, pdf_light);
    V l = gather_soa<W>(paths.radiance, path) + tp * le * w;
    scatter3<W>(active, paths.radiance, path, l);
  }
  M alive = active & (as_int(bounce) < I(int32_t(cfg.max_depth)));

  // next-event estimation: one light sample (the environment with probability
  // ctx.env.select_prob, else an area light), shadow ray appended if it can contribute
  const float p_env = ctx.env.select_prob;
  if ((ctx.lights.count > 0 || p_env > 0.0f) && !bsdf.all_delta() && any(alive)) {
    const F u_sel = rnd(shade_dim::light_select), u1 = rnd(shade_dim::light_u), u2 = rnd(shade_dim::light_v);
    const M to_env = u_sel < F(p_env);
    NeeSample<W> ns = {};
    if (ctx.lights.count > 0 && any(andnot(to_env, alive))) {
      // reuse the selection number for the area lights (unchanged when p_env = 0); lanes that
      // picked the environment get a negative one, which must still index the light table
      const F u_area = vclamp<W>((u_sel - F(p_env)) / F(1.0f - p_env), F(0.0f), F(0x1.fffffep-1f));
      ns = nee_area<W>(ctx, sp, u_area, u1, u2);
    }
    if (p_env > 0.0f && any(to_env & alive)) {
      const NeeSample<W> e = nee_env<W>(ctx.env, sp, u1, u2);
      ns.org = select(to_env, e.org, ns.org);
      ns.wi = select(to_env, e.wi, ns.wi);
      ns.le = select(to_env, e.le, ns.le);
      ns.pdf = select(to_env, e.pdf, ns.pdf);
      ns.tfar = select(to_env, e.tfar, ns.tfar);
      ns.valid = select(to_env, e.valid, ns.valid);
    }
    V f;
    F pdf_b;
    bsdf.eval_pdf(sp.wo, ns.wi, f, pdf_b);
    F w = power_heuristic<W>(ns.pdf, pdf_b) * rcp(vmax(ns.pdf, F(1e-30f)));
    V c = tp * f * ns.le * w;
    M ok = alive & ns.valid & (max_component(c) > zero) & is_finite_(c.x + c.y + c.z);
    if (any(ok)) {
      ShadowStreamOut& sh = out.shadow;
      const size_t k = sh.count;
      compress_store(ok, sh.org[0] + k, ns.org.x);
      compress_store(ok, sh.org[1] + k, ns.org.y);
      compress_store(ok, sh.org[2] + k, ns.org.z);
      compress_store(ok, sh.dir[0] + k, ns.wi.x);
      compress_store(ok, sh.dir[1] + k, ns.wi.y);
      compress_store(ok, sh.dir[2] + k, ns.wi.z);
      compress_store(ok, sh.contrib[0] + k, c.x);
      compress_store(ok, sh.contrib[1] + k, c.y);
      compress_store(ok, sh.contrib[2] + k, c.z);
      compress_store(ok, sh.tfar + k, ns.tfar);
      sh.count += compress_store(ok, reinterpret_cast<int32_t*>(sh.path) + k, path);
    }
  }

  // BSDF sampling, Russian roulette, extension ray
  M cont = alive;
  if (any(alive)) {
    BsdfSample<W> s = bsdf.sample(sp.wo, rnd(shade_dim::lobe), rnd(shade_dim::bsdf_u), rnd(shade_dim::bsdf_v));
    V tpn = tp * s.weight;
    I nb = as_int(bounce) + I(1);
    F q = vmin(max_component(tpn), F(1.0f));
    M rr = nb >= I(int32_t(cfg.rr_start_bounce));
    M survive = (!rr) | (rnd(shade_dim::roulette) < q);
    tpn = select(rr, tpn * rcp(vmax(q, F(1e-30f))), tpn);
    cont = alive & s.valid & (max_component(tpn) > zero) & survive & is_finite_(tpn.x + tpn.y + tpn.z);
    if (any(cont)) {
      V org = offset_origin<W>(sp.p, sp.ng, s.wi);
      RayStreamOut& ex = out.ext;
      const size_t k = ex.count;
      compress_store(cont, ex.org[0] + k, org.x);
      compress_store(cont, ex.org[1] + k, org.y);
      compress_store(cont, ex.org[2] + k, org.z);
      compress_store(cont, ex.dir[0] + k, s.wi.x);
      compress_store(cont, ex.dir[1] + k, s.wi.y);
      compress_store(cont, ex.dir[2] + k, s.wi.z);
      ex.count += compress_store(cont, reinterpret_cast<int32_t*>(ex.path) + k, path);
      scatter3<W>(cont, paths.throughput, path, tpn);
      scatter(cont, reinterpret_cast<int32_t*>(paths.bounce), path, nb);
      scatter(cont, paths.prev_pdf, path, select(s.delta, zero, s.pdf));
      if (ctx.env.constant) scatter(cont, paths.env_pdf, path, env_cosine_pdf<W>(ctx.env, sp.outward(), s.wi));
    }
  }
  M fin = andnot(cont, active);
  if (any(fin)) {
    FinishedOut& fo = out.finished;
    fo.count += compress_store(fin, reinterpret_cast<int32_t*>(fo.path) + fo.count, path);
  }
}

/// Ray ids [i, i + n) as a vector; tail lanes repeat the last id (valid, masked off).
template <int W>
RS_INLINE vint<W> load_ids(const uint32_t* ids, size_t i, int n) {
  if (n == W) return loadu<W>(reinterpret_cast<const int32_t*>(ids) + i);
  alignas(64) int32_t tmp[W];
  for (int k = 0; k < W; ++k) tmp[k] = int32_t(ids[i + size_t(std::min(k, n - 1))]);
  return loadu<W>(tmp);
}

template <int W>
void shade_material_t(const ShadingContext& ctx, const ShadeConfig& cfg, uint32_t material_id, const uint32_t* ray_ids,
                      size_t count, const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out,
                      ShadeStats& stats) {
  if (count == 0) return;
  const MaterialDesc& m = ctx.materials[material_id];
  const MaterialParams<W> p = MaterialParams<W>::uniform(m);
  for (size_t i = 0; i < count; i += W) {
    const int n = int(std::min<size_t>(W, count - i));
    shade_lanes<W>(ctx, cfg, m, p, load_ids<W>(ray_ids, i, n), first_lanes<W>(n), rays, paths, out);
    stats.batches += 1;
    stats.lanes_executed += W;
    stats.lanes_active += uint64_t(n);
  }
}

template <int W>
void shade_kind_t(const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                  const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  if (count == 0) return;
  // any member gives the kind; the dispatcher checked that they all share it
  const MaterialDesc& kind = ctx.materials[ctx.geom.material[rays.prim[ray_ids[0]]]];
  for (size_t i = 0; i < count; i += W) {
    const int n = int(std::min<size_t>(W, count - i));
    const vint<W> rid = load_ids<W>(ray_ids, i, n);
    const vint<W> mat = as_int(gather(ctx.geom.material, as_int(gather(rays.prim, rid))));
    shade_lanes<W>(ctx, cfg, kind, MaterialParams<W>::gather_from(ctx.materials, mat), rid, first_lanes<W>(n), rays,
                   paths, out);
    stats.batches += 1;
    stats.merged_batches += 1;
    stats.lanes_executed += W;
    stats.lanes_active += uint64_t(n);
  }
}

template <int W>
void shade_mixed_t(const ShadingContext& ctx, const ShadeConfig& cfg, const uint32_t* ray_ids, size_t count,
                   const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out, ShadeStats& stats) {
  if (count == 0) return;
  for (size_t i = 0; i < count; i += W) {
    const int n = int(std::min<size_t>(W, count - i));
    vint<W> rid = load_ids<W>(ray_ids, i, n);
    vint<W> mat = as_int(gather(ctx.geom.material, as_int(gather(rays.prim, rid))));
    vmask<W> rem = first_lanes<W>(n);
    // one masked pass per distinct material in the batch
    while (any(rem)) {
      const int32_t mi = lane(mat, __builtin_ctz(movemask(rem)));
      if (RS_UNLIKELY(uint32_t(mi) >= ctx.material_count)) shade_bad_material(uint32_t(mi));
      vmask<W> mm = rem & (mat == vint<W>(mi));
      const MaterialDesc& m = ctx.materials[mi];
      shade_lanes<W>(ctx, cfg, m, MaterialParams<W>::uniform(m), rid, mm, rays, paths, out);
      stats.batches += 1;
      stats.lanes_executed += W;
      stats.lanes_active += uint64_t(popcount(mm));
      rem = andnot(mm, rem);
    }
  }
}

}  // namespace rs::RS_ISA
