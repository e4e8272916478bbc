// Environment light seen by rays that leave the scene: a constant colour or an
// equirectangular (latitude-longitude) EXR map, read here (the image layer) and handed to the
// shade layer's EnvLight, which also importance-samples it for next-event estimation.
#pragma once
#include <string>
#include <vector>
#include "core/vec3.h"
#include "shade/env_light.h"

namespace rs {

class Environment {
 public:
  /// No environment: black.
  Environment() = default;
  /// Uniform radiance; throws InputError for negative or non-finite values.
  static Environment constant(Vec3 radiance);
  /// Equirectangular map from an EXR file, scaled (row 0 at the zenith, +y up; see
  /// EnvLight for the mapping). Throws InputError for unreadable files or bad pixels / scale.
  static Environment from_exr(const std::string& path, float scale);
  /// Wraps pixels already in memory (width x height RGB, row 0 at the zenith), scaled.
  static Environment from_pixels(int width, int height, std::vector<float> rgb, float scale = 1.0f);

  bool black() const { return light_.black(); }
  /// Radiance seen looking along d (d need not be normalised).
  Vec3 radiance(Vec3 d) const { return light_.radiance(d); }
  /// The light for ShadingData (next-event estimation), or null when black. Points into this
  /// Environment, which must outlive the ShadingData.
  const EnvLight* light() const { return black() ? nullptr : &light_; }

 private:
  EnvLight light_;
};

/// Radiance that a ray escaping the scene along d brings back: the environment, weighted by
/// multiple importance sampling against next-event estimation of it (`nee`, the view the
/// shading kernel samples; select_prob 0 = not sampled, weight 1). prev_pdf is the solid-angle
/// pdf of the BSDF sample that made the ray, 0 for camera rays and delta bounces (weight 1);
/// prev_env_pdf that of next-event estimation for the same direction at the same vertex, which
/// only a constant environment needs (env_cosine_pdf; a map's is computed from d).
Vec3 escaped_radiance(const Environment& env, const EnvLightView& nee, Vec3 d, float prev_pdf, float prev_env_pdf);

}  // namespace rs
