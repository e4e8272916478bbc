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

}  // namespace rs
