// Environment light for next-event estimation: an equirectangular radiance map (or a constant
// colour) with a piecewise-constant 2D distribution over (u, v) proportional to luminance x
// sin(theta), sampled by inverting a marginal CDF over rows and a conditional CDF per row
// (pbrt-v3 Distribution2D). Mapping: u = atan2(d.x, -d.z) / 2pi + 0.5, v = acos(d.y) / pi (v = 0
// at the zenith, +y up), pixel (int(u * width), int(v * height)), row 0 at the top.
#pragma once
#include <cstdint>
#include <vector>
#include "core/vec3.h"

namespace rs {

/// What the shading kernels read about the environment: plain pointers into an EnvLight.
/// select_prob = 0 means next-event estimation never samples the environment (none, or black).
struct EnvLightView {
  int width = 0, height = 0;
  const float* rgb = nullptr;              ///< width * height RGB triples, radiance with the scale folded in
  const float* func = nullptr;             ///< width * height weights: luminance * sin(theta of the row centre)
  const float* marginal_cdf = nullptr;     ///< height + 1 entries, 0 .. 1, over rows
  const float* conditional_cdf = nullptr;  ///< height rows of width + 1 entries, 0 .. 1, over columns
  float integral = 0;     ///< mean of func over the map; the (u, v) pdf is func / integral
  float select_prob = 0;  ///< probability that next-event estimation picks the environment (set by ShadingData)
  /// The same radiance in every direction (EnvLight::constant): rgb[0..2] is it, and
  /// next-event estimation samples cosine-weighted about the surface (env_sample.h), not the map.
  bool constant = false;
};

/// Radiance seen looking along d (need not be unit); nearest-pixel lookup.
Vec3 env_radiance(const EnvLightView& env, Vec3 d);
/// Solid-angle pdf with which sample_env (env_sample.h) returns direction d (need not be unit),
/// not counting select_prob; 0 for an empty view.
float env_pdf(const EnvLightView& env, Vec3 d);

/// Owns an environment map and its sampling distribution. Copyable; view() points into it, so
/// the EnvLight must outlive (and not be modified under) every view handed out.
class EnvLight {
 public:
  /// Black environment (no map).
  EnvLight() = default;
  /// Map of width x height RGB pixels (row-major, row 0 at the zenith), multiplied by scale.
  /// Requires width, height >= 1, rgb.size() == 3 * width * height, finite non-negative values.
  EnvLight(int width, int height, std::vector<float> rgb, float scale = 1.0f);
  /// Uniform radiance. Next-event estimation samples it cosine-weighted about the surface
  /// (EnvLightView::constant); the one-column map it also holds keeps sample_env and env_pdf
  /// meaningful for it (uniform over the sphere to within a few percent).
  static EnvLight constant(Vec3 radiance);

  bool black() const { return integral_ <= 0.0; }
  /// View for ShadingContext (select_prob 0; ShadingData sets it).
  EnvLightView view() const;
  Vec3 radiance(Vec3 d) const { return env_radiance(view(), d); }
  float pdf(Vec3 d) const { return env_pdf(view(), d); }
  /// Integral of the average RGB radiance over the sphere (sr units): the environment's
  /// "power" per unit cross-section area, for choosing between it and area lights.
  float radiance_integral() const { return float(power_); }

 private:
  int width_ = 0, height_ = 0;
  std::vector<float> rgb_, func_, marginal_, conditional_;
  double integral_ = 0, power_ = 0;
  bool constant_ = false;
};

}  // namespace rs
