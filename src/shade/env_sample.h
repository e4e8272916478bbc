// Environment-map importance sampling for next-event estimation, templated on the lane width:
// invert the marginal CDF over rows, then the row's conditional CDF over columns (branchless
// binary searches with gathers), map (u, v) to a direction (env_light.h for the convention).
// A constant environment is sampled cosine-weighted about the surface instead (sample_env_nee).
#pragma once
#include "shade/bsdf_lobes.h"
#include "shade/env_light.h"
#include "shade/vec3v.h"
#include "simd/vmath.h"

namespace rs {

template <int W>
struct EnvSample {
  Vec3v<W> dir;        ///< unit direction toward the environment
  Vec3v<W> radiance;   ///< radiance arriving from dir (scale folded in)
  vfloat<W> pdf;       ///< solid-angle pdf, not counting select_prob; 0: no valid sample
};

/// Largest i in [0, n) with cdf[base + i] <= u (cdf[base] = 0 <= u), per lane: the interval of
/// a piecewise-constant CDF that u falls in. Zero-width intervals are never returned for u < 1
/// because a plateau resolves to its last entry. log2(n) gathers.
template <int W>
RS_INLINE vint<W> find_interval(const float* cdf, vint<W> base, int n, vfloat<W> u) {
  using I = vint<W>;
  I lo(0);
  for (int size = n; size > 1;) {
    const int half = size / 2;
    const I mid = lo + I(half);
    lo = select(gather(cdf, base + mid) <= u, mid, lo);
    size -= half;
  }
  return lo;
}

/// Offset of u inside interval i of the CDF, in [0, 1).
template <int W>
RS_INLINE vfloat<W> interval_offset(const float* cdf, vint<W> at, vfloat<W> u) {
  using F = vfloat<W>;
  using I = vint<W>;
  const F c0 = gather(cdf, at), c1 = gather(cdf, at + I(1));
  const F t = select(c1 > c0, (u - c0) / vmax(c1 - c0, F(1e-30f)), F(0.5f));
  return vclamp<W>(t, F(0.0f), F(0x1.fffffep-1f));
}

/// Requires a non-empty view (width, height >= 1). (u1, u2) in [0, 1): u1 picks the row, u2
/// the column.
template <int W>
RS_INLINE EnvSample<W> sample_env(const EnvLightView& env, vfloat<W> u1, vfloat<W> u2) {
  using F = vfloat<W>;
  using I = vint<W>;
  const int w = env.width, h = env.height;
  const I row = find_interval<W>(env.marginal_cdf, I(0), h, u1);
  const F v = (to_float(row) + interval_offset<W>(env.marginal_cdf, row, u1)) * F(1.0f / float(h));
  const I base = row * I(w + 1);
  const I col = find_interval<W>(env.conditional_cdf, base, w, u2);
  const F u = (to_float(col) + interval_offset<W>(env.conditional_cdf, base + col, u2)) * F(1.0f / float(w));
  F sin_t, cos_t, sin_p, cos_p;
  vsincos<W>(v * F(pi_f), sin_t, cos_t);
  vsincos<W>((u - F(0.5f)) * F(2.0f * pi_f), sin_p, cos_p);
  EnvSample<W> s;
  // inverse of u = atan2(d.x, -d.z) / 2pi + 0.5, v = acos(d.y) / pi
  s.dir = Vec3v<W>(sin_t * sin_p, cos_t, -(sin_t * cos_p));
  const I pixel = row * I(w) + col;
  s.radiance = gather3<W>(env.rgb, pixel);
  const F pdf_uv = gather(env.func, pixel) * F(env.integral > 0.0f ? 1.0f / env.integral : 0.0f);
  s.pdf = select(sin_t > F(0.0f), pdf_uv / (F(2.0f * pi_f * pi_f) * vmax(sin_t, F(1e-30f))), F(0.0f));
  return s;
}

/// Solid-angle pdf with which sample_env_nee picks wi (unit) at a surface whose outward side is
/// up, select_prob included, for a constant environment: cos(up, wi) / pi above the surface, 0
/// below. (For a map the pdf depends on wi alone: select_prob * env_pdf, computed at the miss.)
template <int W>
RS_INLINE vfloat<W> env_cosine_pdf(const EnvLightView& env, const Vec3v<W>& up, const Vec3v<W>& wi) {
  using F = vfloat<W>;
  return vmax(dot(up, wi), F(0.0f)) * F(env.select_prob * inv_pi_f);
}

/// The environment's next-event-estimation sample at a surface point whose outward side (the
/// side of wo) is the unit normal up. A map: importance-sampled by its luminance (sample_env).
/// A constant environment: cosine-weighted about up, the distribution of its cosine-weighted
/// radiance, so no sample is wasted below the surface (sampling the sphere wastes half) and there
/// is no CDF search; the pdf is cos / pi (env_cosine_pdf), which the miss of a BSDF-sampled ray
/// needs from the vertex that sampled it. pdf excludes select_prob, as in sample_env.
template <int W>
RS_INLINE EnvSample<W> sample_env_nee(const EnvLightView& env, const Vec3v<W>& up, vfloat<W> u1, vfloat<W> u2) {
  using F = vfloat<W>;
  if (!env.constant) return sample_env<W>(env, u1, u2);
  const Vec3v<W> local = sample_cosine_hemisphere<W>(u1, u2);
  EnvSample<W> s;
  s.dir = normalize(Frame<W>(up).to_world(local));
  s.radiance = Vec3v<W>(F(env.rgb[0]), F(env.rgb[1]), F(env.rgb[2]));
  s.pdf = local.z * F(inv_pi_f);
  return s;
}

}  // namespace rs
