// Light sampling for next-event estimation, templated on the lane width: a light chosen by
// power through the alias table, then a point uniform on its triangle.
#pragma once
#include "shade/shading_data.h"
#include "shade/vec3v.h"

namespace rs {

template <int W>
struct LightSample {
  Vec3v<W> p;          ///< point on the light
  Vec3v<W> n;          ///< unit geometric normal by vertex winding (emitting side)
  Vec3v<W> emission;   ///< radiance
  vfloat<W> pdf_area;  ///< pdf of p per unit area (selection probability / triangle area)
  vmask<W> two_sided;
};

/// Requires lights.count > 0. u_sel picks the light, (u1, u2) the point on it.
template <int W>
RS_INLINE LightSample<W> sample_light(const LightTable& lights, const GeometryView& g, vfloat<W> u_sel,
                                      vfloat<W> u1, vfloat<W> u2) {
  using F = vfloat<W>;
  using I = vint<W>;
  const int n = int(lights.count);
  F x = u_sel * F(float(n));
  I j = vmin(to_int(x), I(n - 1));
  F up = x - to_float(j);  // reuse the fraction for the alias decision
  I l = select(up < gather(lights.prob, j), j, as_int(gather(lights.alias, j)));
  I tri = as_int(gather(lights.prim, l)) * I(3);
  Vec3v<W> p0 = gather3<W>(g.positions, as_int(gather(g.indices, tri)));
  Vec3v<W> p1 = gather3<W>(g.positions, as_int(gather(g.indices + 1, tri)));
  Vec3v<W> p2 = gather3<W>(g.positions, as_int(gather(g.indices + 2, tri)));
  F su = vsqrt(u1);
  F b0 = F(1.0f) - su, b1 = u2 * su;
  LightSample<W> s;
  s.p = p0 * b0 + p1 * b1 + p2 * (F(1.0f) - b0 - b1);
  s.n = normalize(cross(p1 - p0, p2 - p0));
  s.emission = gather_soa<W>(lights.emission, l);
  s.pdf_area = gather(lights.pdf_area, l);
  s.two_sided = as_int(gather(lights.two_sided, l)) != I(0);
  return s;
}

}  // namespace rs
