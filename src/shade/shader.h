// Material shaders: SurfacePoint<W> from hits, parameter evaluation (constants, bilinear image
// textures, procedural solid patterns on world position) and the BSDF they build. What the
// shader branches on (its ShaderKind) is uniform per call; the parameters are MaterialParams,
// either one material's broadcast (a sorted batch of one material, or one material's lanes of a
// packet) or gathered per lane (the merged tails of several materials of one kind).
#pragma once
#include <cstddef>
#include <type_traits>
#include "shade/bsdf.h"
#include "shade/noise.h"
#include "shade/shading_data.h"

namespace rs {

template <int W>
struct SurfacePoint {
  Vec3v<W> p;    ///< world position
  Vec3v<W> ng;   ///< unit geometric normal, on the side of ns
  Vec3v<W> ngw;  ///< unit geometric normal by vertex winding (the emitting side of lights)
  Vec3v<W> ns;   ///< unit shading normal (interpolated, or ng)
  vfloat<W> u, v;  ///< texture coordinates (barycentrics when the mesh has none)
  Vec3v<W> wo;   ///< unit direction toward the viewer (-ray dir)

  /// The geometric normal on the viewer's side: the hemisphere that reflected light leaves
  /// into, and that next-event estimation of a constant sky samples (sample_env_nee).
  RS_INLINE Vec3v<W> outward() const { return ng * copysign_(vfloat<W>(1.0f), dot(ng, wo)); }
};

/// The per-lane parameters of MaterialDesc (the fields ShaderKind does not fix).
template <int W>
struct MaterialParams {
  Vec3v<W> base_color, color2, eta, k, specular, emission;
  vfloat<W> alpha, ior, pattern_scale, light_pdf_area;
  vint<W> texture;  ///< texture index (kinds with textured set)

  /// Every lane material m.
  static RS_INLINE MaterialParams uniform(const MaterialDesc& m) {
    using F = vfloat<W>;
    return {Vec3v<W>(m.base_color), Vec3v<W>(m.color2), Vec3v<W>(m.eta), Vec3v<W>(m.k), Vec3v<W>(m.specular),
            Vec3v<W>(m.emission), F(m.alpha), F(m.ior), F(m.pattern_scale), F(m.light_pdf_area),
            vint<W>(m.texture)};
  }
  /// Lane i material mat[i] of the table (gathers with the table's stride).
  static RS_INLINE MaterialParams gather_from(const MaterialDesc* table, vint<W> mat) {
    static_assert(sizeof(MaterialDesc) % sizeof(float) == 0 && std::is_standard_layout_v<MaterialDesc>);
    const vint<W> idx = mat * vint<W>(int32_t(sizeof(MaterialDesc) / sizeof(float)));
    const char* base = reinterpret_cast<const char*>(table);
    auto f = [&](size_t offset) { return gather(reinterpret_cast<const float*>(base + offset), idx); };
    auto v3 = [&](size_t offset) { return Vec3v<W>(f(offset), f(offset + 4), f(offset + 8)); };
    return {v3(offsetof(MaterialDesc, base_color)), v3(offsetof(MaterialDesc, color2)), v3(offsetof(MaterialDesc, eta)),
            v3(offsetof(MaterialDesc, k)),          v3(offsetof(MaterialDesc, specular)),
            v3(offsetof(MaterialDesc, emission)),   f(offsetof(MaterialDesc, alpha)),
            f(offsetof(MaterialDesc, ior)),         f(offsetof(MaterialDesc, pattern_scale)),
            f(offsetof(MaterialDesc, light_pdf_area)),
            gather(reinterpret_cast<const int32_t*>(base + offsetof(MaterialDesc, texture)), idx)};
  }
};

/// Builds surface points for hits (prim, barycentrics b1, b2) seen along dir. Inactive lanes
/// must still hold a valid prim (they are computed but ignored). need_uv = false skips the uv
/// gathers (u, v are then the barycentrics) for shaders without image textures.
template <int W>
RS_INLINE SurfacePoint<W> surface_point(const GeometryView& g, vint<W> prim, vfloat<W> b1, vfloat<W> b2,
                                        const Vec3v<W>& dir, bool need_uv = true) {
  using F = vfloat<W>;
  using I = vint<W>;
  I tri = prim * I(3);
  I i0 = as_int(gather(g.indices, tri)), i1 = as_int(gather(g.indices + 1, tri)),
    i2 = as_int(gather(g.indices + 2, tri));
  F b0 = F(1.0f) - b1 - b2;
  Vec3v<W> p0 = gather3<W>(g.positions, i0), p1 = gather3<W>(g.positions, i1), p2 = gather3<W>(g.positions, i2);
  SurfacePoint<W> sp;
  sp.p = p0 * b0 + p1 * b1 + p2 * b2;
  sp.ng = normalize(cross(p1 - p0, p2 - p0));
  sp.ngw = sp.ng;
  if (g.normals) {
    Vec3v<W> n = gather3<W>(g.normals, i0) * b0 + gather3<W>(g.normals, i1) * b1 + gather3<W>(g.normals, i2) * b2;
    F l2 = dot(n, n);
    sp.ns = select(l2 > F(1e-20f), n * rcp(vsqrt(vmax(l2, F(1e-20f)))), sp.ng);
    sp.ng = select(dot(sp.ng, sp.ns) < F(0.0f), -sp.ng, sp.ng);
  } else {
    sp.ns = sp.ng;
  }
  if (g.uvs && need_uv) {
    I j0 = i0 * I(2), j1 = i1 * I(2), j2 = i2 * I(2);
    sp.u = gather(g.uvs, j0) * b0 + gather(g.uvs, j1) * b1 + gather(g.uvs, j2) * b2;
    sp.v = gather(g.uvs + 1, j0) * b0 + gather(g.uvs + 1, j1) * b1 + gather(g.uvs + 1, j2) * b2;
  } else {
    sp.u = b1;
    sp.v = b2;
  }
  sp.wo = -normalize(dir);
  return sp;
}

/// Bilinear lookup with wrapping (repeat) of a linear-RGB texture at (u, v); texel centres at
/// half-integers, row 0 at v = 0.
template <int W>
RS_INLINE Vec3v<W> texture_bilinear(const TextureDesc& t, vfloat<W> u, vfloat<W> v) {
  using F = vfloat<W>;
  using I = vint<W>;
  F x = fmsub(vfract<W>(u), F(float(t.width)), F(0.5f));
  F y = fmsub(vfract<W>(v), F(float(t.height)), F(0.5f));
  F fx = vfloor(x), fy = vfloor(y);
  F ax = x - fx, ay = y - fy;
  I x0 = to_int(fx), y0 = to_int(fy);
  I w = I(t.width), h = I(t.height);
  // wrap -1 -> w-1 and w -> 0 (x is in [-0.5, w - 0.5))
  x0 = select(x0 < I(0), x0 + w, x0);
  y0 = select(y0 < I(0), y0 + h, y0);
  I x1 = x0 + I(1), y1 = y0 + I(1);
  x1 = select(x1 >= w, x1 - w, x1);
  y1 = select(y1 >= h, y1 - h, y1);
  I r0 = y0 * w, r1 = y1 * w;
  const I i00 = r0 + x0, i10 = r0 + x1, i01 = r1 + x0, i11 = r1 + x1;  // texel indices
  const auto filter = [&](const auto& texel) {
    return lerp<W>(ay, lerp<W>(ax, texel(i00), texel(i10)), lerp<W>(ax, texel(i01), texel(i11)));
  };
  if (t.srgb8) {
    const I byte(255);
    return filter([&](I i) {
      const I c = as_int(gather(t.srgb8, i));
      return Vec3v<W>(gather(t.srgb_table, c & byte), gather(t.srgb_table, (c >> 8) & byte),
                      gather(t.srgb_table, (c >> 16) & byte));
    });
  }
  return filter([&](I i) {
    const I o = i * I(3);
    return Vec3v<W>(gather(t.rgb, o), gather(t.rgb + 1, o), gather(t.rgb + 2, o));
  });
}

/// Base-colour texture of each lane at (u, v): one bilinear lookup per distinct texture in
/// the batch (one for a batch of one material), each masked to its lanes.
template <int W>
RS_INLINE Vec3v<W> texture_lanes(const TextureDesc* textures, vint<W> texture, vfloat<W> u, vfloat<W> v) {
  const int32_t first = lane(texture, 0);
  if (all(texture == vint<W>(first))) return texture_bilinear<W>(textures[first], u, v);
  Vec3v<W> c;
  vmask<W> rem(true);
  while (any(rem)) {
    const int32_t t = lane(texture, __builtin_ctz(movemask(rem)));
    const vmask<W> mine = rem & (texture == vint<W>(t));
    c = select(mine, texture_bilinear<W>(textures[t], u, v), c);
    rem = andnot(mine, rem);
  }
  return c;
}

/// Procedural pattern value in [0, 1] that blends base colour (0) and color2 (1). Solid
/// patterns on world position times pattern_scale; `octaves` sets the cost of noise patterns.
/// m gives the kind (pattern, octaves), p the per-lane parameters.
template <int W>
RS_INLINE vfloat<W> pattern_mix(const MaterialDesc& m, const MaterialParams<W>& p, const SurfacePoint<W>& sp) {
  using F = vfloat<W>;
  const F one(1.0f), half(0.5f), zero(0.0f);
  Vec3v<W> q = sp.p * p.pattern_scale;
  switch (m.pattern) {
    case Pattern::none: return zero;
    case Pattern::checker: {
      vint<W> s = to_int(vfloor(q.x)) + to_int(vfloor(q.y)) + to_int(vfloor(q.z));
      return select((s & vint<W>(1)) == vint<W>(1), one, zero);
    }
    case Pattern::noise: return value_noise<W>(q);
    case Pattern::fbm: return vclamp<W>(fmadd(fbm<W>(q, m.octaves), half, half), zero, one);
    case Pattern::turbulence: return vclamp<W>(turbulence<W>(q, m.octaves), zero, one);
    case Pattern::marble: {
      F t = turbulence<W>(q, m.octaves);
      F s = vsin<W>(fmadd(F(5.0f), t, q.x * F(2.0f * pi_f)));
      return vpow<W>(fmadd(s, half, half), F(0.7f));
    }
    case Pattern::wood: {
      F r = vsqrt(fmadd(q.x, q.x, q.z * q.z));
      F rings = vfract<W>(fmadd(F(0.6f), fbm<W>(q * F(0.5f), m.octaves), r * F(4.0f)));
      return vpow<W>(rings, F(3.0f));
    }
    case Pattern::brick: {
      // bricks in the (x + z, y) plane: 2:1 bricks, every other row offset by half a brick
      F bx = (q.x + q.z) * half, by = q.y;
      F row = vfloor(by);
      F odd = row - F(2.0f) * vfloor(row * half);
      F cx = vfract<W>(fmadd(odd, half, bx)), cy = by - row;
      F mortar = F(0.06f);
      auto in_mortar = (cx < mortar) | (cy < F(2.0f) * mortar);
      // per-brick tint variation
      Vec3v<W> cell(vfloor(fmadd(odd, half, bx)), row, F(0.0f));
      F var = value_noise<W>(cell * F(0.999f)) * F(0.3f);
      return select(in_mortar, one, var);
    }
    case Pattern::layered: {
      // three octave stacks blended: warped fBm base, turbulent veins, fine grain
      F warp = fbm<W>(q * F(0.5f), m.octaves);
      Vec3v<W> qw = q + Vec3v<W>(warp, warp * F(0.7f), warp * F(-0.4f));
      F base = fmadd(fbm<W>(qw, m.octaves), half, half);
      F veins = F(1.0f) - vabs(vsin<W>(fmadd(F(6.0f), turbulence<W>(qw * F(2.0f), m.octaves), qw.y * F(3.0f))));
      F grain = value_noise<W>(q * F(16.0f));
      F t = vlerp<W>(vsmoothstep<W>(F(0.6f), F(1.0f), veins), base, one);
      return vclamp<W>(fmadd(grain, F(0.15f), t * F(0.85f)), zero, one);
    }
  }
  return zero;
}

/// The material's shader at W surface points: evaluates its parameters and builds the BSDF.
/// m gives the kind (every lane's material has shader_kind(m)), p the per-lane parameters.
template <int W>
RS_INLINE Bsdf<W> make_bsdf(const ShadingContext& ctx, const MaterialDesc& m, const MaterialParams<W>& p,
                            const SurfacePoint<W>& sp) {
  using F = vfloat<W>;
  Bsdf<W> b;
  b.type = m.type;
  b.smooth = m.smooth;
  b.complex_ior = m.complex_ior;
  b.ior = p.ior;
  b.frame = Frame<W>(sp.ns);
  b.ng = sp.ng;
  Vec3v<W> color = p.base_color;
  if (m.texture >= 0) color = color * texture_lanes<W>(ctx.textures, p.texture, sp.u, sp.v);
  b.alpha = p.alpha;
  if (m.pattern != Pattern::none) {
    F t = pattern_mix<W>(m, p, sp);
    color = lerp<W>(t, color, p.color2);
    // layered patterns also vary the roughness: the veins are smoother
    if (m.pattern == Pattern::layered && !m.smooth)
      b.alpha = vmax(b.alpha * fnmadd(F(0.6f), t, F(1.0f)), F(min_alpha));
  }
  b.albedo = color;
  b.f0 = m.type == MaterialType::plastic ? p.specular : color;
  b.eta = p.eta;
  b.k = p.k;
  return b;
}

/// Emitted radiance toward sp.wo (front side of the geometric normal unless two-sided).
template <int W>
RS_INLINE Vec3v<W> emitted(const MaterialDesc& m, const MaterialParams<W>& p, const SurfacePoint<W>& sp) {
  using F = vfloat<W>;
  if (m.light_pdf_area <= 0.0f) return Vec3v<W>(F(0.0f));
  if (m.two_sided_emission) return p.emission;
  auto front = dot(sp.wo, sp.ngw) > F(0.0f);
  return select(front, p.emission, Vec3v<W>(F(0.0f)));
}

// One material on every lane (tests, and the W = 1 reference).
template <int W>
RS_INLINE vfloat<W> pattern_mix(const MaterialDesc& m, const SurfacePoint<W>& sp) {
  return pattern_mix<W>(m, MaterialParams<W>::uniform(m), sp);
}
template <int W>
RS_INLINE Bsdf<W> make_bsdf(const ShadingContext& ctx, const MaterialDesc& m, const SurfacePoint<W>& sp) {
  return make_bsdf<W>(ctx, m, MaterialParams<W>::uniform(m), sp);
}
template <int W>
RS_INLINE Vec3v<W> emitted(const MaterialDesc& m, const SurfacePoint<W>& sp) {
  return emitted<W>(m, MaterialParams<W>::uniform(m), sp);
}

}  // namespace rs
