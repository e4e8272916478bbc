#include "integrator/path_tracer.h"
#include <cmath>
#include "core/rng.h"
#include "shade/env_sample.h"
#include "shade/light_sample.h"
#include "shade/mis.h"
#include "shade/shader.h"
#include "traverse/traverse.h"

namespace rs {

namespace {

using V = Vec3v<1>;  // a plain 3-vector of floats, the type the W = 1 shaders take

/// Moves p off the surface toward the side of d, by a relative and an absolute epsilon (the
/// shading kernel's offset_origin at W = 1).
V offset_origin(const V& p, const V& ng, const V& d) {
  const float mag = vmax(vabs(p.x), vmax(vabs(p.y), vabs(p.z)));
  const float eps = fmadd(mag, 1e-5f, 1e-4f);
  return p + ng * copysign_(eps, dot(d, ng));
}

/// A light sample for next-event estimation: shadow ray (org, wi, tfar), radiance le and its
/// solid-angle pdf (light selection included).
struct LightPath {
  V org, wi, le;
  float pdf = 0.0f, tfar = 0.0f;
  bool valid = false;
};

/// A point on an area light, chosen by power (u_sel) and uniform on its triangle (u1, u2).
LightPath sample_area_light(const ShadingContext& ctx, const SurfacePoint<1>& sp, float u_sel, float u1, float u2) {
  const LightSample<1> ls = sample_light<1>(ctx.lights, ctx.geom, u_sel, u1, u2);
  LightPath s;
  s.org = offset_origin(sp.p, sp.ng, ls.p - sp.p);
  const V d = ls.p - s.org;
  const float dist2 = dot(d, d), dist = vsqrt(dist2);
  s.wi = d * rcp(vmax(dist, 1e-30f));
  const float cos_l = -dot(s.wi, ls.n);
  s.valid = (ls.two_sided ? cos_l != 0.0f : cos_l > 0.0f) && dist2 > 1e-20f;
  s.pdf = ls.pdf_area * dist2 / vmax(vabs(cos_l), 1e-8f);  // area to solid angle
  s.le = ls.emission;
  s.tfar = dist * (1.0f - 1e-3f);  // stop short of the light's own triangle
  return s;
}

/// A direction toward the environment (sample_env_nee); the shadow ray goes to infinity.
LightPath sample_environment(const EnvLightView& env, const SurfacePoint<1>& sp, float u1, float u2) {
  const EnvSample<1> es = sample_env_nee<1>(env, sp.outward(), u1, u2);
  LightPath s;
  s.org = offset_origin(sp.p, sp.ng, es.dir);
  s.wi = es.dir;
  s.le = es.radiance;
  s.pdf = es.pdf * env.select_prob;
  s.tfar = inf;
  s.valid = s.pdf > 0.0f;
  return s;
}

Ray make_ray(const V& org, const V& dir, float tfar = inf) {
  return Ray{Vec3(org.x, org.y, org.z), 0.0f, Vec3(dir.x, dir.y, dir.z), tfar};
}

void keep(std::vector<std::vector<CapturedRay>>& by_bounce, uint32_t bounce, const CapturedRay& r) {
  if (by_bounce.size() <= bounce) by_bounce.resize(bounce + 1);
  by_bounce[bounce].push_back(r);
}

}  // namespace

PathTracer::PathTracer(const Bvh8& bvh, const ShadingData& shading, const Environment& env, const CameraFrame& camera,
                       const ShadeConfig& cfg, int frame_width, RayCapture* capture)
    : bvh_(bvh),
      kernels_(single_ray_kernels(active_isa())),
      shading_(shading),
      env_(env),
      camera_(camera),
      cfg_(cfg),
      frame_width_(uint32_t(frame_width)),
      capture_(capture) {}

template <bool Timed>
Vec3 PathTracer::trace_path(int x, int y, uint32_t sample) {
  const ShadingContext& ctx = shading_.context();
  StageClock<Timed> clock(counters_.timers, Stage::ray_generation);
  // Every random decision of the path is keyed by (seed, pixel, sample, bounce, dimension).
  const uint32_t pixel = uint32_t(y) * frame_width_ + uint32_t(x);
  const PathRng rng(cfg_.seed, pixel, sample);

  // The camera ray through a uniform point of the pixel (box filter).
  const float jx = rng.get(0, shade_dim::first_free), jy = rng.get(0, shade_dim::first_free + 1);
  Ray ray = camera_.generate(float(x) + jx, float(y) + jy);
  ++counters_.camera_rays;

  V throughput(1.0f), radiance(0.0f);
  float prev_pdf = 0.0f;  // solid-angle pdf of the BSDF sample that made `ray`; 0: camera ray or delta lobe
  float prev_env_pdf = 0.0f;  // next-event estimation's pdf of the same direction (constant sky only)

  // A vertex's shadow ray is traced after the extension ray that leaves it, so that its light
  // sample's evaluation and the BSDF sampling, independent chains of arithmetic, execute
  // together instead of on either side of a traversal loop: 4-13 % more Mray/s (an lfence between
  // them takes it back; bench/RESULTS.md section 9). The contribution is added before the next
  // vertex's, so the sum and the image stay the same.
  struct {
    Ray ray;
    V c;
    uint32_t bounce = 0;
    bool active = false;
  } shadow;
  const auto trace_shadow = [&] {
    if (!shadow.active) return;
    shadow.active = false;
    clock.enter(Stage::shadow);
    const bool occluded = kernels_.occluded(bvh_, shadow.ray);
    if (capture_)
      keep(captured_[1], shadow.bounce + 1, CapturedRay{0, shadow.ray, Hit{}, uint8_t(occluded), pixel, sample});
    if (!occluded) radiance = radiance + shadow.c;
  };
  for (uint32_t bounce = 0;; ++bounce) {
    clock.enter(Stage::intersection);
    ++counters_.trace_batches;
    const Hit hit = kernels_.intersect(bvh_, ray);
    if (capture_) keep(captured_[0], bounce, CapturedRay{0, ray, hit, 0, pixel, sample});
    trace_shadow();  // the previous vertex's

    // An escaped ray sees the environment, weighted against its next-event estimation.
    if (!hit.hit()) {
      clock.enter(Stage::accumulation);
      radiance = radiance + throughput * V(escaped_radiance(env_, ctx.env, ray.dir, prev_pdf, prev_env_pdf));
      break;
    }

    // The surface point and the BSDF its material's shader builds there.
    clock.enter(Stage::shading);
    const uint32_t material = ctx.geom.material[hit.prim];
    if (material >= ctx.material_count) shade_bad_material(material);
    const MaterialDesc& m = ctx.materials[material];
    const V dir(ray.dir);
    const SurfacePoint<1> sp = surface_point<1>(ctx.geom, int32_t(hit.prim), hit.u, hit.v, dir, m.texture >= 0);
    const Bsdf<1> bsdf = make_bsdf<1>(ctx, m, sp);
    const auto rnd = [&](uint32_t dim) { return rng.get(bounce, dim); };
    counters_.shading.batches += 1;
    counters_.shading.lanes_active += 1;
    counters_.shading.lanes_executed += 1;

    // A light the ray hits: its emission, weighted against light sampling at the previous
    // vertex, which would have found this point with pdf_light (camera rays: weight 1).
    if (m.light_pdf_area > 0.0f) {
      const float dist2 = hit.t * hit.t * dot(dir, dir);
      const float cos_l = vmax(vabs(dot(sp.ngw, sp.wo)), 1e-8f);
      const float pdf_light = m.light_pdf_area * dist2 / cos_l;
      radiance = radiance + throughput * emitted<1>(m, sp) * bsdf_sampled_weight<1>(prev_pdf, pdf_light);
    }
    if (bounce >= cfg_.max_depth) break;  // max_depth scattering events

    // Next-event estimation: the environment with probability select_prob, else an area
    // light; one shadow ray, its contribution weighted against BSDF sampling.
    const float p_env = ctx.env.select_prob;
    if ((ctx.lights.count > 0 || p_env > 0.0f) && !bsdf.all_delta()) {
      const float u_sel = rnd(shade_dim::light_select), u1 = rnd(shade_dim::light_u), u2 = rnd(shade_dim::light_v);
      LightPath lp;
      if (u_sel < p_env)
        lp = sample_environment(ctx.env, sp, u1, u2);
      else if (ctx.lights.count > 0)  // the selection number, rescaled, picks the light
        lp = sample_area_light(ctx, sp, vmin((u_sel - p_env) / (1.0f - p_env), 0x1.fffffep-1f), u1, u2);
      if (lp.valid) {
        V f;
        float pdf_bsdf;
        bsdf.eval_pdf(sp.wo, lp.wi, f, pdf_bsdf);
        const float w = power_heuristic<1>(lp.pdf, pdf_bsdf) * rcp(vmax(lp.pdf, 1e-30f));
        const V c = throughput * f * lp.le * w;
        if (max_component(c) > 0.0f && is_finite_(c.x + c.y + c.z)) {
          ++counters_.shadow_rays;
          shadow = {make_ray(lp.org, lp.wi, lp.tfar), c, bounce, true};
        }
      }
    }

    // BSDF sampling, then Russian roulette from rr_start_bounce on (survival probability: the
    // throughput's largest component, at most 1).
    const BsdfSample<1> s = bsdf.sample(sp.wo, rnd(shade_dim::lobe), rnd(shade_dim::bsdf_u), rnd(shade_dim::bsdf_v));
    if (!s.valid) break;
    V next = throughput * s.weight;
    if (bounce + 1 >= cfg_.rr_start_bounce) {
      const float q = vmin(max_component(next), 1.0f);
      if (!(rnd(shade_dim::roulette) < q)) break;
      next = next * rcp(vmax(q, 1e-30f));
    }
    if (!(max_component(next) > 0.0f) || !is_finite_(next.x + next.y + next.z)) break;
    throughput = next;
    prev_pdf = s.delta ? 0.0f : s.pdf;
    if (ctx.env.constant) prev_env_pdf = env_cosine_pdf<1>(ctx.env, sp.outward(), s.wi);
    ray = make_ray(offset_origin(sp.p, sp.ng, s.wi), s.wi);
    ++counters_.extension_rays;
  }
  trace_shadow();  // the last vertex's, if the path ended after its light sample
  clock.enter(Stage::accumulation);
  return radiance.lane3(0);
}

void PathTracer::run(const TileJob& job, float* accum) {
  const int tw = job.x1 - job.x0;
  for (int y = job.y0; y < job.y1; ++y)
    for (int x = job.x0; x < job.x1; ++x) {
      float* dst = accum + (size_t(y - job.y0) * size_t(tw) + size_t(x - job.x0)) * 3;
      for (int s = job.s0; s < job.s1; ++s) {
        const bool timed = ++paths_ % timed_path_interval == 0;
        const Vec3 l = timed ? trace_path<true>(x, y, uint32_t(s)) : trace_path<false>(x, y, uint32_t(s));
        // A NaN/Inf sample (a numerical failure in a BSDF) must not poison the pixel.
        if (!(std::isfinite(l.x) && std::isfinite(l.y) && std::isfinite(l.z))) {
          ++counters_.dropped_samples;
          continue;
        }
        for (int c = 0; c < 3; ++c) dst[c] += l[c];
        ++counters_.samples;
      }
    }
  if (capture_)
    for (int shadow = 0; shadow < 2; ++shadow)
      for (uint32_t b = 0; b < captured_[shadow].size(); ++b)
        if (!captured_[shadow][b].empty()) {
          capture_->add(shadow == 1, b, captured_[shadow][b]);
          captured_[shadow][b].clear();
        }
}

}  // namespace rs
