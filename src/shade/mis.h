// Multiple importance sampling weights (power heuristic, Veach 1997), written once for W lanes.
// Next-event estimation weighs its light samples with them in the shading kernel; radiance that a
// BSDF-sampled ray finds (a light it hits, the environment it escapes to) is weighed with
// bsdf_sampled_weight, by the shading kernel for emission and by the integrator for misses.
#pragma once
#include "simd/vtypes.h"

namespace rs {

/// a^2 / (a^2 + b^2): weight of a sample drawn with pdf a against a second strategy that would
/// have drawn it with pdf b; 0 where both pdfs are 0.
template <int W>
RS_INLINE vfloat<W> power_heuristic(vfloat<W> a, vfloat<W> b) {
  using F = vfloat<W>;
  F a2 = a * a, s = fmadd(b, b, a2);
  return select(s > F(0.0f), a2 / s, F(0.0f));
}

/// Weight of radiance reached by the ray of a BSDF sample of pdf prev_pdf (solid angle) that
/// next-event estimation samples with pdf_light: the power heuristic, or 1 for camera rays and
/// delta bounces (prev_pdf = 0), which light sampling cannot produce.
template <int W>
RS_INLINE vfloat<W> bsdf_sampled_weight(vfloat<W> prev_pdf, vfloat<W> pdf_light) {
  using F = vfloat<W>;
  return select(prev_pdf > F(0.0f), power_heuristic<W>(prev_pdf, pdf_light), F(1.0f));
}

}  // namespace rs
