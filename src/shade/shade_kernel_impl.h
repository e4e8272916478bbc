// The batch shading kernel, written once for W lanes (see shade.h for what it computes).
// Included only by the instantiation TUs (shade_kernels_scalar.cpp, shade_kernels_isa.cpp),
// which define RS_ISA; everything lands in namespace rs::RS_ISA. Argument checks happen in the
// baseline dispatcher (shade.cpp): no std::string or other non-inline library code may be
// instantiated here, or the linker could keep this ISA's copy for baseline callers.
#pragma once
#include <algorithm>
#include "core/rng.h"
#include "shade/light_sample.h"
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

template <int W> RS_INLINE vfloat<W> power_heuristic(vfloat<W> a, vfloat<W> b) {
  using F = vfloat<W>;
  F a2 = a * a, s = fmadd(b, b, a2);
  return select(s > F(0.0f), a2 / s, F(0.0f));
}

template <int W>
RS_INLINE void scatter3(vmask<W> m, float* const* base, vint<W> idx, const Vec3v<W>& v) {
  scatter(m, base[0], idx, v.x);
  scatter(m, base[1], idx, v.y);
  scatter(m, base[2], idx, v.z);
}

/// Shades the `active` lanes (ray ids rid) with material m. Inactive lanes hold valid ids.
template <int W>
RS_INLINE void shade_lanes(const ShadingContext& ctx, const ShadeConfig& cfg, const MaterialDesc& m, vint<W> rid,
                           vmask<W> active, const RayHitSoA& rays, const PathStateSoA& paths, ShadeOutputs& out) {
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
  auto rnd = [&](uint32_t dim) { return unit_float<W>(rng_bits<U>(cfg.seed, pixel, sample, bounce, dim)); };

  // the shader builds the BSDF
  Bsdf<W> bsdf = make_bsdf<W>(ctx, m, sp);

  // emission of a hit light, MIS-weighted against light sampling from the previous vertex
  if (m.light_pdf_area > 0.0f) {
    V le = emitted<W>(m, sp);
    F prev_pdf = gather(paths.prev_pdf, path);
    F dist2 = t * t * dot(dir, dir);
    F cos_l = vmax(vabs(dot(sp.ngw, sp.wo)), F(1e-8f));
    F pdf_light = F(m.light_pdf_area) * dist2 / cos_l;
    F w = select(prev_pdf > zero, power_heuristic<W>(prev_pdf, pdf_light), F(1.0f));
    V l = gather_soa<W>(paths.radiance, path) + tp * le * w;
    scatter3<W>(active, paths.radiance, path, l);
  }
  M alive = active & (as_int(bounce) < I(int32_t(cfg.max_depth)));

  // next-event estimation: one light sample, shadow ray appended if it can contribute
  if (ctx.lights.count > 0 && !bsdf.all_delta() && any(alive)) {
    LightSample<W> ls = sample_light<W>(ctx.lights, ctx.geom, rnd(shade_dim::light_select), rnd(shade_dim::light_u),
                                        rnd(shade_dim::light_v));
    V wi0 = ls.p - sp.p;
    V org = offset_origin<W>(sp.p, sp.ng, wi0);
    V d = ls.p - org;
    F dist2 = dot(d, d);
    F dist = vsqrt(dist2);
    V wi = d * rcp(vmax(dist, F(1e-30f)));
    F cos_l = -dot(wi, ls.n);
    M facing = select(ls.two_sided, cos_l != zero, cos_l > zero);
    F pdf_l = ls.pdf_area * dist2 / vmax(vabs(cos_l), F(1e-8f));
    V f;
    F pdf_b;
    bsdf.eval_pdf(sp.wo, wi, f, pdf_b);
    F w = power_heuristic<W>(pdf_l, pdf_b) * rcp(vmax(pdf_l, F(1e-30f)));
    V c = tp * f * ls.emission * w;
    M ok = alive & facing & (dist2 > F(1e-20f)) & (max_component(c) > zero) & is_finite_(c.x + c.y + c.z);
    if (any(ok)) {
      ShadowStreamOut& sh = out.shadow;
      const size_t k = sh.count;
      compress_store(ok, sh.org[0] + k, org.x);
      compress_store(ok, sh.org[1] + k, org.y);
      compress_store(ok, sh.org[2] + k, org.z);
      compress_store(ok, sh.dir[0] + k, wi.x);
      compress_store(ok, sh.dir[1] + k, wi.y);
      compress_store(ok, sh.dir[2] + k, wi.z);
      compress_store(ok, sh.contrib[0] + k, c.x);
      compress_store(ok, sh.contrib[1] + k, c.y);
      compress_store(ok, sh.contrib[2] + k, c.z);
      compress_store(ok, sh.tfar + k, dist * F(1.0f - 1e-3f));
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
  for (size_t i = 0; i < count; i += W) {
    const int n = int(std::min<size_t>(W, count - i));
    shade_lanes<W>(ctx, cfg, m, load_ids<W>(ray_ids, i, n), first_lanes<W>(n), rays, paths, out);
    stats.batches += 1;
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
      shade_lanes<W>(ctx, cfg, ctx.materials[mi], rid, mm, rays, paths, out);
      stats.batches += 1;
      stats.lanes_executed += W;
      stats.lanes_active += uint64_t(popcount(mm));
      rem = andnot(mm, rem);
    }
  }
}

}  // namespace rs::RS_ISA
